// libFuzzer target: the OBJ reader (face::parseObj, the subset faces use) on any bytes.
// Bad input gives located errors in the diagnostics and no exception; what it returns
// indexes only its own vertices. Anything else is a finding.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/diagnostics.h"
#include "face/obj.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace faceanim;
  using fuzz::check;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  core::Diagnostics diags;
  const std::vector<face::ObjObject> objects = face::parseObj(text, "fuzz.obj", diags);
  int formatted = 0;
  for (const core::Diagnostic& d : diags.all()) {
    check(!d.message.empty());
    check(d.loc.file == "fuzz.obj" && d.loc.line >= 0);
    if (formatted++ < 4) check(!core::format(d).empty());
  }
  if (diags.hasErrors()) return 0;
  for (const face::ObjObject& o : objects) {
    check(!o.name.empty() && o.line >= 1);
    const face::TriMesh& m = o.mesh;
    check(m.materials.size() == m.triangles.size());
    for (const glm::uvec3& t : m.triangles) {
      check(t.x < m.positions.size() && t.y < m.positions.size() && t.z < m.positions.size());
      check(t.x != t.y && t.y != t.z && t.x != t.z);
    }
    for (const glm::vec3& p : m.positions)
      check(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
  }
  return 0;
}
