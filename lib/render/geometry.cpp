#include "render/geometry.h"

#include <fmt/format.h>

#include <array>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "core/error.h"
#include "deform/fibres.h"
#include "deform/normals.h"
#include "render/device.h"
#include "render/terminator.h"

namespace faceanim::render {

using deform::kFibreSegments;

namespace {

/// A triangle geometry holding a copy of `mesh`'s triangles and positions.
RTCGeometry newTriangles(RTCDevice device, const face::TriMesh& mesh, RTCBuildQuality quality,
                         float** vertexBuffer) {
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.triangles.size()));
  if (v == nullptr || idx == nullptr) {
    rtcReleaseGeometry(g);
    Device::get().check("allocating geometry buffers");
    throw core::InternalError("Embree returned no geometry buffer");
  }
  std::memcpy(v, mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const glm::uvec3& t = mesh.triangles[i];
    if (t.x >= mesh.positions.size() || t.y >= mesh.positions.size() ||
        t.z >= mesh.positions.size()) {
      rtcReleaseGeometry(g);
      throw core::InternalError(fmt::format("triangle {} indexes a vertex out of range", i));
    }
    idx[3 * i] = t.x;
    idx[3 * i + 1] = t.y;
    idx[3 * i + 2] = t.z;
  }
  rtcSetGeometryBuildQuality(g, quality);
  rtcCommitGeometry(g);
  if (vertexBuffer != nullptr) *vertexBuffer = v;
  return g;
}

glm::mat3 normalMatrixOf(const glm::mat4& m) { return glm::transpose(glm::inverse(glm::mat3(m))); }

/// The inverse transpose of the affine map that takes triangle `rest` to `posed` (its
/// edges to its edges, its unit normal to its unit normal): it carries a gradient at the
/// rest point to world space. Identity for a degenerate triangle.
glm::mat3 restGradientMap(const std::array<glm::vec3, 3>& rest,
                          const std::array<glm::vec3, 3>& posed) {
  const glm::vec3 e1 = posed[1] - posed[0], e2 = posed[2] - posed[0];
  const glm::vec3 r1 = rest[1] - rest[0], r2 = rest[2] - rest[0];
  const glm::vec3 n = glm::cross(e1, e2), nr = glm::cross(r1, r2);
  const float ln = glm::length(n), lr = glm::length(nr);
  if (!(ln > 0.0f) || !(lr > 0.0f)) return glm::mat3(1.0f);
  const glm::mat3 posedFrame(e1, e2, n / ln);
  const glm::mat3 restFrame(r1, r2, nr / lr);
  // (P·R⁻¹)⁻ᵀ = P⁻ᵀ·Rᵀ.
  return glm::transpose(glm::inverse(posedFrame)) * glm::transpose(restFrame);
}

/// A committed instance of `child` at the identity transform.
RTCGeometry identityInstance(RTCDevice device, RTCScene child) {
  RTCGeometry inst = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(inst, child);
  rtcSetGeometryTimeStepCount(inst, 1);
  const glm::mat4 identity(1.0f);
  rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &identity[0][0]);
  rtcCommitGeometry(inst);
  return inst;
}

}  // namespace

