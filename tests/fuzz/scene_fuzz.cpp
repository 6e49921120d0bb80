// libFuzzer target: the scene reader (render::parseScene, scenes/README.md) on any bytes.
// It either gives a scene whose values are in their documented ranges or throws one
// located core::InputError; anything else (another exception, a crash, a hang, a
// sanitizer error) is a finding.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "fuzz_check.h"
#include "render/scene.h"

namespace {

// The default scene, read once: parseScene(text, name) would read portrait.toml again
// for every input.
const faceanim::render::Scene& base() {
  static const faceanim::render::Scene scene = faceanim::render::defaultScene();
  return scene;
}

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace faceanim;
  using fuzz::check;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const render::Scene scene = render::parseScene(text, "fuzz.toml", base());
    check(scene.width >= 1 && scene.width <= 16384 && scene.height >= 1 && scene.height <= 16384);
    check(scene.spp >= 1 && scene.spp <= 1024);
    check(std::isfinite(scene.camera.fovDeg) && scene.camera.fovDeg > 0.0f &&
          scene.camera.fovDeg < 180.0f);
    check(finite(scene.camera.position) && finite(scene.camera.target) && finite(scene.camera.up));
    for (const render::Light& l : scene.lights) {
      check(finite(l.direction) && finite(l.position) && finite(l.colour));
      check(std::isfinite(l.intensity) && l.intensity >= 0.0f);
    }
    for (const render::MaterialParams& m : scene.materials) {
      check(finite(m.colour) && std::isfinite(m.roughness) && std::isfinite(m.specular));
    }
    check(scene.output.pngCompression >= 0 && scene.output.pngCompression <= 9);
  } catch (const core::InputError& e) {
    fuzz::checkInputError(e, {"fuzz.toml"});
  }
  return 0;
}
