#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "face/face.h"
#include "core/image.h"
#include "render/scene.h"

namespace faceanim::golden {

/// One golden frame: a bundled scene rendered small, of the test face or the real one.
struct GoldenCase {
  std::string name;       ///< reference file tests/golden/<name>.png
  std::string sceneFile;  ///< in scenes/
  bool realFace = false;  ///< face::loadFace(defaultFacePath()) instead of the test face
  bool transparent = false;
  /// For the real face: the pose to show (deform::deform of this jaw angle and this
  /// expression of data/expressions.toml at this degree; none when empty).
  float jawDeg = 0.0f;
  std::string expression{};
  int expressionDegree = 0;
};

/// The cases the golden test checks and scripts/update-goldens regenerates.
std::vector<GoldenCase> goldenCases();

/// Renders a case at 96×72, 4 spp, on 2 threads (the bits do not depend on it).
core::Image renderCase(const GoldenCase& c);

}  // namespace faceanim::golden