FaceGeometry::FaceGeometry(const face::Face& face, int skinSubdivisionLevels, bool fibres)
    : face_(face), wrinkles_(face), device_(Device::get().handle()) {
  if (skinSubdivisionLevels > 0 && !face.skin.triangles.empty()) {
    skinSubdivision_ = loopSubdivide(face.skin, skinSubdivisionLevels, kSkinCreaseAngleDeg);
  }
  top_ = rtcNewScene(device_);
  rtcSetSceneFlags(top_, RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(top_, RTC_BUILD_QUALITY_LOW);
  occluders_ = rtcNewScene(device_);
  rtcSetSceneFlags(occluders_, RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(occluders_, RTC_BUILD_QUALITY_LOW);

  if (!face.skin.triangles.empty()) {
    // Refit beats a rebuild for a deforming mesh of fixed topology (docs/performance.md, "Renderer stages").
    const face::TriMesh& skin = skinRest();
    skinGeom_ = newTriangles(device_, skin, RTC_BUILD_QUALITY_REFIT, &skinVertices_);
    geometries_.push_back(skinGeom_);
    skinPart_ = addPart(skin, reinterpret_cast<const glm::vec3*>(skinVertices_), false);
    parts_[static_cast<std::size_t>(skinPart_)].attributes =
        subdivided() ? subdivideAttributes(skinAttributes(face), skinSubdivision_)
                     : skinAttributes(face);
    attachTop(skinGeom_, skinPart_);
    parts_[static_cast<std::size_t>(skinPart_)].occludable = true;
  }
  if (!face.upperTeeth.triangles.empty()) {
    upperTeethGeom_ = newTriangles(device_, face.upperTeeth, RTC_BUILD_QUALITY_HIGH, &upperTeethVertices_);
    geometries_.push_back(upperTeethGeom_);
    upperTeethPart_ = addPart(face.upperTeeth, reinterpret_cast<const glm::vec3*>(upperTeethVertices_), false);
    parts_[static_cast<std::size_t>(upperTeethPart_)].occludable = true;
    upperTeethRestNormals_ = parts_[static_cast<std::size_t>(upperTeethPart_)].normals;
    attachTop(upperTeethGeom_, upperTeethPart_);
  }
  if (!face.lowerTeeth.triangles.empty()) {
    RTCScene child = nullptr;
    lowerTeethInst_ = addInstance(face.lowerTeeth, child, lowerTeethPart_);
    parts_[static_cast<std::size_t>(lowerTeethPart_)].occludable = true;
  }
  if (!face.eyeball.triangles.empty()) {
    RTCScene child = nullptr;
    for (std::size_t i = 0; i < 2; ++i) {
      eyeInst_[i] = addInstance(face.eyeball, child, eyePart_[i]);
      parts_[static_cast<std::size_t>(eyePart_[i])].eye =
          measureEye(face.eyeball, face.eyes[i].radiusMm);
    }
  }
  if (!face.fibres.empty() && !face.skin.triangles.empty()) {
    const std::size_t n = face.fibres.fibres.size();
    fibreGeom_ = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_FLAT_LINEAR_CURVE);
    fibreVertices_ = static_cast<glm::vec4*>(
        rtcSetNewGeometryBuffer(fibreGeom_, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                sizeof(glm::vec4), n * (kFibreSegments + 1)));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(fibreGeom_, RTC_BUFFER_TYPE_INDEX, 0,
                                                               RTC_FORMAT_UINT, sizeof(unsigned),
                                                               n * kFibreSegments));
    if (fibreVertices_ == nullptr || idx == nullptr) {
      rtcReleaseGeometry(fibreGeom_);
      fibreGeom_ = nullptr;
      Device::get().check("allocating fibre buffers");
      throw core::InternalError("Embree returned no fibre buffer");
    }
    // Segment j of fibre i starts at its vertex j: primID = i·kFibreSegments + j.
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < kFibreSegments; ++j)
        idx[i * kFibreSegments + j] = static_cast<unsigned>(i * (kFibreSegments + 1) + j);
    }
    geometries_.push_back(fibreGeom_);
    // Rebuilt each frame (the curves' bounds change more than a refit suits).
    rtcSetGeometryBuildQuality(fibreGeom_, RTC_BUILD_QUALITY_LOW);
    std::memset(fibreVertices_, 0, n * (kFibreSegments + 1) * sizeof(glm::vec4));
    // The fibres keep their directions from the cage (the deformed mesh) and, when the
    // skin is subdivided, root on the limit surface that is traced.
    if (subdivided()) {
      fibreAnchors_.reserve(n);
      for (const face::Fibre& fb : face.fibres.fibres) {
        const LoopSubdivision::SurfacePoint p = skinSubdivision_.locate(fb.triangle, fb.bary);
        fibreAnchors_.push_back({skinSubdivision_.mesh.triangles[p.triangle], p.weights});
      }
    }
    skinCage_ = face.skin.positions;
    deform::computeVertexNormals(face.skin.positions, face.skin.triangles, skinNormals_);
    fibresOn_ = fibres;
    updateFibres();
    if (!fibresOn_) rtcCommitGeometry(fibreGeom_);  // empty until shown
    // The fibres' own scene, placed in the top scene by an identity instance: one BVH of
    // the curves serves the camera rays (top_) and the shadow rays' fibre pass
    // (fibreScene()).
    fibresOnly_ = rtcNewScene(device_);
    rtcSetSceneBuildQuality(fibresOnly_, RTC_BUILD_QUALITY_LOW);
    rtcAttachGeometry(fibresOnly_, fibreGeom_);
    rtcCommitScene(fibresOnly_);
    fibreInst_ = identityInstance(device_, fibresOnly_);
    geometries_.push_back(fibreInst_);
    fibreTopId_ = rtcAttachGeometry(top_, fibreInst_);
    if (partOfTopGeom_.size() <= fibreTopId_) partOfTopGeom_.resize(fibreTopId_ + 1, -1);
    if (!fibresOn_) rtcDisableGeometry(fibreInst_);
  }
  Device::get().check("building the scene");
}

