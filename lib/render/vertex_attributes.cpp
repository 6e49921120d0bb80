#include "render/vertex_attributes.h"

#include <fmt/format.h>

#include "core/error.h"
#include "render/eye.h"
#include "render/skin.h"

namespace faceanim::render {

VertexAttributes skinAttributes(const face::Face& face) {
  VertexAttributes a;
  const std::size_t n = face.skin.positions.size();
  if (face.skinZones.empty()) {
    // No zones (a test sphere): still the skin model's curvature and zones.
    if (n > 0) {
      a.resize(n);
      addSkinAttributes(face, a);
    }
    return a;
  }
  if (face.skinZones.size() != n) {
    throw core::InternalError(
        fmt::format("the face has {} skin zones for a skin of {} vertices", face.skinZones.size(), n));
  }
  a.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    a.set(v, VertexAttribute::kOil, face.skinZones[v].oil);
    a.set(v, VertexAttribute::kFlush, face.skinZones[v].flush);
  }
  addEyeZones(face, a);
  addSkinAttributes(face, a);
  return a;
}

}  // namespace faceanim::render
