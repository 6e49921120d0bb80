#pragma once

// Loop subdivision of the skin (Loop 1987, "Smooth Subdivision Surfaces Based on
// Triangles"), made once from the rest mesh's topology as a sparse linear map from the
// cage's vertices to the refined mesh's limit points, and applied to the deformed cage
// every frame. The refined triangles keep their parent's material; per-vertex data
// (the skin zones) goes through the same map.

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "face/face.h"
#include "render/vertex_attributes.h"

namespace faceanim::render {

/// The most subdivision levels a scene may ask for (each multiplies the triangles by 4).
inline constexpr int kMaxSubdivisionLevels = 2;

/// A cage mesh subdivided `levels` times and pushed to the limit surface.
struct LoopSubdivision {
  int levels = 0;
  /// The refined topology; positions are the rest cage's limit points; materials one per
  /// refined triangle (the parent's).
  face::TriMesh mesh;
  /// Refined triangle → the cage triangle it lies in.
  std::vector<std::uint32_t> parentTriangle;
  /// The map, one row per refined vertex (compressed rows): refined vertex r is
  /// Σ weights[k] · cage[sources[k]] for k in offsets[r] .. offsets[r + 1].
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint32_t> sources;
  std::vector<float> weights;

  std::size_t vertexCount() const { return offsets.empty() ? 0 : offsets.size() - 1; }

  /// A point of the refined surface: a refined triangle and the weights of its corners.
  struct SurfacePoint {
    std::uint32_t triangle = 0;
    glm::vec3 weights{1.0f, 0.0f, 0.0f};
  };
  /// The point of the refined mesh at barycentrics `bary` (the weights of the 2nd and 3rd
  /// corners, as face::Fibre has them) of cage triangle `cageTriangle`: the refined
  /// triangle that holds it in the cage triangle's parameter domain and its weights
  /// there. Each level splits a triangle into corner 0, 1, 2 and the middle, so the
  /// point's weights double about the one ≥ ½ (or those of the middle become 1 − 2b).
  /// On the traced surface exactly, whatever the cage's pose.
  SurfacePoint locate(std::uint32_t cageTriangle, glm::vec2 bary) const;

  /// The limit points of the deformed cage `cage` (as many as the rest cage's vertices)
  /// into `out` (vertexCount() of them). Deterministic and independent of threads (each row summed
  /// in order).
  void apply(std::span<const glm::vec3> cage, glm::vec3* out) const;
};

/// Subdivides `cage` `levels` times (0 ≤ levels ≤ kMaxSubdivisionLevels; 0 = the cage
/// itself with an identity map). Interior vertices use Loop's masks, β(n) = (5/8 − (3/8 +
/// ¼·cos(2π/n))²)/n (Loop 1987, §3.2); edges with one triangle, or more than two, are
/// creases: their vertices follow the cubic B-spline rules (½, ½ new; ⅛, ¾, ⅛ old),
/// and a vertex with one or more than two crease edges stays where it is (a corner).
/// Edges where the cage's two triangles meet at more than `creaseAngleDeg` are creases
/// too (the neck's cut, the lid margins, the mouth's corners; 180 = none), and so are
/// the edges between two materials: their vertices then stay on the border's own
/// B-spline curve instead of sliding along the surface by different amounts, which
/// would make a straight hairline or lip border a zigzag.
/// The refined vertices are then moved to their limit points: interior (ω·v + Σpᵢ)/(ω +
/// n) with ω = 3/(8β) (Hoppe et al. 1994, "Piecewise smooth surface reconstruction",
/// §A), crease (p₋ + 4v + p₊)/6.
LoopSubdivision loopSubdivide(const face::TriMesh& cage, int levels, float creaseAngleDeg = 180.0f);

/// The crease angle the renderer subdivides the skin with: the neck's cut, the lid
/// margins, the nostrils' rims and the fold where the lips meet stay sharp (without it
/// the closed lips part by the limit surface's shrinkage and show the teeth), the
/// cheeks and the brow do not.
inline constexpr float kSkinCreaseAngleDeg = 75.0f;

/// The cage's per-vertex attributes carried to the refined vertices by the same map
/// (empty stays empty).
VertexAttributes subdivideAttributes(const VertexAttributes& cage, const LoopSubdivision& s);

}  // namespace faceanim::render