void FaceGeometry::updateFibres() {
  if (fibreGeom_ == nullptr || !fibresOn_) return;
  if (fibreAnchors_.empty()) {
    deform::fibreCurves(face_, skinCage_, skinNormals_, fibreCurves_);
  } else {
    deform::fibreCurvesOn(
        face_, fibreAnchors_, skinCage_,
        {reinterpret_cast<const glm::vec3*>(skinVertices_), skinSubdivision_.vertexCount()},
        parts_[static_cast<std::size_t>(skinPart_)].normals, fibreCurves_);
  }
  if (lashRadiusPerMm_ > 0.0f) {
    const float lashRoot = face_.fibres.rootRadius(face::FibreKind::kLash);
    for (std::size_t i = 0; i < face_.fibres.fibres.size(); ++i) {
      if (face_.fibres.fibres[i].kind != face::FibreKind::kLash) continue;
      glm::vec4* cp = &fibreCurves_[i * deform::kFibreControlPoints];
      // The upper lid's lashes only (their tips curl up above the root): the lower
      // lid's are few and fine and make no line.
      if (cp[3].y <= cp[0].y) continue;
      const float wanted = lashRadiusPerMm_ * glm::length(glm::vec3(cp[0]) - lashCamera_);
      if (wanted <= lashRoot) continue;
      for (std::size_t j = 0; j < deform::kFibreControlPoints; ++j) cp[j].w *= wanted / lashRoot;
    }
  }
  const std::size_t n = fibreCurves_.size() / deform::kFibreControlPoints;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j <= kFibreSegments; ++j) {
      fibreVertices_[i * (kFibreSegments + 1) + j] =
          deform::tracedFibreVertex(&fibreCurves_[i * deform::kFibreControlPoints], j);
    }
  }
  rtcUpdateGeometryBuffer(fibreGeom_, RTC_BUFFER_TYPE_VERTEX, 0);
  rtcCommitGeometry(fibreGeom_);
}

bool FaceGeometry::setLashFootprint(glm::vec3 camera, float radiusPerMm) {
  if (camera == lashCamera_ && radiusPerMm == lashRadiusPerMm_) return false;
  lashCamera_ = camera;
  lashRadiusPerMm_ = radiusPerMm;
  if (fibreGeom_ == nullptr || !fibresOn_) return false;
  updateFibres();
  return true;
}

void FaceGeometry::setFibresEnabled(bool enabled) {
  if (fibreGeom_ == nullptr || enabled == fibresOn_) return;
  fibresOn_ = enabled;
  if (enabled) {
    updateFibres();
    rtcEnableGeometry(fibreInst_);
  } else {
    fibreCurves_.clear();
    rtcDisableGeometry(fibreInst_);
  }
}

FaceGeometry::~FaceGeometry() {
  for (RTCGeometry g : geometries_) rtcReleaseGeometry(g);
  for (RTCScene s : childScenes_) rtcReleaseScene(s);
  if (top_ != nullptr) rtcReleaseScene(top_);
  if (occluders_ != nullptr) rtcReleaseScene(occluders_);
  if (fibresOnly_ != nullptr) rtcReleaseScene(fibresOnly_);
}

