#include "render/renderer.h"

#include <embree3/rtcore.h>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>

#include "core/error.h"
#include "deform/normals.h"
#include "render/sampling.h"
#include "render/terminator.h"

namespace faceanim::render {

namespace {

constexpr int kTileSize = 16;
constexpr std::uint32_t kSceneSeed = 0x5eed1234U;
constexpr float kShadowOffsetMm = 0.02f;
/// A shadow ray that starts into its own surface (see Renderer::Impl::queueShadowRay)
/// may leave it again within this distance and still count as lit.
constexpr float kMaxTerminatorExitMm = 12.0f;
constexpr unsigned kInvalidId = RTC_INVALID_GEOMETRY_ID;

/// An Embree ray from `origin` along `dir` (unit length) up to `tfar`: every mask bit,
/// no motion blur, `id` for matching it to its sample.
RTCRay makeRay(glm::vec3 origin, glm::vec3 dir, float tfar, unsigned id) {
  RTCRay r;
  r.org_x = origin.x;
  r.org_y = origin.y;
  r.org_z = origin.z;
  r.tnear = 0.0f;
  r.dir_x = dir.x;
  r.dir_y = dir.y;
  r.dir_z = dir.z;
  r.time = 0.0f;
  r.tfar = tfar;
  r.mask = 0xffffffffU;
  r.id = id;
  r.flags = 0;
  return r;
}

/// makeRay for a closest-hit query, with no hit yet.
RTCRayHit makeRayHit(glm::vec3 origin, glm::vec3 dir, float tfar, unsigned id) {
  RTCRayHit rh;
  rh.ray = makeRay(origin, dir, tfar, id);
  rh.hit.geomID = kInvalidId;
  rh.hit.instID[0] = kInvalidId;
  return rh;
}

/// The process's one Embree device. Embree reports errors through a callback on any
/// thread; we collect them and throw after the call that caused them (throwing through
/// Embree's C frames would be undefined).
class Device {
 public:
  static Device& get() {
    static Device device;
    return device;
  }

  RTCDevice handle() const { return device_; }

  /// Throws core::InternalError if Embree reported an error since the last check.
  void check(const char* what) {
    std::string message;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      message.swap(errors_);
    }
    if (!message.empty()) {
      throw core::InternalError(fmt::format("Embree failed while {}: {}", what, message));
    }
  }

  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

 private:
  Device() {
    device_ = rtcNewDevice(nullptr);
    if (device_ == nullptr) {
      throw core::InternalError(fmt::format("cannot create the Embree device (error {})",
                                            static_cast<int>(rtcGetDeviceError(nullptr))));
    }
    rtcSetDeviceErrorFunction(device_, &Device::onError, this);
  }
  ~Device() { rtcReleaseDevice(device_); }

  static void onError(void* self, RTCError code, const char* text) {
    auto* d = static_cast<Device*>(self);
    std::lock_guard<std::mutex> lock(d->mutex_);
    if (!d->errors_.empty()) d->errors_ += "; ";
    d->errors_ += fmt::format("error {}: {}", static_cast<int>(code), text ? text : "");
  }

