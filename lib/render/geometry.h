#pragma once

// The face in Embree: the skin as one triangle geometry whose vertex buffer is replaced
// every frame and refitted, the upper teeth a triangle geometry whose vertices follow
// the head's turn (rewritten only when it changes), the lower teeth and the two eyes
// instances of their own scenes moved by the pose's transforms; and what a ray that
// hits it has hit.

#include <embree3/rtcore.h>

#include <array>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <vector>

#include "deform/fibres.h"
#include "deform/pose.h"
#include "face/face.h"
#include "render/eye.h"
#include "render/hit.h"
#include "render/subdivision.h"
#include "render/vertex_attributes.h"
#include "render/wrinkles.h"

namespace faceanim::render {

/// How far rays start off the surface they leave (shadow rays, occlusion rays).
constexpr float kShadowOffsetMm = 0.02f;

/// One mesh of the scene and what shading needs of it per vertex.
struct Part {
  const face::TriMesh* mesh = nullptr;
  const glm::vec3* positions = nullptr;  ///< object space (Embree's buffer for the skin)
  std::vector<glm::vec3> normals;        ///< object space vertex normals
  bool instanced = false;
  /// An eyeball (eye.valid): its cornea, iris and pupil, which decide what a hit on it
  /// looks like (eyeLook).
  EyeShape eye;
  VertexAttributes attributes;   ///< per vertex, for shading (the skin's zones)
  bool occludable = false;       ///< gets per-vertex ambient occlusion (skin, teeth)
  std::vector<float> ao;         ///< per vertex, 1 = open; empty = no occlusion
  glm::mat4 toWorld{1.0f};
  glm::mat3 normalToWorld{1.0f};
};

/// The Embree scene of one face. Build and commit it inside the task arena that will
/// trace it (Embree builds with TBB).
class FaceGeometry {
 public:
  /// Builds the scene of `face` (which must outlive it), its skin Loop-subdivided
  /// `skinSubdivisionLevels` times (0: the mesh's own triangles), with its fibres as
  /// Embree Bézier ribbons when `fibres` (and the face has any); core::InternalError
  /// if Embree fails.
  explicit FaceGeometry(const face::Face& face, int skinSubdivisionLevels = 0, bool fibres = true);
  ~FaceGeometry();
  FaceGeometry(const FaceGeometry&) = delete;
  FaceGeometry& operator=(const FaceGeometry&) = delete;

  /// Moves the skin, the teeth and the eyes to `pose` (sizes must match the face:
  /// otherwise core::InternalError). commit() before tracing.
  void setPose(const deform::Pose& pose);
  /// Rebuilds the top-level scene after setPose.
  void commit();
  /// Shows or hides the fibres (scene [fibres] enabled); they follow the pose while
  /// shown. commit() before tracing.
  void setFibresEnabled(bool enabled);
  bool fibresEnabled() const { return fibresOn_; }
  /// Draws every upper lash (its tip above its root) at least `radiusPerMm` times its root's
  /// distance from `camera` thick at the root (its taper kept; hair.h, kLashMinPixelRadius), so
  /// that lashes far thinner than a pixel still merge into a lash line; 0: their own radius.
  /// Returns whether that changed the fibres (then commit() before tracing).
  bool setLashFootprint(glm::vec3 camera, float radiusPerMm);
  /// This pose's fibre control points (deform::fibreCurves: 4 per fibre, w the radius;
  /// on a subdivided skin deform::fibreCurvesOn, rooted on the traced limit surface);
  /// empty while the fibres are hidden.
  const std::vector<glm::vec4>& fibreControlPoints() const { return fibreCurves_; }

  RTCScene scene() const { return top_; }
  /// The scene without the fibres, for the per-vertex ambient occlusion (occlusion.h):
  /// the same skin, teeth and eyes as scene(), committed with it.
  RTCScene occlusionScene() const { return occluders_; }
  /// The scene of the fibres alone at the current pose (committed by commit()); nullptr
  /// when there are none or they are hidden.
  RTCScene fibreScene() const { return fibresOn_ ? fibresOnly_ : nullptr; }
  std::vector<Part>& parts() { return parts_; }
  const std::vector<Part>& parts() const { return parts_; }

  /// The part a ray hit; -1 for a fibre.
  int partIndex(const RTCRayHit& rh) const {
    const unsigned topId = rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID ? rh.hit.instID[0] : rh.hit.geomID;
    return partOfTopGeom_[topId];
  }
  /// Whether a ray hit a fibre.
  bool hitFibre(const RTCRayHit& rh) const {
    return fibreGeom_ != nullptr && rh.hit.instID[0] == fibreTopId_;
  }