void FaceGeometry::attachTop(RTCGeometry g, int part) {
  const unsigned id = rtcAttachGeometry(top_, g);
  rtcAttachGeometry(occluders_, g);
  if (partOfTopGeom_.size() <= id) partOfTopGeom_.resize(id + 1, -1);
  partOfTopGeom_[id] = part;
}

int FaceGeometry::addPart(const face::TriMesh& mesh, const glm::vec3* positions, bool instanced) {
  Part p;
  p.mesh = &mesh;
  p.positions = positions;
  p.instanced = instanced;
  deform::computeVertexNormals(mesh.positions, mesh.triangles, p.normals);
  parts_.push_back(std::move(p));
  return static_cast<int>(parts_.size()) - 1;
}

/// A rigid mesh in its own scene (made on first use), placed by an instance in the top
/// scene.
RTCGeometry FaceGeometry::addInstance(const face::TriMesh& mesh, RTCScene& child, int& part) {
  if (child == nullptr) {
    child = rtcNewScene(device_);
    childScenes_.push_back(child);
    RTCGeometry g = newTriangles(device_, mesh, RTC_BUILD_QUALITY_HIGH, nullptr);
    rtcAttachGeometry(child, g);
    geometries_.push_back(g);
    rtcCommitScene(child);
  }
  part = addPart(mesh, mesh.positions.data(), true);
  RTCGeometry inst = identityInstance(device_, child);
  geometries_.push_back(inst);
  attachTop(inst, part);
  return inst;
}

void FaceGeometry::setTransform(RTCGeometry inst, int part, const glm::mat4& m) {
  rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &m[0][0]);
  rtcCommitGeometry(inst);
  parts_[static_cast<std::size_t>(part)].toWorld = m;
  parts_[static_cast<std::size_t>(part)].normalToWorld = normalMatrixOf(m);
}

void FaceGeometry::setPose(const deform::Pose& pose) {
  if (skinGeom_ != nullptr) {
    if (pose.skinPositions.size() != face_.skin.positions.size() ||
        pose.skinNormals.size() != face_.skin.positions.size()) {
      throw core::InternalError(fmt::format(
          "pose has {} positions and {} normals for a skin of {} vertices",
          pose.skinPositions.size(), pose.skinNormals.size(), face_.skin.positions.size()));
    }
    std::vector<glm::vec3>& normals = parts_[static_cast<std::size_t>(skinPart_)].normals;
    if (subdivided()) {
      // The deformed cage's limit surface, with its own area-weighted normals.
      auto* v = reinterpret_cast<glm::vec3*>(skinVertices_);
      skinSubdivision_.apply(pose.skinPositions, v);
      deform::computeVertexNormals({v, skinSubdivision_.vertexCount()},
                                   skinSubdivision_.mesh.triangles, normals);
    } else {
      std::memcpy(skinVertices_, pose.skinPositions.data(),
                  pose.skinPositions.size() * sizeof(glm::vec3));
      normals = pose.skinNormals;
    }
    wrinkleStrengths_ = pose.wrinkles;
    rtcUpdateGeometryBuffer(skinGeom_, RTC_BUFFER_TYPE_VERTEX, 0);
    rtcCommitGeometry(skinGeom_);
    if (fibreGeom_ != nullptr) {
      skinCage_ = pose.skinPositions;
      skinNormals_ = pose.skinNormals;
      updateFibres();
    }
  }
  if (upperTeethGeom_ != nullptr && pose.head != upperTeethHead_) {
    // The upper teeth turn with the head; back at the identity they get the rest
    // positions and normals themselves, bit for bit.
    const std::vector<glm::vec3>& rest = face_.upperTeeth.positions;
    auto* v = reinterpret_cast<glm::vec3*>(upperTeethVertices_);
    std::vector<glm::vec3>& normals = parts_[static_cast<std::size_t>(upperTeethPart_)].normals;
    if (pose.head == glm::mat4(1.0f)) {
      std::memcpy(v, rest.data(), rest.size() * sizeof(glm::vec3));
      normals = upperTeethRestNormals_;
    } else {
      const glm::mat3 n = normalMatrixOf(pose.head);
      for (std::size_t i = 0; i < rest.size(); ++i) {
        v[i] = glm::vec3(pose.head * glm::vec4(rest[i], 1.0f));
        normals[i] = n * upperTeethRestNormals_[i];
      }
    }
    upperTeethHead_ = pose.head;
    rtcUpdateGeometryBuffer(upperTeethGeom_, RTC_BUFFER_TYPE_VERTEX, 0);
    rtcCommitGeometry(upperTeethGeom_);
  }
  if (lowerTeethInst_ != nullptr) setTransform(lowerTeethInst_, lowerTeethPart_, pose.lowerTeeth);
  for (std::size_t i = 0; i < 2; ++i) {
    if (eyeInst_[i] != nullptr) setTransform(eyeInst_[i], eyePart_[i], pose.eyes[i]);
  }
}

