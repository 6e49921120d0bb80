#pragma once

// Per-vertex attributes: values a face gives each skin vertex that shading reads at a
// hit, blended by the hit's barycentrics like the normals. The skin zones (oil,
// flush), the eyes' and the skin model's (skin.h). To add one: its name in VertexAttribute, the
// line of skinAttributes() that fills it from the face, and its use where a hit is shaded
// (integrator.cpp) or its normal decided (shadingNormal in geometry.cpp).

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "face/face.h"

namespace faceanim::render {

enum class VertexAttribute : std::uint8_t {
  kOil,        ///< face::SkinZone::oil: how much of the T-zone's oily gloss applies
  kFlush,      ///< face::SkinZone::flush: how much of the flush colour applies
  kTear,       ///< the lower lid's wet margin, the tear meniscus (eyeZones, eye.h)
  kCaruncle,   ///< the caruncle at the eye's inner corner (eyeZones, eye.h)
  kLidMargin,  ///< the lower lid's wet margin, the eyeball to the lid's front edge (eye.h)
  kCurvature,  ///< the rest skin's curvature 1/r, mm⁻¹ (addSkinAttributes, skin.h)
  kBeard,      ///< the beard shadow's zone, 0..1 (skin.h)
  kLipBorder,  ///< the vermilion border, 1 on it fading out over 2 mm (skin.h)
  kMouth,      ///< 1 around the mouth (its lips get their lines, skin.h), 0 above the nose
  kLashLine,   ///< the upper lid's lash line, the margin to just past the lashes' roots (eye.h)
  kLipCorner,  ///< 0 within 55 % of the mouth's half-width, 1 at its corners (skin.h)
  kCount
};

constexpr std::size_t kVertexAttributeCount = static_cast<std::size_t>(VertexAttribute::kCount);

/// The attributes at one surface point; 0 where the mesh has none.
struct SurfaceAttributes {
  std::array<float, kVertexAttributeCount> values{};

  float operator[](VertexAttribute a) const { return values[static_cast<std::size_t>(a)]; }
  float& operator[](VertexAttribute a) { return values[static_cast<std::size_t>(a)]; }
};

/// The attributes of one mesh's vertices, kVertexAttributeCount floats a vertex. Empty:
/// the mesh has none (every attribute 0).
class VertexAttributes {
 public:
  bool empty() const { return values_.empty(); }
  /// `vertices` vertices with every attribute 0.
  void resize(std::size_t vertices) { values_.assign(vertices * kVertexAttributeCount, 0.0f); }
  void set(std::size_t vertex, VertexAttribute a, float value) {
    values_[vertex * kVertexAttributeCount + static_cast<std::size_t>(a)] = value;
  }
  float get(std::size_t vertex, VertexAttribute a) const {
    return values_[vertex * kVertexAttributeCount + static_cast<std::size_t>(a)];
  }

  /// b₀·A(tri.x) + b₁·A(tri.y) + b₂·A(tri.z) for `bary` = (b₀, b₁, b₂); zeros when empty.
  SurfaceAttributes interpolate(glm::uvec3 tri, glm::vec3 bary) const {
    SurfaceAttributes out;
    if (values_.empty()) return out;
    const float* a0 = &values_[tri.x * kVertexAttributeCount];
    const float* a1 = &values_[tri.y * kVertexAttributeCount];
    const float* a2 = &values_[tri.z * kVertexAttributeCount];
    for (std::size_t i = 0; i < kVertexAttributeCount; ++i) {
      out.values[i] = bary.x * a0[i] + bary.y * a1[i] + bary.z * a2[i];
    }
    return out;
  }

 private:
  std::vector<float> values_;
};

/// The skin's attributes from `face`: its skinZones (one per skin vertex), the eyes'
/// zones and the skin model's (addSkinAttributes, skin.h); without skin zones only the
/// latter. Empty when the face has no skin.
VertexAttributes skinAttributes(const face::Face& face);

}  // namespace faceanim::render