  RTCDevice device_ = nullptr;
  std::mutex mutex_;
  std::string errors_;
};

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

/// Tangent frame around unit n.
void basis(glm::vec3 n, glm::vec3& t, glm::vec3& b) {
  // Duff et al. 2017, "Building an Orthonormal Basis, Revisited".
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float c = n.x * n.y * a;
  t = {1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x};
  b = {c, sign + n.y * n.y * a, -n.y};
}

/// x^n for x in (0, 1], n > 0, as 2^(n·log2 x) with cheap polynomial log2 and exp2
/// (relative error about 1e-5 · n; deterministic, unlike a library's vectorised pow).
float fastPow(float x, float n) {
  if (x <= 0.0f) return 0.0f;
  // log2: exponent bits plus a polynomial in the mantissa m ∈ [1, 2).
  std::uint32_t bits;
  std::memcpy(&bits, &x, 4);
  const auto e = static_cast<float>(static_cast<int>((bits >> 23) & 0xffU) - 127);
  bits = (bits & 0x007fffffU) | 0x3f800000U;
  float m;
  std::memcpy(&m, &bits, 4);
  // ln m = 2·atanh(s) = 2(s + s³/3 + s⁵/5 + s⁷/7 + ...), s = (m − 1)/(m + 1) < 1/3.
  const float t = (m - 1.0f) / (m + 1.0f);
  const float t2 = t * t;
  const float lnm = 2.0f * t * (1.0f + t2 * (1.0f / 3.0f + t2 * (0.2f + t2 * (1.0f / 7.0f + t2 / 9.0f))));
  const float log2x = e + lnm * 1.4426950f;
  float y = n * log2x;
  if (y < -126.0f) return 0.0f;
  if (y > 0.0f) y = 0.0f;
  // exp2: integer part into the exponent, fraction by a polynomial.
  int yi = static_cast<int>(y);  // truncates towards zero: ceil for y ≤ 0
  if (static_cast<float>(yi) > y) --yi;
  const auto fl = static_cast<float>(yi);
  const float f = y - fl;
  const float p = 1.0f + f * (0.6931472f + f * (0.2402265f + f * (0.0555041f + f * (0.0096181f + f * (0.0013333f + f * 0.0001540f)))));
  std::uint32_t ebits = static_cast<std::uint32_t>(yi + 127) << 23;
  float scale;
  std::memcpy(&scale, &ebits, 4);
  return p * scale;
}

/// A material's per-call constants, computed once per frame.
struct ShadeConstants {
  float exponent = 1.0f;       ///< Blinn-Phong n = 2/r² − 2
  float specNorm = 1.0f;       ///< (n + 8) / 8
  float glossExponent = 1.0f;  ///< the same for the gloss lobe
  float glossNorm = 1.0f;
  float invWrap = 1.0f;        ///< 1 / (1 + w)
};

float blinnExponent(float roughness) { return std::max(2.0f / (roughness * roughness) - 2.0f, 0.0f); }

ShadeConstants shadeConstants(const MaterialParams& m) {
  ShadeConstants k;
  k.exponent = blinnExponent(m.roughness);
  k.specNorm = (k.exponent + 8.0f) * 0.125f;
  k.glossExponent = blinnExponent(m.glossRoughness);
  k.glossNorm = (k.glossExponent + 8.0f) * 0.125f;
  k.invWrap = 1.0f / (1.0f + m.wrap);
  return k;
}

/// What varies over one material's surface: the albedo (the skin's flush) and the gloss
/// lobe's reflectance (the skin's oily T-zone).
struct SurfaceLook {
  glm::vec3 albedo{0.0f};
  float gloss = 0.0f;
};

SurfaceLook lookAt(const MaterialParams& m, float oil, float flush) {
  SurfaceLook s;
  s.albedo = m.colour * (glm::vec3(1.0f) + flush * (m.flushColour - glm::vec3(1.0f)));
  const float oily = m.oilyGloss < 0.0f ? m.gloss : m.oilyGloss;
  s.gloss = m.gloss + oil * (oily - m.gloss);
  return s;
}

glm::vec3 shade(const MaterialParams& m, const ShadeConstants& k, const SurfaceLook& look,
                glm::vec3 n, glm::vec3 l, glm::vec3 v, glm::vec3 irradiance) {
  const float nDotL = glm::dot(n, l);
  if (nDotL <= -m.wrap) return glm::vec3(0.0f);
  const float lambert = std::max(0.0f, nDotL);
  // Green's wrap lighting: (N·L + w) / (1 + w) ≥ N·L; the extra light is tinted.
  const float wrapped = (nDotL + m.wrap) * k.invWrap;
  glm::vec3 result = look.albedo * (glm::vec3(lambert) + (wrapped - lambert) * m.wrapColour);
  const float f0 = m.specular + look.gloss;
  if (lambert > 0.0f && f0 > 0.0f) {
    const glm::vec3 hv = l + v;
    const glm::vec3 h = hv * (1.0f / std::sqrt(glm::dot(hv, hv)));
    const float nDotH = std::max(0.0f, glm::dot(n, h));
    const float vDotH = std::clamp(glm::dot(v, h), 0.0f, 1.0f);
    const float c = 1.0f - vDotH;
    const float f5 = (c * c) * (c * c) * c;
    // Schlick's Fresnel of the two lobes together, F0 + (1 − F0)(1 − V·H)⁵, shared
    // between them in proportion to their F0 (so grazing light is not reflected twice).
    const float fresnelScale = 1.0f + (1.0f / std::min(f0, 1.0f) - 1.0f) * f5;
    float spec = 0.0f;
    if (m.specular > 0.0f) spec += m.specular * k.specNorm * fastPow(nDotH, k.exponent);
    if (look.gloss > 0.0f) spec += look.gloss * k.glossNorm * fastPow(nDotH, k.glossExponent);
    result += glm::vec3(spec * fresnelScale * lambert);
  }
  return result * irradiance;
}

}  // namespace

glm::vec3 shadeLight(const MaterialParams& m, glm::vec3 n, glm::vec3 l, glm::vec3 v,
                     glm::vec3 irradiance, float oil, float flush) {
  return shade(m, shadeConstants(m), lookAt(m, oil, flush), n, l, v, irradiance);
}

namespace {

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

}  // namespace

glm::vec2 skinZones(const face::Face& face, glm::vec3 p) {
  // Distances in eye separations from the point between the eyeball centres (63 mm on
  // the default face), so the zones follow any face's proportions.
  const glm::vec3 mid = 0.5f * (face.eyes[0].centre + face.eyes[1].centre);
  float sep = std::abs(face.eyes[1].centre.x - face.eyes[0].centre.x);
  if (!(sep > 1.0f)) sep = 63.0f;
  const glm::vec3 q = (p - mid) / sep;
  const float ax = std::abs(q.x);
  const float front = smoothstep(-0.35f, 0.0f, q.z);
  // Oily: the forehead (above the brows, below the hairline) and the nose.
  const float forehead = smoothstep(0.3f, 0.55f, q.y) * (1.0f - smoothstep(1.0f, 1.35f, q.y)) *
                         (1.0f - smoothstep(0.35f, 0.7f, ax));
  const float nose = smoothstep(-0.8f, -0.62f, q.y) * (1.0f - smoothstep(0.0f, 0.2f, q.y)) *
                     (1.0f - smoothstep(0.1f, 0.28f, ax));
  const float oil = std::max(forehead, nose) * front;
  // Flushed: the cheeks, the nose tip, the ears.
  const float cheek = 1.0f - smoothstep(0.12f, 0.42f, glm::length(glm::vec2(ax - 0.62f, q.y + 0.45f)));
  const float tip = 1.0f - smoothstep(0.08f, 0.25f, glm::length(glm::vec2(q.x, q.y + 0.55f)));
  const float ear = smoothstep(1.0f, 1.12f, ax) * (1.0f - smoothstep(0.25f, 0.5f, std::abs(q.y + 0.3f)));
  const float flush = std::max(std::max(cheek, tip) * front, ear);
  return {oil, flush};
}

struct Renderer::Impl {
  struct Part {
    const face::TriMesh* mesh = nullptr;
    const glm::vec3* positions = nullptr;  ///< object space (Embree's buffer for the skin)
    std::vector<glm::vec3> normals;        ///< object space vertex normals
    bool instanced = false;
    /// An eyeball: iris and pupil are shaded with the normal of the cornea's bulge,
    /// a sphere centred this far in front of the eyeball's centre (its own +z).
    float corneaOffsetMm = 0.0f;
    std::vector<glm::vec2> zones;  ///< the skin's per-vertex (oil, flush), see skinZones
    bool occludable = false;       ///< gets per-vertex ambient occlusion (skin, teeth)
    std::vector<float> ao;         ///< per vertex, 1 = open; empty = no occlusion
    glm::mat4 toWorld{1.0f};
    glm::mat3 normalToWorld{1.0f};
  };