void FaceGeometry::commit() {
  if (fibresOnly_ != nullptr && fibresOn_) rtcCommitScene(fibresOnly_);  // before its instance
  rtcCommitScene(top_);
  rtcCommitScene(occluders_);
  Device::get().check("committing the scene");
}

glm::vec3 shadingNormal(const Part& part, glm::uvec3 tri, glm::vec3 bary) {
  return bary.x * part.normals[tri.x] + bary.y * part.normals[tri.y] + bary.z * part.normals[tri.z];
}

Hit FaceGeometry::fibreSurface(const RTCRayHit& rh, glm::vec3* shadowOrigin) const {
  // The segment's fibre, and the Bézier's parameter at the hit.
  const std::size_t fibre = rh.hit.primID / kFibreSegments;
  const float u = (static_cast<float>(rh.hit.primID % kFibreSegments) + rh.hit.u) /
                  static_cast<float>(kFibreSegments);
  const glm::vec4* cp = &fibreCurves_[fibre * deform::kFibreControlPoints];
  const glm::vec3 dir(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z);
  glm::vec3 t = deform::bezierTangent(cp, u);
  const float tl = glm::length(t);
  t = tl > 0.0f ? t / tl : glm::vec3(0.0f, 1.0f, 0.0f);
  // The ribbon's normal: towards the ray's origin, across the fibre.
  const glm::vec3 toEye = -dir / glm::length(dir);
  glm::vec3 n = toEye - glm::dot(toEye, t) * t;
  const float nl = glm::length(n);
  n = nl > 1e-6f ? n / nl : toEye;
  Hit h;
  h.distance = rh.ray.tfar;
  h.position = glm::vec3(rh.ray.org_x, rh.ray.org_y, rh.ray.org_z) + rh.ray.tfar * dir;
  h.normal = n;
  h.geometricNormal = n;
  h.material = face::Material::kHair;
  h.fibre = true;
  h.fibreKind = face_.fibres.fibres[fibre].kind;
  h.tangent = t;
  // The fibres near the root lie under the others: less of the sky reaches them.
  h.ao = 0.35f + 0.65f * u;
  if (shadowOrigin != nullptr) *shadowOrigin = h.position;
  return h;
}

