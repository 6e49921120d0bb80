#include "tests/golden/golden_scenes.h"

#include "core/paths.h"
#include "deform/normals.h"
#include "render/renderer.h"
#include "render/test_face.h"

namespace faceanim::golden {

std::vector<GoldenCase> goldenCases() {
  return {
      {"test_face_portrait", "portrait.toml", false, false},
      {"test_face_three_quarter", "three_quarter.toml", false, false},
      {"test_face_mouth", "mouth.toml", false, false},
      {"test_face_portrait_alpha", "portrait.toml", false, true},
  };
}

render::Image renderCase(const GoldenCase& c) {
  render::Scene scene = render::loadScene(core::scenesDir() / c.sceneFile);
  render::Overrides o;
  o.width = 96;
  o.height = 72;
  o.spp = 4;
  o.threads = 2;
  render::applyOverrides(scene, o);
  if (c.transparent) scene.background.transparent = true;
  const face::Face face = render::makeTestFace();
  render::Renderer renderer(face, scene);
  return renderer.render(deform::restPose(face));
}

}  // namespace faceanim::golden