  /// The surface at a hit, in world space. `shadowOrigin`, when given, receives where
  /// shadow rays that leave the facet's plane should start: the hit moved onto the
  /// smooth surface that the vertex normals describe (terminatorOrigin, Hanika 2021), so
  /// that coarse facets do not shadow their neighbours' smooth shading, and lifted off it
  /// along the geometric normal.
  Hit surface(const RTCRayHit& rh, glm::vec3* shadowOrigin = nullptr) const;

  /// The outward (vertex normals' side) normal of the facet a ray hit, world space, not
  /// unit.
  glm::vec3 outwardFacetNormal(const RTCRayHit& rh) const;

 private:
  Hit fibreSurface(const RTCRayHit& rh, glm::vec3* shadowOrigin) const;
  void updateFibres();

  void attachTop(RTCGeometry g, int part);
  int addPart(const face::TriMesh& mesh, const glm::vec3* positions, bool instanced);
  RTCGeometry addInstance(const face::TriMesh& mesh, RTCScene& child, int& part);
  void setTransform(RTCGeometry inst, int part, const glm::mat4& m);
  bool subdivided() const { return skinSubdivision_.levels > 0; }
  /// The skin's rendered mesh at rest: the face's, or its subdivision.
  const face::TriMesh& skinRest() const {
    return subdivided() ? skinSubdivision_.mesh : face_.skin;
  }

  const face::Face& face_;
  /// The skin as rendered when subdivided (levels > 0): the refined mesh, whose
  /// positions are the rest limit surface, and the map from the deformed cage.
  LoopSubdivision skinSubdivision_;
  WrinkleField wrinkles_;                ///< the face's wrinkle map
  std::vector<float> wrinkleStrengths_;  ///< this pose's, one per face wrinkle
  RTCDevice device_ = nullptr;
  RTCScene top_ = nullptr;
  RTCScene occluders_ = nullptr;   ///< top_ without the fibres
  RTCScene fibresOnly_ = nullptr;  ///< the fibres alone (fibreScene), instanced in top_
  std::vector<RTCScene> childScenes_;
  std::vector<RTCGeometry> geometries_;
  std::vector<Part> parts_;
  std::vector<int> partOfTopGeom_;  ///< top-level geometry id → part index (-1 none)
  RTCGeometry skinGeom_ = nullptr;
  float* skinVertices_ = nullptr;
  int skinPart_ = -1;
  int lowerTeethPart_ = -1;
  /// The upper teeth: Embree's vertex buffer holds the rest positions turned by
  /// upperTeethHead_ (the identity until the head turns, so an unturned head renders
  /// exactly as static teeth did).
  RTCGeometry upperTeethGeom_ = nullptr;
  float* upperTeethVertices_ = nullptr;
  int upperTeethPart_ = -1;
  std::vector<glm::vec3> upperTeethRestNormals_;
  glm::mat4 upperTeethHead_{1.0f};
  std::array<int, 2> eyePart_{-1, -1};
  std::array<RTCGeometry, 2> eyeInst_{nullptr, nullptr};
  RTCGeometry lowerTeethInst_ = nullptr;
  /// The fibres: deform::kFibreSegments flat linear segments each
  /// (RTC_GEOMETRY_TYPE_FLAT_LINEAR_CURVE) through points of its cubic Bézier (fibreCurves_),
  /// recomputed from the skin at every pose while shown.
  RTCGeometry fibreGeom_ = nullptr;
  RTCGeometry fibreInst_ = nullptr;  ///< fibresOnly_'s instance in top_
  unsigned fibreTopId_ = RTC_INVALID_GEOMETRY_ID;
  glm::vec4* fibreVertices_ = nullptr;
  bool fibresOn_ = false;
  std::vector<glm::vec4> fibreCurves_;
  glm::vec3 lashCamera_{0.0f};  ///< setLashFootprint
  float lashRadiusPerMm_ = 0.0f;
  std::vector<glm::vec3> skinCage_;     ///< the pose's skin (not subdivided), for the fibres
  std::vector<glm::vec3> skinNormals_;  ///< its normals, for the fibres' frames
  /// When subdivided, each fibre's root on the traced limit surface (empty otherwise).
  std::vector<deform::FibreAnchor> fibreAnchors_;
};

/// The shading normal at barycentrics `bary` = (b₀, b₁, b₂) of triangle `tri` of
/// `part`, in object space and not unit: the vertex normals blended (an eyeball's iris
/// and pupil take eyeLook's instead). FaceGeometry::surface then carries it to world
/// space, normalises it, turns it to the geometric normal's side and, on the skin, tilts
/// it in the wrinkle map's grooves.
glm::vec3 shadingNormal(const Part& part, glm::uvec3 tri, glm::vec3 bary);

}  // namespace faceanim::render