Hit FaceGeometry::surface(const RTCRayHit& rh, glm::vec3* shadowOrigin) const {
  if (hitFibre(rh)) return fibreSurface(rh, shadowOrigin);
  const Part& part = parts_[static_cast<std::size_t>(partIndex(rh))];
  const glm::uvec3 tri = part.mesh->triangles[rh.hit.primID];
  const float u = rh.hit.u;
  const float v = rh.hit.v;
  const float w = 1.0f - u - v;
  const glm::vec3 p0 = part.positions[tri.x];
  const glm::vec3 p1 = part.positions[tri.y];
  const glm::vec3 p2 = part.positions[tri.z];
  glm::vec3 p = w * p0 + u * p1 + v * p2;
  glm::vec3 ng = glm::cross(p1 - p0, p2 - p0);
  face::Material material = rh.hit.primID < part.mesh->materials.size()
                                ? part.mesh->materials[rh.hit.primID]
                                : face::Material::kSkin;
  const SurfaceAttributes attributes = part.attributes.interpolate(tri, {w, u, v});
  glm::vec3 n = shadingNormal(part, tri, {w, u, v});
  Hit h;
  if (part.eye.valid) {
    // The eye: what the ray sees through the cornea (render/eye.h), in the eye's frame.
    const glm::mat4 toEye = glm::inverse(part.toWorld);
    const glm::vec3 o(toEye * glm::vec4(rh.ray.org_x, rh.ray.org_y, rh.ray.org_z, 1.0f));
    const glm::vec3 d =
        glm::normalize(glm::mat3(toEye) * glm::vec3(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z));
    const EyeLook look = eyeLook(part.eye, o, d, p, glm::normalize(n));
    material = look.material;
    n = look.normal;
    h.albedoScale = look.albedoScale;
    h.cornea = look.cornea;
    if (look.cornea) h.corneaNormal = glm::normalize(part.normalToWorld * look.corneaNormal);
  }
  if (part.instanced) {
    p = glm::vec3(part.toWorld * glm::vec4(p, 1.0f));
    ng = part.normalToWorld * ng;
    n = part.normalToWorld * n;
  }
  const glm::vec3 dir(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z);
  const float ngLen = glm::length(ng);
  ng = ngLen > 0.0f ? ng / ngLen : -dir;
  if (glm::dot(ng, dir) > 0.0f) ng = -ng;
  const float nLen = glm::length(n);
  n = nLen > 0.0f ? n / nLen : ng;
  const bool flipped = glm::dot(n, ng) < 0.0f;
  if (flipped) n = -n;
  if (shadowOrigin != nullptr) {
    const float sign = flipped ? -1.0f : 1.0f;
    glm::vec3 q = terminatorOrigin(
        {p0, p1, p2},
        {sign * part.normals[tri.x], sign * part.normals[tri.y], sign * part.normals[tri.z]},
        {w, u, v});
    if (part.instanced) q = glm::vec3(part.toWorld * glm::vec4(q, 1.0f));
    *shadowOrigin = q + ng * kShadowOffsetMm;
  }
  // The wrinkle map tilts the skin's shading normal in the grooves and darkens their
  // floors a little (face::Wrinkle); it lies on the rest pose, so it moves with the skin.
  if (!wrinkles_.empty() && partIndex(rh) == skinPart_ &&
      (material == face::Material::kSkin || material == face::Material::kBrow)) {
    const auto& rest = skinRest().positions;
    const WrinkleShade ws = wrinkles_.shade(w * rest[tri.x] + u * rest[tri.y] + v * rest[tri.z], n, wrinkleStrengths_);
    n = ws.normal;
    h.ao *= 1.0f - kWrinkleCreaseOcclusion * ws.crease;
  }
  // The rest point for the skin's detail (skin.h), the same way as the wrinkles'.
  if (partIndex(rh) == skinPart_) {
    const auto& rest = skinRest().positions;
    const glm::vec3 r0 = rest[tri.x], r1 = rest[tri.y], r2 = rest[tri.z];
    h.hasRest = true;
    h.restPosition = w * r0 + u * r1 + v * r2;
    h.restGradientToWorld = restGradientMap({r0, r1, r2}, {p0, p1, p2});
  }
  h.distance = rh.ray.tfar;
  h.position = p;
  h.normal = n;
  h.geometricNormal = ng;
  h.material = material;
  h.backFacing = flipped;
  if (!part.ao.empty()) h.ao *= w * part.ao[tri.x] + u * part.ao[tri.y] + v * part.ao[tri.z];
  h.attributes = attributes;
  return h;
}

glm::vec3 FaceGeometry::outwardFacetNormal(const RTCRayHit& rh) const {
  // A fibre is always a front face: whatever it is in the way of shadows.
  if (hitFibre(rh)) return -glm::vec3(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z);
  const Part& part = parts_[static_cast<std::size_t>(partIndex(rh))];
  const glm::uvec3 tri = part.mesh->triangles[rh.hit.primID];
  const glm::vec3 p0 = part.positions[tri.x];
  glm::vec3 ng = glm::cross(part.positions[tri.y] - p0, part.positions[tri.z] - p0);
  const glm::vec3 ns = part.normals[tri.x] + part.normals[tri.y] + part.normals[tri.z];
  if (glm::dot(ng, ns) < 0.0f) ng = -ng;
  return part.instanced ? part.normalToWorld * ng : ng;
}

}  // namespace faceanim::render
