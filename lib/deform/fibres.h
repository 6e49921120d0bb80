#pragma once

// The fibres of a pose: each face::Fibre's root and frame on the deformed skin and the
// cubic Bézier curve that its shape parameters describe in that frame.

#include <cstdint>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <span>
#include <vector>

#include "face/face.h"

namespace faceanim::deform {

/// Control points per fibre: one cubic Bézier segment.
inline constexpr std::size_t kFibreControlPoints = 4;
/// The straight segments the renderer traces each fibre's Bézier as (Embree's flat
/// linear curves cost a third less per camera ray than its flat Bézier curves;
/// docs/render.md, "Fibres"): through the curve's points at u = j / kFibreSegments.
inline constexpr std::size_t kFibreSegments = 3;

/// The root's frame of `fibre` on the skin `positions` / `normals` (one per
/// face.skin vertex): the root point p, the unit normal n, the unit tangent t (the
/// triangle's first edge made perpendicular to n) and b = n × t (face::Fibre).
struct FibreFrame {
  glm::vec3 root{0.0f};
  glm::vec3 normal{0.0f, 0.0f, 1.0f};
  glm::vec3 tangent{1.0f, 0.0f, 0.0f};
  glm::vec3 bitangent{0.0f, 1.0f, 0.0f};
};
FibreFrame fibreFrame(const face::Face& face, const face::Fibre& fibre,
                      std::span<const glm::vec3> positions, std::span<const glm::vec3> normals);

/// Where a fibre's root lies on a surface refined from the skin (the traced Loop
/// subdivision, render::LoopSubdivision::locate): the refined triangle's three vertices
/// and the root's barycentric weights in it (summing to 1).
struct FibreAnchor {
  glm::uvec3 corners{0u};
  glm::vec3 weights{1.0f, 0.0f, 0.0f};
};

/// The root's frame of `fibre` on a refined surface: the root point and unit normal
/// interpolated at `anchor` from `surfacePositions` / `surfaceNormals`, the tangent the
/// fibre's cage triangle's first edge in `cagePositions` (the skin, as fibreFrame takes
/// it) made perpendicular to that normal, so the fibre keeps the direction it has on the
/// cage and only its root and normal move onto the surface.
FibreFrame fibreFrameOn(const face::Face& face, const face::Fibre& fibre, const FibreAnchor& anchor,
                        std::span<const glm::vec3> cagePositions,
                        std::span<const glm::vec3> surfacePositions,
                        std::span<const glm::vec3> surfaceNormals);

/// The four control points of the Bézier that approximates a fibre's arc (face::Fibre)
/// in `frame`; w is the radius there (root radius to tip radius). The arc of turn
/// Δ = κ·L is drawn with handles of length (4/3)·tan(Δ/4)/κ along its end tangents, the
/// standard cubic approximation of a circular arc (error below 3·10⁻⁴ of the radius
/// for Δ ≤ 90°).
void fibreCurve(const face::Fibre& fibre, float rootRadiusMm, float tipRadiusMm,
                const FibreFrame& frame, glm::vec4 out[kFibreControlPoints]);

/// Every fibre's control points for a pose: `out` gets kFibreControlPoints per fibre,
/// in face.fibres order.
void fibreCurves(const face::Face& face, std::span<const glm::vec3> positions,
                 std::span<const glm::vec3> normals, std::vector<glm::vec4>& out);

/// The same with every root on a refined surface: `anchors` one per fibre (fibreFrameOn).
void fibreCurvesOn(const face::Face& face, std::span<const FibreAnchor> anchors,
                   std::span<const glm::vec3> cagePositions,
                   std::span<const glm::vec3> surfacePositions,
                   std::span<const glm::vec3> surfaceNormals, std::vector<glm::vec4>& out);

/// The point at parameter u ∈ [0, 1] of a cubic Bézier (xyz of the control points).
glm::vec3 bezierPoint(const glm::vec4 cp[kFibreControlPoints], float u);
/// Vertex j ∈ [0, kFibreSegments] of the traced fibre: the Bézier's point at
/// u = j / kFibreSegments, its radius (w) blended by the same Bernstein weights.
glm::vec4 tracedFibreVertex(const glm::vec4 cp[kFibreControlPoints], std::size_t j);
/// The traced fibre's point at parameter u ∈ [0, 1]: on its straight segments, which
/// u divides evenly.
glm::vec3 tracedFibrePoint(const glm::vec4 cp[kFibreControlPoints], float u);
/// Its derivative d/du at u.
glm::vec3 bezierTangent(const glm::vec4 cp[kFibreControlPoints], float u);

/// The signed distance from points to a triangle mesh: to the closest triangle,
/// positive on the side its counter-clockwise normal faces (outside the skin). Uses a
/// uniform grid of `cellMm`; a point farther than `reachMm` from every triangle gets
/// +reachMm. For the fibre tests and the generator's check.
class SurfaceDistance {
 public:
  SurfaceDistance(const std::vector<glm::vec3>& positions, const std::vector<glm::uvec3>& triangles,
                  float cellMm = 4.0f, float reachMm = 8.0f);
  float signedDistance(glm::vec3 p) const;

 private:
  const std::vector<glm::vec3>& positions_;
  const std::vector<glm::uvec3>& triangles_;
  float cell_;
  float reach_;
  glm::vec3 origin_{0.0f};
  glm::ivec3 dims_{0};
  std::vector<std::uint32_t> cellStart_;  ///< CSR: triangles of each cell
  std::vector<std::uint32_t> cellTris_;
  std::vector<glm::vec4> bounds_;  ///< per triangle: the centre of its corners and the radius round it
};

}  // namespace faceanim::deform
