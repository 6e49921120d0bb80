#pragma once

// Hair, eyebrows and eyelashes as fibres rooted on the skin (docs/face.md, "Fibres").
// A fibre is stored as its root (a skin triangle and barycentric coordinates) and a few
// shape parameters in the root's frame, which follows the deforming skin; lib/deform
// turns them into curve control points for each pose.

#include <array>
#include <cstddef>
#include <cstdint>
#include <glm/vec2.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace faceanim::face {

/// What a fibre is: scalp hair, an eyebrow hair or an eyelash. Scene files colour each
/// kind by its name (fibreKindName).
enum class FibreKind : std::uint8_t { kHair, kBrow, kLash, kCount };

/// "hair", "brow", "lash".
std::string_view fibreKindName(FibreKind k);
/// The FibreKind of a name, or FibreKind::kCount when there is none.
FibreKind fibreKindFromName(std::string_view name);

/// One fibre. Its root lies on skin triangle `triangle` = (v₀, v₁, v₂) at
/// p = (1 − b₁ − b₂)·v₀ + b₁·v₁ + b₂·v₂ of the deformed skin. The root's frame is n, the
/// vertex normals blended by the same weights, t, the edge v₀→v₁ made perpendicular to n,
/// and b = n × t. The fibre leaves the root in the direction
/// d₀ = cos(elevation)·(cos(azimuth)·t + sin(azimuth)·b) + sin(elevation)·n and bends in
/// the plane of d₀ and n as a circular arc of `curvaturePerMm` (positive bends towards
/// the skin, negative away from it) for `lengthMm` of arc.
struct Fibre {
  FibreKind kind = FibreKind::kHair;
  std::uint32_t triangle = 0;  ///< index into Face::skin.triangles
  glm::vec2 bary{0.0f};        ///< (b₁, b₂): the weights of the triangle's 2nd and 3rd vertex
  float lengthMm = 1.0f;
  float azimuthDeg = 0.0f;
  float elevationDeg = 0.0f;
  float curvaturePerMm = 0.0f;
};

/// A face's fibres and their thickness per kind (Face::fibres).
struct Fibres {
  std::vector<Fibre> fibres;
  /// Radius at the root and at the tip of each kind, mm (index FibreKind).
  std::array<float, 3> rootRadiusMm{0.04f, 0.04f, 0.04f};
  std::array<float, 3> tipRadiusMm{0.02f, 0.02f, 0.02f};

  bool empty() const { return fibres.empty(); }
  float rootRadius(FibreKind k) const { return rootRadiusMm[static_cast<std::size_t>(k)]; }
  float tipRadius(FibreKind k) const { return tipRadiusMm[static_cast<std::size_t>(k)]; }
};

/// The largest fibres file faceanim reads: 64 MiB (the bundled one is about 1.3 MB).
inline constexpr std::size_t kMaxFibresBytes = std::size_t{64} << 20;

/// The most fibres a face may have (the bundled face has about 30,000).
inline constexpr std::size_t kMaxFibres = 2'000'000;

/// The text of a fibres file (format in data/face/README.md): a `format` line, one
/// `radius KIND ROOT_MM TIP_MM` line per kind used, then one line per fibre:
/// `KIND TRIANGLE B1 B2 LENGTH_MM AZIMUTH_DEG ELEVATION_DEG CURVATURE_PER_MM`.
std::string fibresText(const Fibres& fibres);

struct TriMesh;

/// Parses a fibres file's text for a skin of `skin`'s triangles. Every problem (an
/// unknown record, a wrong number of fields, a number that does not parse or is out of
/// range, a triangle index past the skin's, barycentrics outside the triangle, a kind
/// without its radius line) is reported as "file:line:column: error: ..." into one
/// core::InputError.
Fibres parseFibres(std::string_view text, const std::string& sourceName, const TriMesh& skin);

}  // namespace faceanim::face
