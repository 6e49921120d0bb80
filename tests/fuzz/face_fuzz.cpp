// libFuzzer target: the face loader (face::parseFace: rig.toml and its OBJ geometry,
// docs/face.md "The face format") on any bytes. The input is the rig text, a NUL byte,
// then the OBJ text (no valid rig or OBJ holds a NUL, so nothing is lost by the split;
// without a NUL the OBJ is empty). It either gives a face whose per-vertex arrays and
// indices hold together or throws one located core::InputError about rig.toml or
// face.obj; anything else is a finding.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "face/face_io.h"
#include "fuzz_check.h"

namespace {

void checkMesh(const faceanim::face::TriMesh& m) {
  using faceanim::fuzz::check;
  check(m.materials.size() == m.triangles.size());
  for (const glm::uvec3& t : m.triangles) {
    check(t.x < m.positions.size() && t.y < m.positions.size() && t.z < m.positions.size());
  }
  for (const glm::vec3& p : m.positions)
    check(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace faceanim;
  using fuzz::check;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = bytes.find('\0');
  const std::string_view rig = bytes.substr(0, nul);
  const std::string_view obj =
      nul == std::string_view::npos ? std::string_view{} : bytes.substr(nul + 1);
  try {
    const face::Face f = face::parseFace(rig, "rig.toml", obj, "face.obj");
    checkMesh(f.skin);
    checkMesh(f.upperTeeth);
    checkMesh(f.lowerTeeth);
    const std::size_t n = f.skin.positions.size();
    check(f.vertexTags.size() == n && f.jawWeights.size() == n && f.mirrorOf.size() == n);
    for (const std::uint32_t m : f.mirrorOf) check(m < n);
    for (const face::Muscle& m : f.muscles) {
      check(!m.name.empty());
      check(m.mirror >= -1 && m.mirror < static_cast<int>(f.muscles.size()));
      check(m.fallFinish > m.fallStart && m.fallStart > 0.0f);
      check(m.clampMin <= m.clampMax);
    }
  } catch (const core::InputError& e) {
    fuzz::checkInputError(e, {"rig.toml", "face.obj"});
  }
  return 0;
}