  struct Scratch {
    std::vector<RTCRayHit> rays;
    std::vector<RTCRay> shadowRays;
    std::vector<glm::vec3> pending;  ///< contribution of each shadow ray if unoccluded
    std::vector<std::uint32_t> pendingSample;
    std::vector<RTCRayHit> exitRays;  ///< shadow rays that start into their surface
    std::vector<glm::vec3> exitPending;
    std::vector<std::uint32_t> exitSample;
    std::vector<float> exitDist;  ///< distance to the light sample (infinite: directional)
    std::vector<glm::vec3> colour;   ///< per primary sample
    std::vector<Hit> hits;           ///< one pixel's surfaces
    std::vector<glm::vec3> origins;  ///< one pixel's shadow-ray origins
    std::vector<std::pair<std::uint32_t, glm::vec3>> lit;  ///< shadowed lights to test
  };

  const face::Face& face;
  RTCDevice device = nullptr;
  RTCScene top = nullptr;
  std::vector<RTCScene> childScenes;
  std::vector<RTCGeometry> geometries;
  std::vector<Part> parts;
  std::vector<int> partOfTopGeom;  ///< top-level geometry id → part index (-1 none)
  RTCGeometry skinGeom = nullptr;
  float* skinVertices = nullptr;
  int skinPart = -1;
  int lowerTeethPart = -1;
  std::array<int, 2> eyePart{-1, -1};
  std::array<RTCGeometry, 2> eyeInst{nullptr, nullptr};
  RTCGeometry lowerTeethInst = nullptr;
  std::unique_ptr<tbb::task_arena> arena;
  int arenaThreads = -1;
  tbb::enumerable_thread_specific<Scratch> scratch;

  explicit Impl(const face::Face& f) : face(f), device(Device::get().handle()) {}

  ~Impl() {
    for (RTCGeometry g : geometries) rtcReleaseGeometry(g);
    for (RTCScene s : childScenes) rtcReleaseScene(s);
    if (top != nullptr) rtcReleaseScene(top);
  }

  void attachTop(RTCGeometry g, int part) {
    const unsigned id = rtcAttachGeometry(top, g);
    if (partOfTopGeom.size() <= id) partOfTopGeom.resize(id + 1, -1);
    partOfTopGeom[id] = part;
  }

  int addPart(const face::TriMesh& mesh, const glm::vec3* positions, bool instanced) {
    Part p;
    p.mesh = &mesh;
    p.positions = positions;
    p.instanced = instanced;
    deform::computeVertexNormals(mesh.positions, mesh.triangles, p.normals);
    parts.push_back(std::move(p));
    return static_cast<int>(parts.size()) - 1;
  }

