// The default face's fibres (face::Fibres): scalp hair on the hair cap, the eyebrows on
// the brow band of landmarks.h, the eyelashes along the lid margins. Roots are spread by
// area with a fixed-seed generator; each fibre's direction comes from a direction field
// (hair combed back and away from a side parting, brows lateral with a rising head,
// lashes out and curling away from the eye), its shape is shared within a clump, and
// every fibre is checked against the rest skin: one that would pass within
// kMinClearanceMm of it is raised, then shortened, then dropped. The skin checked is both
// the mesh itself (rendered with [skin] subdivision = 0) and its Loop subdivision as the
// renderer traces it by default, with the fibre rooted on that surface as the renderer
// roots it (render::LoopSubdivision::locate).

#include "deform/fibres.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>
#include <memory>
#include <vector>

#include "core/face_state.h"
#include "deform/deform.h"
#include "deform/normals.h"
#include "facegen.h"
#include "landmarks.h"
#include "render/subdivision.h"

namespace faceanim::facegen {

namespace {

using face::Fibre;
using face::FibreKind;
using face::Material;
using glm::vec3;

/// How close a fibre may come to the skin past its root (mm).
constexpr float kMinClearanceMm = 0.25f;

/// A small deterministic generator (SplitMix64): the same fibres on every platform,
/// unlike the standard distributions.
class Random {
 public:
  explicit Random(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  float uniform() { return static_cast<float>(next() >> 40) * (1.0f / 16777216.0f); }
  float range(float lo, float hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t s_;
};

constexpr float kPi = 3.14159265358979f;
constexpr float degToRad(float deg) {
  return deg * kPi / 180.0f;
}

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

/// Where a root lies and the frame the fibre's angles are measured in.
struct Root {
  Fibre fibre;
  deform::FibreFrame frame;
};

/// `count` roots spread over `triangles` by area.
std::vector<Root> spreadRoots(const face::Face& face, const std::vector<vec3>& normals,
                              const std::vector<std::uint32_t>& triangles, std::size_t count,
                              FibreKind kind, Random& rng) {
  std::vector<double> cdf;
  double total = 0.0;
  for (std::uint32_t t : triangles) {
    const glm::uvec3 tri = face.skin.triangles[t];
    const vec3& a = face.skin.positions[tri.x];
    total += 0.5 * static_cast<double>(glm::length(
                       glm::cross(face.skin.positions[tri.y] - a, face.skin.positions[tri.z] - a)));
    cdf.push_back(total);
  }
  std::vector<Root> roots;
  if (triangles.empty()) return roots;
  for (std::size_t i = 0; i < count; ++i) {
    // Stratified over the area so the roots spread evenly.
    const double x = (static_cast<double>(i) + static_cast<double>(rng.uniform())) /
                     static_cast<double>(count) * total;
    const std::size_t k = std::min<std::size_t>(
        static_cast<std::size_t>(std::lower_bound(cdf.begin(), cdf.end(), x) - cdf.begin()),
        triangles.size() - 1);
    float b1 = rng.uniform(), b2 = rng.uniform();
    if (b1 + b2 > 1.0f) {
      b1 = 1.0f - b1;
      b2 = 1.0f - b2;
    }
    Root r;
    r.fibre.kind = kind;
    r.fibre.triangle = triangles[k];
    r.fibre.bary = {b1, b2};
    r.frame = deform::fibreFrame(face, r.fibre, face.skin.positions, normals);
    roots.push_back(r);
  }
  return roots;
}

/// The azimuth (degrees) of world direction `d` in the root's tangent plane.
float azimuthOf(const deform::FibreFrame& f, vec3 d) {
  return std::atan2(glm::dot(d, f.bitangent), glm::dot(d, f.tangent)) * (180.0f / 3.14159265f);
}

float round(float v, float step) {
  return std::round(v / step) * step;
}

/// Stores the parameters at the precision the file keeps, so that what is checked here
/// is what is loaded.
void quantise(Fibre& f) {
  f.bary = {round(f.bary.x, 1e-4f), round(f.bary.y, 1e-4f)};
  if (f.bary.x + f.bary.y > 1.0f) f.bary.y = 1.0f - f.bary.x;
  f.lengthMm = round(f.lengthMm, 0.01f);
  f.azimuthDeg = round(f.azimuthDeg, 0.1f);
  f.elevationDeg = round(f.elevationDeg, 0.1f);
  f.curvaturePerMm = round(f.curvaturePerMm, 1e-4f);
}

/// A skin pose a fibre must clear: its positions, normals and distance field, and the
/// box round the skin that moved from the rest pose (a fibre far from it is checked at
/// rest only).
struct CheckPose {
  std::vector<vec3> positions, normals;
  std::unique_ptr<deform::SurfaceDistance> distance;
  /// The same for the traced skin, the subdivision `traced` of the pose's skin.
  const render::LoopSubdivision* traced = nullptr;
  std::vector<vec3> tracedPositions, tracedNormals;
  std::unique_ptr<deform::SurfaceDistance> tracedDistance;
  bool rest = false;
  vec3 movedLo{1e9f}, movedHi{-1e9f};
};

/// The smallest signed distance to the skin of `pose` along the fibre from fromU on,
/// as it is traced (straight segments, deform::tracedFibrePoint), at u = 0.05·i.
float clearance(const face::Face& face, const Fibre& fb, const CheckPose& pose, float fromU) {
  glm::vec4 cp[deform::kFibreControlPoints];
  deform::fibreCurve(fb, 0.0f, 0.0f, deform::fibreFrame(face, fb, pose.positions, pose.normals),
                     cp);
  glm::vec4 tracedCp[deform::kFibreControlPoints];
  const render::LoopSubdivision::SurfacePoint sp = pose.traced->locate(fb.triangle, fb.bary);
  const deform::FibreAnchor anchor{pose.traced->mesh.triangles[sp.triangle], sp.weights};
  deform::fibreCurve(fb, 0.0f, 0.0f,
                     deform::fibreFrameOn(face, fb, anchor, pose.positions, pose.tracedPositions,
                                          pose.tracedNormals),
                     tracedCp);
  float m = 1e9f;
  for (int i = 1; i <= 20; ++i) {
    const float u = 0.05f * static_cast<float>(i);
    if (u + 1e-4f < fromU) continue;
    m = std::min(m, pose.distance->signedDistance(deform::tracedFibrePoint(cp, u)));
    m = std::min(m, pose.tracedDistance->signedDistance(deform::tracedFibrePoint(tracedCp, u)));
  }
  return m;
}

float clearance(const face::Face& face, const Fibre& fb, const std::vector<const CheckPose*>& poses,
                float fromU) {
  float m = 1e9f;
  for (const CheckPose* p : poses) m = std::min(m, clearance(face, fb, *p, fromU));
  return m;
}

/// Raises the fibre (then shortens it) until it clears the skin in every pose; false
/// when it cannot.
bool fitAboveSkin(const face::Face& face, Fibre& fb, const std::vector<const CheckPose*>& poses,
                  float fromU, float maxElevationDeg) {
  for (int shorten = 0; shorten < 4; ++shorten) {
    const float startElevation = fb.elevationDeg;
    for (int raise = 0; raise < 12; ++raise) {
      quantise(fb);
      if (clearance(face, fb, poses, fromU) >= kMinClearanceMm) return true;
      if (fb.elevationDeg >= maxElevationDeg) break;
      fb.elevationDeg = std::min(maxElevationDeg, fb.elevationDeg + 4.0f);
    }
    fb.elevationDeg = startElevation;
    fb.lengthMm *= 0.75f;
  }
  return false;
}

void scalpHair(const face::Face& face, const std::vector<vec3>& normals,
               const std::vector<const CheckPose*>& poses, std::vector<Fibre>& out) {
  std::vector<std::uint32_t> tris;
  for (std::uint32_t t = 0; t < face.skin.triangles.size(); ++t)
    if (face.skin.materials[t] == Material::kHair) tris.push_back(t);
  Random rng(0x4841495200000001ull);
  constexpr std::size_t kHairs = 24000;
  std::vector<Root> roots = spreadRoots(face, normals, tris, kHairs, FibreKind::kHair, rng);
  // Clumps: every hair takes the shape of its clump, the nearest of kClumps seed roots,
  // with a little of its own.
  constexpr std::size_t kClumps = 1600;
  struct Clump {
    vec3 at;
    float lengthScale, elevation, curl, turnDeg;
  };
  std::vector<Clump> clumps;
  for (std::size_t c = 0; c < kClumps && c < roots.size(); ++c) {
    const Root& r = roots[(c * roots.size()) / kClumps];
    clumps.push_back({r.frame.root, rng.range(0.85f, 1.15f), rng.range(10.0f, 20.0f),
                      rng.range(0.7f, 1.2f), rng.range(-12.0f, 12.0f)});
  }
  constexpr float kPartX = 24.0f;  // the side parting, on the face's left
  for (Root& r : roots) {
    const vec3 p = r.frame.root;
    const Clump* clump = &clumps[0];
    float best = 1e30f;
    for (const Clump& c : clumps) {
      const float d = glm::dot(c.at - p, c.at - p);
      if (d < best) {
        best = d;
        clump = &c;
      }
    }
    // Combed away from the parting and down the sides and back; the front swept back.
    const float side = p.x < kPartX ? -1.0f : 1.0f;
    const float front = smoothstep(-40.0f, 5.0f, p.z);
    const vec3 down(side * 0.7f, -1.0f, -0.35f);
    const vec3 back(side * 0.55f, 0.1f, -1.0f);
    vec3 d = glm::normalize((1.0f - front) * down + front * back);
    const float lengthMm = (p.y > 60.0f   ? 48.0f
                            : p.y > 20.0f ? 40.0f
                                          : 30.0f) -
                           8.0f * smoothstep(0.0f, -40.0f, p.y);
    Fibre& f = r.fibre;
    f.lengthMm = lengthMm * clump->lengthScale * rng.range(0.9f, 1.05f);
    f.azimuthDeg = azimuthOf(r.frame, d) + clump->turnDeg + rng.range(-4.0f, 4.0f);
    f.elevationDeg = clump->elevation + rng.range(-3.0f, 3.0f);
    // About the scalp's curvature, so the hair follows the head and stands off it.
    f.curvaturePerMm = clump->curl / 85.0f;
    quantise(f);
    if (fitAboveSkin(face, f, poses, 0.05f, 70.0f)) {
      quantise(f);
      out.push_back(f);
    }
  }
}

void brows(const face::Face& face, const std::vector<vec3>& normals,
           const std::vector<const CheckPose*>& poses, std::vector<Fibre>& out) {
  std::vector<std::uint32_t> tris;
  auto edges = [](float ax, float& lower, float& upper) {
    constexpr int kN = static_cast<int>(sizeof(kBrowX) / sizeof(kBrowX[0]));
    const float x = std::clamp(ax, kBrowX[0], kBrowX[kN - 1]);
    for (int i = 0; i + 1 < kN; ++i) {
      if (x <= kBrowX[i + 1]) {
        const float t = (x - kBrowX[i]) / (kBrowX[i + 1] - kBrowX[i]);
        lower = kBrowLowerY[i] + t * (kBrowLowerY[i + 1] - kBrowLowerY[i]);
        upper = kBrowUpperY[i] + t * (kBrowUpperY[i + 1] - kBrowUpperY[i]);
        return;
      }
    }
  };
  constexpr int kN = static_cast<int>(sizeof(kBrowX) / sizeof(kBrowX[0]));
  for (std::uint32_t t = 0; t < face.skin.triangles.size(); ++t) {
    if (face.skin.materials[t] != Material::kSkin && face.skin.materials[t] != Material::kBrow) continue;
    const glm::uvec3 tri = face.skin.triangles[t];
    const vec3 c =
        (face.skin.positions[tri.x] + face.skin.positions[tri.y] + face.skin.positions[tri.z]) /
        3.0f;
    const float ax = std::abs(c.x);
    if (ax < kBrowX[0] - 1.0f || ax > kBrowX[kN - 1] + 1.0f || c.z < -15.0f) continue;
    float lo = 0.0f, hi = 0.0f;
    edges(ax, lo, hi);
    if (c.y >= lo - 1.5f && c.y <= hi + 1.5f) tris.push_back(t);
  }
  Random rng(0x42524f5700000002ull);
  std::vector<Root> roots = spreadRoots(face, normals, tris, 5000, FibreKind::kBrow, rng);
  for (Root& r : roots) {
    const vec3 p = r.frame.root;
    const float ax = std::abs(p.x);
    float lo = 0.0f, hi = 0.0f;
    edges(ax, lo, hi);
    // Inside the brow's outline, thinning towards its edges and its tail.
    const float mid = 0.5f * (lo + hi), half = std::max(0.5f, 0.5f * (hi - lo));
    const float across = std::abs(p.y - mid) / half;
    const float along = (ax - kBrowX[0]) / (kBrowX[kN - 1] - kBrowX[0]);
    const float keep = (1.0f - smoothstep(0.7f, 1.15f, across)) *
                       (1.0f - 0.5f * smoothstep(0.6f, 1.0f, along)) *
                       smoothstep(-0.04f, 0.03f, along) * (1.0f - smoothstep(0.97f, 1.03f, along));
    if (rng.uniform() >= keep) continue;
    // The head's hairs rise; the body's run to the tail, converging on the midline.
    const float sx = p.x < 0.0f ? -1.0f : 1.0f;
    const float lateral = smoothstep(15.0f, 22.0f, ax);
    const vec3 d = glm::normalize(
        vec3(sx * (0.25f + lateral),
             (1.0f - lateral) * 1.0f + lateral * 0.35f * (mid - p.y) / half + 0.12f, 0.0f));
    Fibre& f = r.fibre;
    f.lengthMm = (lateral < 0.5f ? 5.5f : 8.0f - 2.5f * along) * rng.range(0.85f, 1.15f);
    f.azimuthDeg = azimuthOf(r.frame, d) + rng.range(-10.0f, 10.0f);
    f.elevationDeg = rng.range(14.0f, 22.0f);
    f.curvaturePerMm = rng.range(0.04f, 0.07f);
    quantise(f);
    if (fitAboveSkin(face, f, poses, 0.2f, 50.0f)) {
      quantise(f);
      out.push_back(f);
    }
  }
}

void lashes(const face::Face& face, const std::vector<vec3>& normals,
            const std::vector<const CheckPose*>& poses, std::vector<Fibre>& out) {
  // The lid margins: the skin triangles that share a vertex with the conjunctiva (the
  // lips-material lining round each eye) and lie in front of the eyeball's centre.
  std::vector<char> lining(face.skin.positions.size(), 0);
  for (std::uint32_t t = 0; t < face.skin.triangles.size(); ++t) {
    if (face.skin.materials[t] != Material::kLips) continue;
    const glm::uvec3 tri = face.skin.triangles[t];
    for (std::uint32_t v : {tri.x, tri.y, tri.z}) {
      const vec3& p = face.skin.positions[v];
      if (p.y > -20.0f && std::abs(std::abs(p.x) - kEyeX) < 20.0f) lining[v] = 1;
    }
  }
  std::vector<std::uint32_t> upper, lower;
  for (std::uint32_t t = 0; t < face.skin.triangles.size(); ++t) {
    const Material m = face.skin.materials[t];
    if (m != Material::kSkin && m != Material::kBrow) continue;
    const glm::uvec3 tri = face.skin.triangles[t];
    if (!lining[tri.x] && !lining[tri.y] && !lining[tri.z]) continue;
    const vec3 c =
        (face.skin.positions[tri.x] + face.skin.positions[tri.y] + face.skin.positions[tri.z]) /
        3.0f;
    const float ax = std::abs(c.x);
    if (c.z < 4.0f || ax < kLidInnerX + 1.5f || ax > kLidOuterX) continue;
    (c.y > 0.0f ? upper : lower).push_back(t);
  }
  Random rng(0x4c41534800000003ull);
  for (int lid = 0; lid < 2; ++lid) {
    const bool up = lid == 0;
    // Candidates spread over the margin strip (between the lining's edge, where the lid
    // meets the eyeball, and the lid's front); only those on its front third are kept,
    // the two or three rows of lashes at the anterior lid margin: about 135 a lid above,
    // 37 below (the lower lashes sparse, so that they read as strands, not a band).
    std::vector<Root> roots =
        spreadRoots(face, normals, up ? upper : lower, up ? 800 : 210, FibreKind::kLash, rng);
    for (Root& r : roots) {
      const glm::uvec3 tri = face.skin.triangles[r.fibre.triangle];
      const float b1 = r.fibre.bary.x, b2 = r.fibre.bary.y;
      const float front = (1.0f - b1 - b2) * (lining[tri.x] ? 0.0f : 1.0f) +
                          b1 * (lining[tri.y] ? 0.0f : 1.0f) + b2 * (lining[tri.z] ? 0.0f : 1.0f);
      if (front < 0.62f || front > 0.96f) continue;
      const vec3 p = r.frame.root;
      const vec3 n = r.frame.normal;
      const float t =
          std::clamp((std::abs(p.x) - kLidInnerX) / (kLidOuterX - kLidInnerX), 0.0f, 1.0f);
      const float mid = 1.0f - std::abs(2.0f * t - 1.0f);
      // The lash leaves the margin outwards from the eyeball (the lids lie on spheres
      // round it), half way between that and straight ahead, turned down to a pitch
      // (upper lashes a little below the horizontal, lower ones well below it); the arc
      // then bends in the plane of d₀ and n (deform::fibreCurve), up for the upper lid
      // and down for the lower.
      const vec3 fromEye = p - face.eyes[p.x < 0.0f ? 0 : 1].centre;
      vec3 h = glm::normalize(vec3(fromEye.x, 0.0f, fromEye.z)) + vec3(0.0f, 0.0f, 1.0f);
      h = glm::length(h) > 1e-3f ? glm::normalize(h) : vec3(0.0f, 0.0f, 1.0f);
      const float pitch = degToRad(up ? rng.range(-14.0f, -4.0f) : rng.range(-48.0f, -34.0f));
      const vec3 d0 = std::cos(pitch) * h + std::sin(pitch) * vec3(0.0f, 1.0f, 0.0f);
      Fibre& f = r.fibre;
      // Upper lashes 8–12 mm over the middle of the lid, shorter to the corners; the
      // lower ones about half that.
      f.lengthMm = (up ? 6.5f + 5.0f * std::sqrt(mid) : 3.4f + 2.2f * std::sqrt(mid)) *
                   rng.range(0.9f, 1.08f);
      const float sinE = std::clamp(glm::dot(d0, n), -1.0f, 1.0f);
      f.elevationDeg = std::max(8.0f, std::asin(sinE) * (180.0f / kPi));
      f.azimuthDeg = azimuthOf(r.frame, d0) + rng.range(-3.0f, 3.0f);
      // The arc bends towards −n for a positive curvature: the sign that turns it up
      // (upper lid) or down (lower lid). Upper lashes turn 60–80° over their length (the
      // tip points up), lower ones 35–50° (they leave
      // the margin, which faces up, almost along it and end pointing down).
      const vec3 across = n - sinE * d0;
      const bool nUp = across.y > 0.0f;
      const float turn = degToRad(up ? rng.range(60.0f, 80.0f) : rng.range(35.0f, 50.0f));
      const float curl = turn / f.lengthMm;
      f.curvaturePerMm = (nUp == up) ? -curl : curl;
      quantise(f);
      if (fitAboveSkin(face, f, poses, 0.15f, 80.0f)) {
        quantise(f);
        out.push_back(f);
      }
    }
  }
}

}  // namespace

void buildFibres(face::Face& face) {
  std::vector<vec3> normals;
  deform::computeVertexNormals(face.skin.positions, face.skin.triangles, normals);
  // Checked against the outer skin only (the mouth's lining lies inside the head).
  std::vector<glm::uvec3> outer;
  for (std::size_t t = 0; t < face.skin.triangles.size(); ++t) {
    const Material m = face.skin.materials[t];
    if (m != Material::kCavity && m != Material::kTongue && m != Material::kGums)
      outer.push_back(face.skin.triangles[t]);
  }
  // The skin as the renderer traces it by default (render/geometry.cpp).
  const render::LoopSubdivision traced =
      render::loopSubdivide(face.skin, 1, render::kSkinCreaseAngleDeg);
  std::vector<glm::uvec3> tracedOuter;
  for (std::size_t t = 0; t < traced.mesh.triangles.size(); ++t) {
    const Material m = traced.mesh.materials[t];
    if (m != Material::kCavity && m != Material::kTongue && m != Material::kGums)
      tracedOuter.push_back(traced.mesh.triangles[t]);
  }
  auto checkPose = [&](const core::FaceState& state) {
    auto p = std::make_unique<CheckPose>();
    deform::Pose pose = deform::deform(face, state);
    p->positions = std::move(pose.skinPositions);
    p->normals = std::move(pose.skinNormals);
    p->traced = &traced;
    p->tracedPositions.resize(traced.vertexCount());
    traced.apply(p->positions, p->tracedPositions.data());
    deform::computeVertexNormals(p->tracedPositions, traced.mesh.triangles, p->tracedNormals);
    p->tracedDistance =
        std::make_unique<deform::SurfaceDistance>(p->tracedPositions, tracedOuter, 4.0f, 3.0f);
    // A coarse field (3 mm reach): the fibres' samples lie 0.5–2.5 mm apart, so one that
    // enters the skin has a sample within reach; faceanim_fibres_test checks the result
    // with the full reach.
    p->distance = std::make_unique<deform::SurfaceDistance>(p->positions, outer, 4.0f, 3.0f);
    for (std::size_t i = 0; i < p->positions.size(); ++i) {
      if (glm::length(p->positions[i] - face.skin.positions[i]) > 0.01f) {
        p->movedLo = glm::min(p->movedLo, p->positions[i]);
        p->movedHi = glm::max(p->movedHi, p->positions[i]);
      }
    }
    return p;
  };
  const std::unique_ptr<CheckPose> rest = checkPose(core::FaceState{});
  rest->rest = true;
  // The lashes and brows clear the lids at the lids' limits too.
  std::vector<std::unique_ptr<CheckPose>> lidPoses;
  for (float upper : {-1.0f, 1.0f})
    for (float lower : {-1.0f, 1.0f}) {
      core::FaceState s;
      s.lids = {{{upper, lower}, {upper, lower}}};
      lidPoses.push_back(checkPose(s));
    }
  // The brows and lashes clear the skin under each muscle at full contraction.
  for (std::size_t m = 0; m < face.muscles.size(); ++m) {
    core::FaceState s;
    s.contractions.assign(face.muscles.size(), 0.0f);
    s.contractions[m] = face.muscles[m].clampMax;
    lidPoses.push_back(checkPose(s));
  }
  std::vector<const CheckPose*> restOnly{rest.get()};
  std::vector<const CheckPose*> withLids{rest.get()};
  for (const auto& p : lidPoses) withLids.push_back(p.get());
  face::Fibres& fibres = face.fibres;
  fibres.fibres.clear();
  scalpHair(face, normals, restOnly, fibres.fibres);
  brows(face, normals, withLids, fibres.fibres);
  lashes(face, normals, withLids, fibres.fibres);
  fibres.rootRadiusMm = {0.09f, 0.05f, 0.075f};
  fibres.tipRadiusMm = {0.045f, 0.02f, 0.015f};
}

}  // namespace faceanim::facegen