  /// A rigid mesh in its own scene, placed by an instance in the top scene.
  RTCGeometry addInstance(const face::TriMesh& mesh, RTCScene& child, int& part) {
    if (child == nullptr) {
      child = rtcNewScene(device);
      childScenes.push_back(child);
      RTCGeometry g = newTriangles(device, mesh, RTC_BUILD_QUALITY_HIGH, nullptr);
      rtcAttachGeometry(child, g);
      geometries.push_back(g);
      rtcCommitScene(child);
    }
    part = addPart(mesh, mesh.positions.data(), true);
    RTCGeometry inst = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(inst, child);
    rtcSetGeometryTimeStepCount(inst, 1);
    const glm::mat4 identity(1.0f);
    rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &identity[0][0]);
    rtcCommitGeometry(inst);
    geometries.push_back(inst);
    attachTop(inst, part);
    return inst;
  }

  void build() {
    top = rtcNewScene(device);
    rtcSetSceneFlags(top, RTC_SCENE_FLAG_DYNAMIC);
    rtcSetSceneBuildQuality(top, RTC_BUILD_QUALITY_LOW);

    if (!face.skin.triangles.empty()) {
      // Refit beats a rebuild for a deforming mesh of fixed topology (docs/performance.md, "Renderer stages").
      skinGeom = newTriangles(device, face.skin, RTC_BUILD_QUALITY_REFIT, &skinVertices);
      geometries.push_back(skinGeom);
      skinPart = addPart(face.skin, reinterpret_cast<const glm::vec3*>(skinVertices), false);
      // At rest, so that the zones move with the skin.
      std::vector<glm::vec2>& zones = parts[static_cast<std::size_t>(skinPart)].zones;
      zones.reserve(face.skin.positions.size());
      for (const glm::vec3& p : face.skin.positions) zones.push_back(skinZones(face, p));
      attachTop(skinGeom, skinPart);
      parts[static_cast<std::size_t>(skinPart)].occludable = true;
    }
    if (!face.upperTeeth.triangles.empty()) {
      RTCGeometry g = newTriangles(device, face.upperTeeth, RTC_BUILD_QUALITY_HIGH, nullptr);
      geometries.push_back(g);
      const int part = addPart(face.upperTeeth, face.upperTeeth.positions.data(), false);
      parts[static_cast<std::size_t>(part)].occludable = true;
      attachTop(g, part);
    }
    if (!face.lowerTeeth.triangles.empty()) {
      RTCScene child = nullptr;
      lowerTeethInst = addInstance(face.lowerTeeth, child, lowerTeethPart);
      parts[static_cast<std::size_t>(lowerTeethPart)].occludable = true;
    }
    if (!face.eyeball.triangles.empty()) {
      RTCScene child = nullptr;
      for (std::size_t i = 0; i < 2; ++i) {
        eyeInst[i] = addInstance(face.eyeball, child, eyePart[i]);
        // The cornea's centre of curvature is ~5.5 mm in front of a 12 mm eyeball's.
        parts[static_cast<std::size_t>(eyePart[i])].corneaOffsetMm = 0.45f * face.eyes[i].radiusMm;
      }
    }
    Device::get().check("building the scene");
  }

  void setTransform(RTCGeometry inst, int part, const glm::mat4& m) {
    rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &m[0][0]);
    rtcCommitGeometry(inst);
    parts[part].toWorld = m;
    parts[part].normalToWorld = normalMatrixOf(m);
  }

  void setPose(const deform::Pose& pose) {
    if (skinGeom != nullptr) {
      if (pose.skinPositions.size() != face.skin.positions.size() ||
          pose.skinNormals.size() != face.skin.positions.size()) {
        throw core::InternalError(fmt::format(
            "pose has {} positions and {} normals for a skin of {} vertices",
            pose.skinPositions.size(), pose.skinNormals.size(), face.skin.positions.size()));
      }
      std::memcpy(skinVertices, pose.skinPositions.data(),
                  pose.skinPositions.size() * sizeof(glm::vec3));
      parts[skinPart].normals = pose.skinNormals;
      rtcUpdateGeometryBuffer(skinGeom, RTC_BUFFER_TYPE_VERTEX, 0);
      rtcCommitGeometry(skinGeom);
    }
    aoDirty = true;
    if (lowerTeethInst != nullptr) setTransform(lowerTeethInst, lowerTeethPart, pose.lowerTeeth);
    for (std::size_t i = 0; i < 2; ++i) {
      if (eyeInst[i] != nullptr) setTransform(eyeInst[i], eyePart[i], pose.eyes[i]);
    }
  }

  void commit() {
    rtcCommitScene(top);
    Device::get().check("committing the scene");
  }

  tbb::task_arena& arenaFor(int threads) {
    if (!arena || arenaThreads != threads) {
      // Copied first: task_arena::automatic has no out-of-line definition to bind to.
      const int automatic = tbb::task_arena::automatic;
      arena = std::make_unique<tbb::task_arena>(threads > 0 ? threads : automatic);
      arenaThreads = threads;
    }
    return *arena;
  }

  int partIndex(const RTCRayHit& rh) const {
    const unsigned topId = rh.hit.instID[0] != kInvalidId ? rh.hit.instID[0] : rh.hit.geomID;
    return partOfTopGeom[topId];
  }

  /// The surface at a primary hit, in world space. `shadowOrigin`, when given,
  /// receives where shadow rays that leave the facet's plane should start: the hit
  /// moved onto the smooth surface that the vertex normals describe (terminatorOrigin,
  /// Hanika 2021), so that coarse facets do not shadow their neighbours' smooth shading,
  /// and lifted off it along the geometric normal.
  Hit surface(const RTCRayHit& rh, glm::vec3* shadowOrigin = nullptr) const {
    const Part& part = parts[static_cast<std::size_t>(partIndex(rh))];
    const glm::uvec3 tri = part.mesh->triangles[rh.hit.primID];
    const float u = rh.hit.u;
    const float v = rh.hit.v;
    const float w = 1.0f - u - v;
    const glm::vec3 p0 = part.positions[tri.x];
    const glm::vec3 p1 = part.positions[tri.y];
    const glm::vec3 p2 = part.positions[tri.z];
    glm::vec3 p = w * p0 + u * p1 + v * p2;
    glm::vec3 ng = glm::cross(p1 - p0, p2 - p0);
    glm::vec3 n = w * part.normals[tri.x] + u * part.normals[tri.y] + v * part.normals[tri.z];
    const face::Material material = rh.hit.primID < part.mesh->materials.size()
                                        ? part.mesh->materials[rh.hit.primID]
                                        : face::Material::kSkin;
    if (part.corneaOffsetMm > 0.0f &&
        (material == face::Material::kIris || material == face::Material::kPupil)) {
      // A flat or slightly domed iris seen through a curved cornea: shade it with the
      // cornea's normal, which puts the key light's highlight near the pupil.
      n = p - glm::vec3(0.0f, 0.0f, part.corneaOffsetMm);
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
    Hit h;
    h.distance = rh.ray.tfar;
    h.position = p;
    h.normal = n;
    h.geometricNormal = ng;
    h.material = material;
    h.backFacing = flipped;
    if (!part.ao.empty()) h.ao = w * part.ao[tri.x] + u * part.ao[tri.y] + v * part.ao[tri.z];
    if (!part.zones.empty() && material == face::Material::kSkin) {
      const glm::vec2 z = w * part.zones[tri.x] + u * part.zones[tri.y] + v * part.zones[tri.z];
      h.oil = z.x;
      h.flush = z.y;
    }
    return h;
  }

  /// The outward (vertex normals' side) normal of the facet a ray hit, world space, not
  /// unit.
  glm::vec3 outwardFacetNormal(const RTCRayHit& rh) const {
    const Part& part = parts[static_cast<std::size_t>(partIndex(rh))];
    const glm::uvec3 tri = part.mesh->triangles[rh.hit.primID];
    const glm::vec3 p0 = part.positions[tri.x];
    glm::vec3 ng = glm::cross(part.positions[tri.y] - p0, part.positions[tri.z] - p0);
    const glm::vec3 ns = part.normals[tri.x] + part.normals[tri.y] + part.normals[tri.z];
    if (glm::dot(ng, ns) < 0.0f) ng = -ng;
    return part.instanced ? part.normalToWorld * ng : ng;
  }

  /// Per-vertex ambient occlusion (the fraction of kAoRays cosine-distributed rays
  /// that travel `distanceMm` unblocked) of every occludable part at the current pose.
  /// Each vertex's rays are fixed (a hash of its index turns the pattern), so the
  /// result does not depend on threads.
  static constexpr std::uint32_t kAoRays = 8;
  std::array<glm::vec3, kAoRays> aoDirections{};
  bool aoDirty = true;
  float aoDistance = -1.0f;
  tbb::enumerable_thread_specific<std::vector<RTCRay>> aoRays;

  void updateOcclusion(float distanceMm) {
    if (distanceMm <= 0.0f) {
      for (Part& p : parts) p.ao.clear();
      aoDistance = distanceMm;
      return;
    }
    if (!aoDirty && aoDistance == distanceMm) return;
    if (aoDirections[0] == glm::vec3(0.0f)) {
      for (std::uint32_t k = 0; k < kAoRays; ++k) {
        const glm::vec2 d = concentricDisc(cmj(k, kAoRays, hash32(kSceneSeed ^ 0xa0U)));
        aoDirections[k] = {d.x, d.y, std::sqrt(std::max(0.0f, 1.0f - glm::dot(d, d)))};
      }
    }
    constexpr std::size_t kBlock = 128;
    for (Part& part : parts) {
      if (!part.occludable) continue;
      const std::size_t n = part.mesh->positions.size();
      part.ao.resize(n);
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kBlock), [&](const tbb::blocked_range<std::size_t>& r) {
        std::vector<RTCRay>& rays = aoRays.local();
        rays.clear();
        for (std::size_t v = r.begin(); v != r.end(); ++v) {
          glm::vec3 p = part.positions[v];
          glm::vec3 nv = part.normals[v];
          if (part.instanced) {
            p = glm::vec3(part.toWorld * glm::vec4(p, 1.0f));
            nv = part.normalToWorld * nv;
          }
          const float len = glm::length(nv);
          nv = len > 0.0f ? nv / len : glm::vec3(0.0f, 0.0f, 1.0f);
          glm::vec3 t, b;
          basis(nv, t, b);
          const glm::vec2 rot = rotations[hash32(static_cast<std::uint32_t>(v)) % kRotations];
          const glm::vec3 o = p + nv * (4.0f * kShadowOffsetMm);
          for (const glm::vec3& d : aoDirections) {
            const float x = rot.x * d.x - rot.y * d.y;
            const float y = rot.y * d.x + rot.x * d.y;
            const glm::vec3 dir = x * t + y * b + d.z * nv;
            rays.push_back(makeRay(o, dir, distanceMm, 0));
          }
        }
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        rtcOccluded1M(top, &ctx, rays.data(), static_cast<unsigned>(rays.size()), sizeof(RTCRay));
        for (std::size_t v = r.begin(); v != r.end(); ++v) {
          std::uint32_t open = 0;
          for (std::uint32_t k = 0; k < kAoRays; ++k) {
            if (rays[(v - r.begin()) * kAoRays + k].tfar >= 0.0f) ++open;
          }
          part.ao[v] = static_cast<float>(open) * (1.0f / static_cast<float>(kAoRays));
        }
      });
    }
    aoDirty = false;
    aoDistance = distanceMm;
  }

  /// A light with what every sample needs precomputed.
  struct PreparedLight {
    const Light* light = nullptr;
    glm::vec3 irradiance{0.0f};
    glm::vec3 tangent{0.0f};    ///< directional: the source's disc axes,
    glm::vec3 bitangent{0.0f};  ///< scaled by tan(angle)
    bool soft = false;
  };

  /// Sample patterns: kPatterns correlated multi-jittered sets of spp points for pixel
  /// positions and as many, mapped to the unit disc, for light positions. A pixel picks
  /// one of each by its seed; a cheap table instead of hashing every sample.
  static constexpr std::uint32_t kPatterns = 256;
  static constexpr std::uint32_t kRotations = 64;
  int patternSpp = 0;
  std::vector<glm::vec2> pixelPatterns;
  std::vector<glm::vec2> lightPatterns;
  std::array<glm::vec2, kRotations> rotations{};
  std::vector<PreparedLight> lights;
  std::array<ShadeConstants, static_cast<std::size_t>(face::Material::kCount)> constants{};

  void prepare(const Scene& scene) {
    if (patternSpp != scene.spp) {
      const auto spp = static_cast<std::uint32_t>(scene.spp);
      pixelPatterns.resize(kPatterns * spp);
      lightPatterns.resize(kPatterns * spp);
      for (std::uint32_t p = 0; p < kPatterns; ++p) {
        for (std::uint32_t k = 0; k < spp; ++k) {
          pixelPatterns[p * spp + k] = cmj(k, spp, hash32(2 * p + 1 + kSceneSeed));
          lightPatterns[p * spp + k] = concentricDisc(cmj(k, spp, hash32(2 * p + 2 + kSceneSeed)));
        }
      }
      for (std::uint32_t r = 0; r < kRotations; ++r) {
        const float a = 6.28318531f * static_cast<float>(r) / static_cast<float>(kRotations);
        rotations[r] = {std::cos(a), std::sin(a)};
      }
      patternSpp = scene.spp;
    }
    for (std::size_t mi = 0; mi < constants.size(); ++mi) constants[mi] = shadeConstants(scene.materials[mi]);
    lights.clear();
    for (const Light& l : scene.lights) {
      PreparedLight pl;
      pl.light = &l;
      pl.irradiance = l.colour * l.intensity;
      pl.soft = l.shadows && (l.kind == LightKind::kDirectional ? l.angleDeg > 0.0f : l.radiusMm > 0.0f);
      if (l.kind == LightKind::kDirectional) {
        basis(l.direction, pl.tangent, pl.bitangent);
        const float r = std::tan(glm::radians(l.angleDeg));
        pl.tangent *= r;
        pl.bitangent *= r;
      }
      lights.push_back(pl);
    }
  }

  /// Where sample k of a pixel aims at light li, and what arrives from there.
  /// Returns false when the point is at the light's centre.
  bool lightSample(const PreparedLight& pl, std::uint32_t li, std::uint32_t k, std::uint32_t spp,
                   std::uint32_t seed, std::uint32_t rot0, bool sampled, glm::vec3 origin,
                   glm::vec3& toLight, float& dist, glm::vec3& irradiance) const {
    const Light& light = *pl.light;
    glm::vec2 disc(0.0f);
    const bool soft = pl.soft && sampled;
    if (soft) {
      const glm::vec2 d = lightPatterns[((seed >> 8) + 97U * li) % kPatterns * spp + k];
      const glm::vec2 rot = rotations[(rot0 + 23U * li) % kRotations];
      disc = {rot.x * d.x - rot.y * d.y, rot.y * d.x + rot.x * d.y};
    }
    irradiance = pl.irradiance;
    dist = std::numeric_limits<float>::infinity();
    if (light.kind == LightKind::kDirectional) {
      toLight = soft ? glm::normalize(light.direction + disc.x * pl.tangent + disc.y * pl.bitangent)
                     : light.direction;
      return true;
    }
    glm::vec3 target = light.position;
    const glm::vec3 d0 = light.position - origin;
    const float centreDist = glm::length(d0);
    if (centreDist <= 0.0f) return false;
    if (soft) {
      glm::vec3 t, b;
      basis(d0 / centreDist, t, b);
      target += light.radiusMm * (disc.x * t + disc.y * b);
    }
    const glm::vec3 d = target - origin;
    dist = glm::length(d);
    if (dist <= 0.0f) return false;
    toLight = d / dist;
    const float scale = 1000.0f / centreDist;
    irradiance *= scale * scale;
    return true;
  }

  /// The direction a shadow ray tests: the light's, raised to at least ~3° above the
  /// surface's tangent plane. Past the terminator, where only wrapped light arrives,
  /// the ray then skims the surface instead of entering it: other geometry (the nose
  /// over the lip) still shadows the wrapped light, the surface itself does not.
  static glm::vec3 aboveHorizon(glm::vec3 toLight, glm::vec3 n) {
    constexpr float kMinSin = 0.05f;
    const float d = glm::dot(toLight, n);
    if (d >= kMinSin) return toLight;
    return glm::normalize(toLight + (kMinSin - d) * n);
  }

  /// Queues the shadow ray of one sample towards one light from the surface `h`.
  ///
  /// The shadow terminator (smooth vertex normals on coarse facets): where the smooth
  /// normal faces the light but the facet's own plane does not (N_g·L < 0), the ray dives
  /// under the mesh and the neighbouring facets shadow a point that the smooth shading
  /// calls lit, in stair steps along the facets. Hanika's offset (terminatorOrigin) only
  /// helps the rays that leave the facet's plane, so those start there. A ray that enters
  /// its surface instead starts just under the facet and is first traced to its closest
  /// hit (renderTile): if that hit is the mesh left again from inside (a back face, seen
  /// by the vertex normals) within kMaxTerminatorExitMm, the shadow test goes on from
  /// there; any other hit (a front face: the nose over the cheek) shadows it. On a convex
  /// patch the smooth surface's shadow line is then reproduced (the ray re-emerges a few
  /// millimetres on); concave creases keep their real shadows. This is the POV-Ray
  /// knowledge base's "ignore shadow hits through the reverse face" rule (The Shadow Line
  /// Artifact), made ordered and local so that nothing inside the head can shadow.
  void queueShadow(Scratch& s, const Hit& h, glm::vec3 liftedOrigin, glm::vec3 toLight,
                   float dist, glm::vec3 contribution, std::size_t sample) const {
    if (!h.backFacing && glm::dot(h.geometricNormal, toLight) < 0.0f) {
      const glm::vec3 o = h.position - h.geometricNormal * kShadowOffsetMm;
      s.exitRays.push_back(makeRayHit(o, toLight, std::isinf(dist) ? dist : dist - kShadowOffsetMm,
                                      static_cast<unsigned>(sample)));
      s.exitPending.push_back(contribution);
      s.exitSample.push_back(static_cast<std::uint32_t>(sample));
      s.exitDist.push_back(dist);
      return;
    }
    queueShadowRay(s, liftedOrigin, toLight, dist, contribution, sample);
  }

  void queueShadowRay(Scratch& s, glm::vec3 origin, glm::vec3 toLight, float dist,
                      glm::vec3 contribution, std::size_t sample) const {
    s.shadowRays.push_back(makeRay(origin, toLight, std::isinf(dist) ? dist : dist - kShadowOffsetMm,
                                   static_cast<unsigned>(sample)));
    s.pending.push_back(contribution);
    s.pendingSample.push_back(static_cast<std::uint32_t>(sample));
  }

  /// Shades the spp samples of one pixel, starting at sample `first` of the tile.
  /// When every sample hits the same part and material with nearly the same normal
  /// (most pixels inside a surface), the lights are evaluated once at the samples' mean
  /// point and only the shadow rays stay per sample (as MSAA does); otherwise each
  /// sample is shaded on its own.
  void shadePixel(const Scene& scene, Scratch& s, std::size_t first, std::uint32_t spp,
                  std::uint32_t seed, std::uint32_t rot0) const {
    s.hits.resize(spp);
    s.origins.resize(spp);
    bool coherent = true;
    int part0 = -1;
    for (std::uint32_t k = 0; k < spp; ++k) {
      const RTCRayHit& rh = s.rays[first + k];
      if (rh.hit.geomID == kInvalidId) {
        coherent = false;
        continue;
      }
      s.hits[k] = surface(rh, &s.origins[k]);
      const int part = partIndex(rh);
      if (k == 0) {
        part0 = part;
      } else if (coherent && (part != part0 || s.hits[k].material != s.hits[0].material ||
                              glm::dot(s.hits[k].normal, s.hits[0].normal) < 0.995f)) {
        coherent = false;
      }
    }

    if (coherent && spp > 1) {
      glm::vec3 n(0.0f), origin(0.0f), eye(0.0f);
      for (std::uint32_t k = 0; k < spp; ++k) {
        const RTCRayHit& rh = s.rays[first + k];
        n += s.hits[k].normal;
        origin += s.origins[k];
        eye -= glm::vec3(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z);
      }
      n = glm::normalize(n);
      eye = glm::normalize(eye);
      origin /= static_cast<float>(spp);
      const face::Material mat = s.hits[0].material;
      const MaterialParams& m = scene.material(mat);
      const ShadeConstants& mk = constants[static_cast<std::size_t>(mat)];
      float oil = 0.0f, flush = 0.0f, ao = 0.0f;
      for (std::uint32_t k = 0; k < spp; ++k) {
        oil += s.hits[k].oil;
        flush += s.hits[k].flush;
        ao += s.hits[k].ao;
      }
      const float invSpp = 1.0f / static_cast<float>(spp);
      const SurfaceLook look = lookAt(m, oil * invSpp, flush * invSpp);
      ao *= invSpp;
      const float up = 0.5f + 0.5f * n.y;
      glm::vec3 base = ao * look.albedo * (scene.ambient.ground + up * (scene.ambient.sky - scene.ambient.ground));
      s.lit.clear();
      for (std::uint32_t li = 0; li < lights.size(); ++li) {
        const PreparedLight& pl = lights[li];
        glm::vec3 toLight, irradiance;
        float dist;
        if (!lightSample(pl, li, 0, spp, seed, rot0, false, origin, toLight, dist, irradiance)) continue;
        const glm::vec3 contribution = shade(m, mk, look, n, toLight, eye, irradiance);
        if (contribution.x <= 0.0f && contribution.y <= 0.0f && contribution.z <= 0.0f) continue;
        if (!pl.light->shadows) {
          base += ao * contribution;
        } else {
          s.lit.push_back({li, contribution});
        }
      }
      for (std::uint32_t k = 0; k < spp; ++k) {
        s.colour[first + k] = base;
        for (const auto& [li, contribution] : s.lit) {
          glm::vec3 toLight, irradiance;
          float dist;
          if (!lightSample(lights[li], li, k, spp, seed, rot0, true, s.origins[k], toLight, dist,
                           irradiance)) {
            continue;
          }
          queueShadow(s, s.hits[k], s.origins[k], aboveHorizon(toLight, n), dist, contribution,
                      first + k);
        }
      }
      return;
    }

    for (std::uint32_t k = 0; k < spp; ++k) {
      const RTCRayHit& rh = s.rays[first + k];
      if (rh.hit.geomID == kInvalidId) continue;
      const Hit& h = s.hits[k];
      const glm::vec3 origin = s.origins[k];
      const MaterialParams& m = scene.material(h.material);
      const ShadeConstants& mk = constants[static_cast<std::size_t>(h.material)];
      const glm::vec3 toEye(-rh.ray.dir_x, -rh.ray.dir_y, -rh.ray.dir_z);
      const SurfaceLook look = lookAt(m, h.oil, h.flush);
      const float up = 0.5f + 0.5f * h.normal.y;
      glm::vec3 c = h.ao * look.albedo * (scene.ambient.ground + up * (scene.ambient.sky - scene.ambient.ground));
      for (std::uint32_t li = 0; li < lights.size(); ++li) {
        const PreparedLight& pl = lights[li];
        glm::vec3 toLight, irradiance;
        float dist;
        if (!lightSample(pl, li, k, spp, seed, rot0, true, origin, toLight, dist, irradiance)) continue;
        const glm::vec3 contribution = shade(m, mk, look, h.normal, toLight, toEye, irradiance);
        if (contribution.x <= 0.0f && contribution.y <= 0.0f && contribution.z <= 0.0f) continue;
        if (!pl.light->shadows) {
          c += h.ao * contribution;
          continue;
        }
        queueShadow(s, h, origin, aboveHorizon(toLight, h.normal), dist, contribution, first + k);
      }
      s.colour[first + k] = c;
    }
  }

  void renderTile(const Scene& scene, const CameraRays& cam, int tile, int tilesX, Image& out) {
    Scratch& s = scratch.local();
    const int x0 = (tile % tilesX) * kTileSize;
    const int y0 = (tile / tilesX) * kTileSize;
    const int x1 = std::min(x0 + kTileSize, scene.width);
    const int y1 = std::min(y0 + kTileSize, scene.height);
    const auto spp = static_cast<std::uint32_t>(scene.spp);
    const std::size_t count = static_cast<std::size_t>(x1 - x0) * static_cast<std::size_t>(y1 - y0) * spp;
    s.rays.resize(count);
    s.colour.assign(count, glm::vec3(0.0f));
    s.shadowRays.clear();
    s.pending.clear();
    s.pendingSample.clear();
    s.exitRays.clear();
    s.exitPending.clear();
    s.exitSample.clear();
    s.exitDist.clear();

    std::size_t i = 0;
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        const std::uint32_t seed = pixelSeed(x, y, kSceneSeed);
        const glm::vec2* pattern = &pixelPatterns[(seed % kPatterns) * spp];
        for (std::uint32_t k = 0; k < spp; ++k, ++i) {
          const Ray r = cam.ray(static_cast<float>(x) + pattern[k].x, static_cast<float>(y) + pattern[k].y);
          s.rays[i] = makeRayHit(r.origin, r.direction, std::numeric_limits<float>::infinity(),
                                 static_cast<unsigned>(i));
        }
      }
    }
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcIntersect1M(top, &ctx, s.rays.data(), static_cast<unsigned>(count), sizeof(RTCRayHit));

    // Shade every hit; lights with shadows queue a shadow ray instead of adding directly.
    i = 0;
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        const std::uint32_t seed = pixelSeed(x, y, kSceneSeed);
        // The light samples of neighbouring pixels are turned by a plastic-constant
        // dither (Roberts' R2 sequence over pixels), so penumbrae look evenly grained.
        const double r2 = static_cast<double>(x) * 0.7548776662466927 +
                          static_cast<double>(y) * 0.5698402909980532;
        const auto rot0 = static_cast<std::uint32_t>((r2 - std::floor(r2)) * kRotations);
        shadePixel(scene, s, i, spp, seed, rot0);
        i += spp;
      }
    }
    if (!s.exitRays.empty()) {
      RTCIntersectContext ectx;
      rtcInitIntersectContext(&ectx);
      rtcIntersect1M(top, &ectx, s.exitRays.data(), static_cast<unsigned>(s.exitRays.size()),
                     sizeof(RTCRayHit));
      for (std::size_t r = 0; r < s.exitRays.size(); ++r) {
        const RTCRayHit& rh = s.exitRays[r];
        const bool hit = rh.hit.geomID != kInvalidId;
        const glm::vec3 dir(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z);
        const glm::vec3 outward = hit ? outwardFacetNormal(rh) : glm::vec3(0.0f);
        switch (classifyTerminatorHit(hit, rh.ray.tfar, outward, dir, kMaxTerminatorExitMm)) {
          case TerminatorHit::kLit:
            s.colour[s.exitSample[r]] += s.exitPending[r];
            break;
          case TerminatorHit::kExit: {
            const glm::vec3 o(rh.ray.org_x, rh.ray.org_y, rh.ray.org_z);
            const float outLen = glm::length(outward);
            const glm::vec3 from = o + rh.ray.tfar * dir + (kShadowOffsetMm / outLen) * outward;
            // The rest of the way to a point light.
            const float rest = s.exitDist[r] - rh.ray.tfar;
            if (rest > kShadowOffsetMm) {
              queueShadowRay(s, from, dir, rest, s.exitPending[r], s.exitSample[r]);
            } else {
              s.colour[s.exitSample[r]] += s.exitPending[r];
            }
            break;
          }
          case TerminatorHit::kShadowed:
            break;
        }
      }
    }
    if (!s.shadowRays.empty()) {
      // Not flagged coherent: Embree 3.13.5's coherent stream path never returned on
      // some tiles' mix of shadow rays (rays that each trace fine alone; seen on the
      // mouth close-up once terminator rays re-start where they leave the mesh).
      RTCIntersectContext sctx;
      rtcInitIntersectContext(&sctx);
      rtcOccluded1M(top, &sctx, s.shadowRays.data(), static_cast<unsigned>(s.shadowRays.size()),
                    sizeof(RTCRay));
      for (std::size_t r = 0; r < s.shadowRays.size(); ++r) {
        if (s.shadowRays[r].tfar >= 0.0f) s.colour[s.pendingSample[r]] += s.pending[r];
      }
    }

    // Box-filter the samples into pixels; alpha is coverage.
    const float inv = 1.0f / static_cast<float>(spp);
    i = 0;
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        glm::vec3 sum(0.0f);
        std::uint32_t hits = 0;
        for (std::uint32_t k = 0; k < spp; ++k, ++i) {
          if (s.rays[i].hit.geomID == kInvalidId) continue;
          sum += s.colour[i];
          ++hits;
        }
        float alpha = static_cast<float>(hits) * inv;
        glm::vec3 rgb = sum * inv;
        if (!scene.background.transparent) {
          rgb += scene.background.colour * (1.0f - alpha);
          alpha = 1.0f;
        }
        float* px = out.at(x, y);
        px[0] = rgb.x;
        px[1] = rgb.y;
        px[2] = rgb.z;
        px[3] = alpha;
      }
    }
  }
};

Renderer::Renderer(const face::Face& face, const Scene& scene)
    : scene_(scene), impl_(std::make_unique<Impl>(face)) {
  impl_->arenaFor(scene_.threads).execute([&] {
    impl_->build();
    impl_->setPose(deform::restPose(face));
    impl_->commit();
  });
}

Renderer::~Renderer() = default;

void Renderer::setScene(const Scene& scene) { scene_ = scene; }

void Renderer::setPose(const deform::Pose& pose) {
  impl_->setPose(pose);
  impl_->arenaFor(scene_.threads).execute([&] { impl_->commit(); });
}

void Renderer::render(Image& out) {
  if (out.width != scene_.width || out.height != scene_.height) {
    out.resize(scene_.width, scene_.height);
  }
  const CameraRays cam(scene_.camera, scene_.width, scene_.height);
  const int tilesX = (scene_.width + kTileSize - 1) / kTileSize;
  const int tilesY = (scene_.height + kTileSize - 1) / kTileSize;
  impl_->prepare(scene_);
  impl_->arenaFor(scene_.threads).execute([&] {
    impl_->updateOcclusion(scene_.ambient.occlusionMm);
    tbb::parallel_for(tbb::blocked_range<int>(0, tilesX * tilesY, 1),
                      [&](const tbb::blocked_range<int>& r) {
                        for (int t = r.begin(); t != r.end(); ++t) {
                          impl_->renderTile(scene_, cam, t, tilesX, out);
                        }
                      });
  });
  Device::get().check("tracing rays");
}

Image Renderer::render(const deform::Pose& pose) {
  setPose(pose);
  Image img;
  render(img);
  return img;
}

std::optional<Hit> Renderer::intersect(glm::vec3 origin, glm::vec3 direction) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = makeRayHit(origin, direction, std::numeric_limits<float>::infinity(), 0);
  rtcIntersect1(impl_->top, &ctx, &rh);
  if (rh.hit.geomID == kInvalidId) return std::nullopt;
  return impl_->surface(rh);
}

bool Renderer::occluded(glm::vec3 from, glm::vec3 to) const {
  const glm::vec3 d = to - from;
  const float dist = glm::length(d);
  if (dist <= 0.0f) return false;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r = makeRay(from, d / dist, dist, 0);
  rtcOccluded1(impl_->top, &ctx, &r);
  return r.tfar < 0.0f;
}

}  // namespace faceanim::render
