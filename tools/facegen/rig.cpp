// The rig of the default face: jaw joints, eyes and the paper's 34 linear muscles
// (section 4.2), placed where the anatomy puts them on this head, and the head's turn
// about the neck.

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <string>
#include <vector>

#include "face/skin_zones.h"
#include "facegen.h"
#include "sculpt.h"

namespace faceanim::facegen {
namespace {

using face::MotionTag;
using face::Muscle;
using glm::vec3;

/// A point on the skin seen from the front at (x, y), `depthMm` under the surface.
vec3 skinPoint(float x, float y, float depthMm) {
  return projectFront(x, y) - vec3(0.0f, 0.0f, depthMm);
}

struct Spec {
  const char* name;
  vec3 v1;        // bony attachment (left side, x > 0)
  vec3 v2;        // insertion (a skin point: x, y in front view; z ignored)
  float v2Depth;  // mm under the skin
  float zoneDeg, rsFrac, rfExtraMm, kMm;
  MotionTag tag;
};

Muscle make(const Spec& s, const std::string& name, float xSign) {
  Muscle m;
  m.name = name;
  m.v1 = {xSign * s.v1.x, s.v1.y, s.v1.z};
  const vec3 v2 = skinPoint(s.v2.x, s.v2.y, s.v2Depth);
  m.v2 = {xSign * v2.x, v2.y, v2.z};
  const float len = glm::length(m.v2 - m.v1);
  m.zoneDeg = s.zoneDeg;
  // Rs near the insertion so that the insertion moves most; Rf beyond it, so the pull
  // reaches a little past the insertion into the lips or brow and fades there.
  m.fallStart = len * s.rsFrac;
  m.fallFinish = len + s.rfExtraMm;
  m.springK = s.kMm;
  m.clampMin = 0.0f;
  m.clampMax = 1.0f;
  m.tag = s.tag;
  return m;
}

}  // namespace

void buildRig(face::Face& face) {
  face.name = "faceanim default head";
  face.eyes[0] = {{-kEyeX, 0.0f, 0.0f}, kEyeRadius};
  face.eyes[1] = {{kEyeX, 0.0f, 0.0f}, kEyeRadius};
  // The condyles sit just in front of the ears (tragus ~ z −80), level with the
  // bottom of the nose, ~100 mm behind the incisors (face-facts.md, "Jaw").
  face.jaw.jointRight = {-50.0f, -35.0f, -75.0f};
  face.jaw.jointLeft = {50.0f, -35.0f, -75.0f};
  face.jaw.maxOpenDeg = 30.0f;

  face.muscles.clear();
  // Orbicularis oris as four linear muscles (paper, Figure 4): the vertical parts have
  // a 140° zone, the horizontal ones 40°.
  //
  // The displacement is k·c·a·r toward V1 with r = sin(D/Rs·π/2) inside Rs, so along a
  // ray from V1 the skin is compressed by at most k·c·π/(2·Rs); below 1 no triangle can
  // turn over (a single muscle maps every ray onto itself, in order). The horizontal
  // parts pull each mouth corner towards a V1 on the midline ~12 mm in front of the
  // closed lips, so the corners go in by ~13 mm and forward by ~8 (the rounded,
  // protruded mouth of o ö u ü: face-facts' 25-32 mm width for u). Rs = 1.4·|V1V2|
  // keeps r nearly linear across the mouth, so the lips narrow evenly rather than
  // bunching at the midline; k·π/(2·Rs) = 0.63. The skin beyond the corner follows and
  // fades out 14 mm further on.
  {
    const vec3 lipFront = projectFront(0.0f, kStomionY);
    Muscle up;
    up.name = "orbicularis_oris_upper";
    up.v1 = {0.0f, kStomionY - 1.0f, 38.0f};
    up.v2 = skinPoint(0.0f, kStomionY + 5.0f, 1.0f);
    up.zoneDeg = 140.0f;
    up.fallStart = 13.0f;
    up.fallFinish = 28.0f;
    up.springK = 5.0f;
    up.tag = MotionTag::kUpper;
    // The lower part pulls the lower lip forward and up (pursing, b m p) and, with a
    // negative contraction, pushes it back under the upper incisors (f v): the paper's
    // muscle "pulls or pushes the vertices along this muscle vector" (section 4.2).
    Muscle lo = up;
    lo.name = "orbicularis_oris_lower";
    lo.v1 = {0.0f, kStomionY - 1.0f, 37.0f};
    lo.v2 = skinPoint(0.0f, kStomionY - 6.0f, 1.0f);
    lo.springK = 8.0f;
    lo.clampMin = -0.9f;  // at -1 with the jaw wide open the lower lip's inner fold turns over
    lo.tag = MotionTag::kLower;
    face.muscles.push_back(up);
    face.muscles.push_back(lo);
    Muscle l;
    l.name = "orbicularis_oris_l";
    l.v1 = {0.0f, kStomionY, lipFront.z + 12.0f};
    l.v2 = skinPoint(kMouthHalfWidth - 1.0f, kStomionY + 0.5f, 1.0f);
    l.zoneDeg = 40.0f;
    const float len = glm::length(l.v2 - l.v1);
    l.fallStart = len * 1.4f;
    l.fallFinish = l.fallStart + 14.0f;
    l.springK = 20.0f;
    l.tag = MotionTag::kBoth;
    Muscle r = l;
    r.name = "orbicularis_oris_r";
    r.v1.x = -l.v1.x;
    r.v2.x = -l.v2.x;
    const int li = static_cast<int>(face.muscles.size());
    l.mirror = li + 1;
    r.mirror = li;
    face.muscles.push_back(l);
    face.muscles.push_back(r);
  }
  // The 15 pairs, left side (x > 0); the right is the mirror image.
  //  name, V1 (bone), V2 (skin, front view), depth, zone°, Rs/|V1V2|, Rf − |V1V2|, k, tag
  const Spec kPairs[] = {
      // Zygomatic major: zygomatic bone → modiolus beside the mouth corner; smiling
      // pulls the corner up, out and back ~10 mm.
      {"zygomatic_major", {58.0f, -17.0f, -22.0f}, {29.5f, -66.5f, 0}, 2.0f, 30.0f, 0.9f, 16.0f, 12.0f, MotionTag::kBoth},
      // Zygomatic minor: zygoma, medial → upper lip lateral to the philtrum.
      {"zygomatic_minor", {44.0f, -22.0f, -6.0f}, {15.0f, -58.5f, 0}, 2.0f, 25.0f, 0.9f, 12.0f, 5.0f, MotionTag::kUpper},
      // Risorius: the fascia over the masseter → mouth corner; pulls it sideways.
      {"risorius", {64.0f, -72.0f, -30.0f}, {28.5f, -68.0f, 0}, 2.0f, 25.0f, 0.9f, 14.0f, 8.0f, MotionTag::kBoth},
      // Levator labii superioris: infraorbital margin → the upper lip's vermilion border
      // beside the philtrum; its zone and reach cover the lip to the midline, so it lifts
      // the whole upper lip (~4 mm at full pull: the teeth show on a and f, the sneer of
      // disgust).
      {"levator_labii_superioris", {26.0f, -16.0f, 6.0f}, {8.0f, -61.0f, 0}, 2.0f, 30.0f, 0.9f, 14.0f, 6.0f, MotionTag::kUpper},
      // Levator labii superioris alaeque nasi: frontal process of the maxilla beside the
      // nasal bridge → the ala and the upper lip (the sneer).
      {"levator_labii_superioris_alaeque_nasi", {11.0f, -2.0f, 12.0f}, {13.0f, -50.0f, 0}, 2.0f, 20.0f, 0.9f, 10.0f, 5.0f, MotionTag::kUpper},
      // Levator anguli oris: canine fossa → the corner, lifting it.
      {"levator_anguli_oris", {22.0f, -38.0f, 4.0f}, {27.0f, -64.5f, 0}, 2.0f, 30.0f, 0.85f, 10.0f, 5.0f, MotionTag::kBoth},
      // Depressor anguli oris: lower border of the mandible → the corner, pulling it down.
      {"depressor_anguli_oris", {34.0f, -109.0f, -8.0f}, {27.5f, -71.0f, 0}, 2.0f, 30.0f, 0.9f, 10.0f, 7.0f, MotionTag::kLower},
      // Depressor labii inferioris: mandible beside the chin → the lower lip.
      {"depressor_labii_inferioris", {19.0f, -110.0f, 2.0f}, {10.0f, -75.5f, 0}, 2.0f, 25.0f, 0.9f, 9.0f, 6.0f, MotionTag::kLower},
      // Mentalis: the chin's skin pulled up towards the lower lip (raises the chin boss
      // and pushes up the lower lip, the pout). Its V1 sits behind the lower lip rather
      // than at the incisive fossa, so the pull is upward, not into the bone (with V1
      // at the fossa it moved the chin only ~2.6 mm, mostly backwards).
      {"mentalis", {5.0f, -70.0f, 18.0f}, {7.0f, -103.0f, 0}, 2.0f, 40.0f, 0.85f, 10.0f, 6.0f, MotionTag::kLower},
      // Buccinator: pterygomandibular raphe behind the molars → the corner, pulling it
      // back (compressing the cheek).
      {"buccinator", {44.0f, -68.0f, -36.0f}, {28.0f, -68.0f, 0}, 3.0f, 20.0f, 0.9f, 10.0f, 6.0f, MotionTag::kBoth},
      // Platysma: the fascia low on the neck → the lower face beside the chin.
      {"platysma", {56.0f, -190.0f, -35.0f}, {31.0f, -93.0f, 0}, 2.0f, 25.0f, 0.88f, 14.0f, 6.0f, MotionTag::kLower},
      // Frontalis, inner and outer parts: the galea on the scalp → the brows.
      {"frontalis_inner", {15.0f, 95.0f, -18.0f}, {17.0f, 16.0f, 0}, 2.0f, 18.0f, 0.9f, 12.0f, 13.0f, MotionTag::kUpper},
      {"frontalis_outer", {40.0f, 92.0f, -28.0f}, {41.0f, 18.0f, 0}, 2.0f, 18.0f, 0.9f, 12.0f, 12.0f, MotionTag::kUpper},
      // Corrugator supercilii: medial supraorbital rim → the middle of the brow, pulling
      // it down and in (frowning). V1 low beside the nasal bridge and a wide zone, so
      // the inner brows go down as well as together (~6 mm at full pull).
      {"corrugator_supercilii", {6.0f, 3.0f, 16.0f}, {27.0f, 17.0f, 0}, 2.0f, 60.0f, 1.1f, 14.0f, 6.5f, MotionTag::kUpper},
      // Orbicularis oculi (its lower part as a linear muscle): the medial palpebral
      // ligament → the lower lid and cheek, raising them (squinting, the Duchenne smile).
      // V1 is set up and lateral of the ligament so the cheek moves up (~6 mm), not only
      // towards the nose.
      {"orbicularis_oculi", {22.0f, 3.0f, 4.0f}, {36.0f, -11.0f, 0}, 1.5f, 40.0f, 0.85f, 10.0f, 7.0f, MotionTag::kUpper},
  };
  for (const Spec& s : kPairs) {
    const int li = static_cast<int>(face.muscles.size());
    Muscle l = make(s, std::string(s.name) + "_l", 1.0f);
    Muscle r = make(s, std::string(s.name) + "_r", -1.0f);
    l.mirror = li + 1;
    r.mirror = li;
    face.muscles.push_back(l);
    face.muscles.push_back(r);
  }
  // --- beyond the paper's 34 -------------------------------------------------------
  // Procerus (AU4 with the corrugators): from the nasal bones up into the skin between
  // the brows; it pulls the glabella and the brows' heads down, the frown's lower half
  // (the corrugators draw them together). A midline muscle with a wide zone so that it
  // reaches both brows' heads.
  {
    Muscle p;
    p.name = "procerus";
    p.v1 = {0.0f, -14.0f, 24.0f};
    p.v2 = skinPoint(0.0f, 14.0f, 2.0f);
    p.zoneDeg = 55.0f;
    const float len = glm::length(p.v2 - p.v1);
    p.fallStart = 0.9f * len;
    p.fallFinish = len + 16.0f;
    p.springK = 7.0f;
    p.tag = MotionTag::kUpper;
    face.muscles.push_back(p);
  }
}

namespace {

face::Driver drive(const std::string& muscle, float weight) { return {muscle, weight}; }

/// A fold and its mirror image (the fold's points on the left side, x > 0).
void addFoldPair(face::Face& face, const std::string& name, std::vector<std::pair<std::string, float>> drivers,
                 vec3 from, vec3 to, float radiusMm, float depthMm) {
  for (float side : {1.0f, -1.0f}) {
    face::Fold f;
    f.name = name + (side > 0.0f ? "_l" : "_r");
    for (const auto& [m, w] : drivers) f.drivers.push_back(drive(m + (side > 0.0f ? "_l" : "_r"), w));
    f.from = {side * from.x, from.y, from.z};
    f.to = {side * to.x, to.y, to.z};
    f.radiusMm = radiusMm;
    f.depthMm = depthMm;
    face.folds.push_back(f);
  }
}

}  // namespace

void buildFolds(face::Face& face) {
  face.folds.clear();
  // The nasolabial fold (AU12, AU10, AU13): from beside the ala down and out past the
  // mouth corner; a smile deepens the groove while the cheek above and lateral of it
  // bulges (the fold is the crease between the two).
  const vec3 alaSide = projectFront(20.0f, -44.0f), besideCorner = projectFront(33.0f, -72.0f);
  addFoldPair(face, "nasolabial_groove",
              {{"zygomatic_major", 1.0f}, {"levator_labii_superioris", 0.6f}, {"zygomatic_minor", 0.5f},
               {"levator_labii_superioris_alaeque_nasi", 0.4f}},
              alaSide, besideCorner, 7.0f, -0.8f);
  addFoldPair(face, "nasolabial_cheek",
              {{"zygomatic_major", 1.0f}, {"levator_labii_superioris", 0.4f}, {"zygomatic_minor", 0.4f}},
              projectFront(28.0f, -42.0f), projectFront(38.0f, -62.0f), 11.0f, 1.5f);
  // The cheek a smile pushes up under the eye (AU6 with AU12): the infraorbital bulge.
  addFoldPair(face, "infraorbital_bulge", {{"orbicularis_oculi", 1.0f}, {"zygomatic_major", 0.5f}},
              projectFront(28.0f, -17.0f), projectFront(44.0f, -20.0f), 9.0f, 2.0f);
  // The chin boss the mentalis pushes up (AU17): the chin puckers and bulges.
  addFoldPair(face, "chin_boss", {{"mentalis", 1.0f}}, projectFront(4.0f, -98.0f), projectFront(14.0f, -100.0f),
              9.0f, 1.6f);
}

void buildWrinkles(face::Face& face) {
  face.wrinkles.clear();
  auto add = [&](face::Wrinkle w) { face.wrinkles.push_back(std::move(w)); };
  auto both = [](const std::string& m, float w) {
    return std::vector<face::Driver>{drive(m + "_l", w), drive(m + "_r", w)};
  };
  auto join = [](std::vector<face::Driver> a, const std::vector<face::Driver>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  // Horizontal forehead lines (AU1 + AU2): frontalis lifting the brows folds the
  // forehead's skin above them.
  {
    face::Wrinkle w;
    w.name = "forehead";
    w.drivers = join(both("frontalis_inner", 0.6f), both("frontalis_outer", 0.4f));
    w.centre = projectFront(0.0f, 46.0f);
    w.radiiMm = {52.0f, 20.0f};
    w.lines = face::Wrinkle::Lines::kHorizontal;
    w.spacingMm = 7.0f;
    w.depth = 0.55f;
    add(w);
  }
  // Vertical glabellar lines (AU4): the corrugators draw the brows together.
  {
    face::Wrinkle w;
    w.name = "glabella";
    w.drivers = join(both("corrugator_supercilii", 0.7f), {drive("procerus", 0.3f)});
    w.centre = projectFront(0.0f, 15.0f);
    w.radiiMm = {10.0f, 11.0f};
    w.lines = face::Wrinkle::Lines::kVertical;
    w.spacingMm = 5.0f;
    w.depth = 0.6f;
    add(w);
  }
  // The nose bridge's lines (AU9, with the procerus): the skin over the nasal bones
  // bunches as the alae and the upper lip are pulled up.
  {
    face::Wrinkle w;
    w.name = "nose_bridge";
    w.drivers = join(both("levator_labii_superioris_alaeque_nasi", 0.6f), {drive("procerus", 0.6f)});
    w.centre = projectFront(0.0f, -6.0f);
    w.radiiMm = {12.0f, 9.0f};
    w.lines = face::Wrinkle::Lines::kHorizontal;
    w.spacingMm = 3.2f;
    w.depth = 0.6f;
    add(w);
  }
  // Crow's feet (AU6): orbicularis oculi gathers the skin at the outer corners into
  // lines fanning out from them.
  for (float side : {1.0f, -1.0f}) {
    face::Wrinkle w;
    w.name = side > 0.0f ? "crows_feet_l" : "crows_feet_r";
    w.drivers = {drive(side > 0.0f ? "orbicularis_oculi_l" : "orbicularis_oculi_r", 1.0f)};
    w.origin = projectFront(side * (kCanthusOuterX - 1.0f), 1.0f);
    w.centre = projectFront(side * (kCanthusOuterX + 8.0f), 0.0f);
    w.radiiMm = {10.0f, 12.0f};
    w.lines = face::Wrinkle::Lines::kRadial;
    w.spacingMm = 3.5f;
    w.depth = 0.6f;
    add(w);
  }
}

namespace {

/// The head's pivot and weights (face::Head). The pivot is on the cervical spine at the
/// level of C3–C4, 10 mm below the jaw's angle (gonion, y ≈ −90): on the neck's axis,
/// ~50 mm behind the throat's skin and so behind the airway (which runs 15–35 mm behind
/// it), ~50 mm in front of the nape.
///
/// The weight is 1 over the whole head and falls to 0 down the neck with the distance d
/// below a plane that slopes up from the throat under the chin (y −125, z −40) to the
/// skull's base at the nape (y −70, z −140), as the line between head and neck does:
/// everything above it (the face, the chin and the under-chin, the mouth and tongue,
/// the ears and the back of the skull) turns rigidly. Below it
///
///     w = (1 − s(d / 140)) · (1 − s(d / 30) · s((ρ − 60) / 30)),   s = smoothstep,
///
/// ρ the distance from the neck's axis: the first factor spreads the turn over the
/// neck's length (its rows are ~28 mm apart, so a shorter band folds the slivers where
/// they meet the jaw's rows), the second stops it on the shoulders, the trapezius and
/// the chest, more than 90 mm from the axis. It depends on x only through x², so mirror
/// partners have equal weights.
void buildHead(face::Face& face) {
  constexpr float kPivotY = -100.0f;
  face.head.pivot = {0.0f, kPivotY, neckAxisZ(kPivotY)};
  constexpr glm::vec2 kThroat{-125.0f, -40.0f}, kNape{-70.0f, -140.0f};  // (y, z)
  constexpr float kSlope = (kNape.x - kThroat.x) / (kNape.y - kThroat.y);
  constexpr float kBandMm = 140.0f;
  constexpr float kShoulderFromMm = 60.0f, kShoulderToMm = 90.0f, kShoulderOnsetMm = 30.0f;
  face.headWeights.resize(face.skin.positions.size());
  for (std::size_t v = 0; v < face.skin.positions.size(); ++v) {
    const vec3& p = face.skin.positions[v];
    const float below = kThroat.x + kSlope * (p.z - kThroat.y) - p.y;
    const float rho = std::sqrt(p.x * p.x + (p.z - neckAxisZ(p.y)) * (p.z - neckAxisZ(p.y)));
    const float neck = 1.0f - smoothstep(0.0f, kBandMm, below);
    const float shoulders = smoothstep(0.0f, kShoulderOnsetMm, below) * smoothstep(kShoulderFromMm, kShoulderToMm, rho);
    face.headWeights[v] = neck * (1.0f - shoulders);
  }
}

/// The vertices of the skin's triangles of material `m`.
std::vector<bool> verticesOf(const face::TriMesh& mesh, face::Material m) {
  std::vector<bool> out(mesh.positions.size(), false);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (mesh.materials[t] == m)
      for (int k = 0; k < 3; ++k) out[mesh.triangles[t][k]] = true;
  return out;
}

}  // namespace

void buildTongue(face::Face& face) {
  const face::TriMesh& skin = face.skin;
  const std::size_t n = skin.positions.size();
  const std::vector<bool> tongue = verticesOf(skin, face::Material::kTongue);
  const std::vector<bool> cavity = verticesOf(skin, face::Material::kCavity);
  // The tongue's extent (rest pose).
  float zFront = -1e9f, zBack = 1e9f, yBottom = 1e9f;
  for (std::size_t v = 0; v < n; ++v) {
    if (!tongue[v]) continue;
    zFront = std::max(zFront, skin.positions[v].z);
    zBack = std::min(zBack, skin.positions[v].z);
    yBottom = std::min(yBottom, skin.positions[v].y);
  }
  // The anchors are tongue vertices on the midline (so that at 1 a vertex lands exactly
  // on its target): the tip's is the foremost above the tongue's middle height (the
  // blade, which touches the ridge on t d n l), the back's the highest one round 7 mm
  // behind the tongue's middle (the dorsum under the velum, k g).
  const float zMid = 0.5f * (zFront + zBack);
  std::uint32_t tip = 0, back = 0;
  float bestTip = -1e9f, bestBack = -1e9f;
  for (std::size_t v = 0; v < n; ++v) {
    const glm::vec3 p = skin.positions[v];
    if (!tongue[v] || std::abs(p.x) > 1e-4f) continue;
    if (p.y > yBottom + 4.0f && p.z > bestTip) bestTip = p.z, tip = static_cast<std::uint32_t>(v);
    const float backScore = p.y - 0.3f * std::abs(p.z - (zMid - 7.0f));
    if (backScore > bestBack) bestBack = backScore, back = static_cast<std::uint32_t>(v);
  }
  face::Tongue& g = face.tongue;
  g.present = true;
  g.tipAnchor = skin.positions[tip];
  g.backAnchor = skin.positions[back];
  // The alveolar ridge: the lingual side of the upper gum just above the central
  // incisors' necks (their edge is 1.8 mm below the stomion and the crowns 10.2 mm long),
  // 1 mm off its surface so the blade rests on it, not in it.
  const float ridgeY = kStomionY + 10.0f;
  float lingualZ = 1e9f;
  for (const glm::vec3& p : face.upperTeeth.positions)
    if (std::abs(p.x) < 2.0f && std::abs(p.y - ridgeY) < 1.0f) lingualZ = std::min(lingualZ, p.z);
  g.ridge = {0.0f, ridgeY, lingualZ - 1.0f};
  // The palate over the back anchor: the mouth cavity's roof there (its midline
  // vertices above the lip line, interpolated in depth), 1.5 mm under it.
  std::vector<glm::vec2> roof;  // (z, y)
  for (std::size_t v = 0; v < n; ++v) {
    const glm::vec3 p = skin.positions[v];
    if (cavity[v] && std::abs(p.x) < 1e-4f && p.y > kStomionY) roof.push_back({p.z, p.y});
  }
  std::sort(roof.begin(), roof.end(), [](const glm::vec2& a, const glm::vec2& b) { return a.x < b.x; });
  float roofY = kStomionY;
  for (std::size_t i = 0; i + 1 < roof.size(); ++i)
    if (roof[i].x <= g.backAnchor.z && g.backAnchor.z <= roof[i + 1].x) {
      const float u = (g.backAnchor.z - roof[i].x) / (roof[i + 1].x - roof[i].x);
      roofY = roof[i].y + u * (roof[i + 1].y - roof[i].y);
    }
  g.palate = {0.0f, roofY - 1.5f, g.backAnchor.z};
  // Weights: the tip's rises from 0 in the tongue's middle to 1 over its front 4 mm
  // (the blade and tip bend up, the body arches after them); the back's is a bump round
  // the back anchor, fading 15 mm in front of and behind it and less on the underside
  // (the dorsum bunches up into the palate while the floor of the mouth stays). Both
  // fall off towards the tongue's sides (to half and 60 %), so that the middle rises
  // into the narrow front of the palate while the edges stay clear of the gums.
  face.tongueTipWeights.assign(n, 0.0f);
  face.tongueBackWeights.assign(n, 0.0f);
  for (std::size_t v = 0; v < n; ++v) {
    if (!tongue[v]) continue;
    const glm::vec3 p = skin.positions[v];
    const float ax = std::abs(p.x);
    face.tongueTipWeights[v] = smoothstep(zMid + 2.0f, zFront - 4.0f, p.z) * (1.0f - 0.5f * smoothstep(0.0f, 9.0f, ax));
    const float along = 1.0f - smoothstep(0.0f, 15.0f, std::abs(p.z - g.backAnchor.z));
    const float height = 0.4f + 0.6f * smoothstep(yBottom, g.backAnchor.y, p.y);
    face.tongueBackWeights[v] = along * height * (1.0f - 0.4f * smoothstep(0.0f, 12.0f, ax));
  }
}

void buildLipSeal(face::Face& face) {
  const face::TriMesh& skin = face.skin;
  const std::size_t n = skin.positions.size();
  const std::vector<bool> lips = verticesOf(skin, face::Material::kLips);
  const std::vector<bool> inside = [&] {
    std::vector<bool> in = verticesOf(skin, face::Material::kCavity);
    const std::vector<bool> t = verticesOf(skin, face::Material::kTongue);
    for (std::size_t v = 0; v < n; ++v) in[v] = in[v] || t[v];
    return in;
  }();
  // 1 on the lips (both, so the corners seal too) and down to the lower vermilion's
  // border, fading to 0 over the 14 mm below it (the labiomental fold, the chin takes the
  // opening) and over the 12 mm beyond the mouth corners; the cavity and the tongue
  // follow the jaw.
  face.lipSealWeights.assign(n, 0.0f);
  for (std::size_t v = 0; v < n; ++v) {
    const glm::vec3 p = skin.positions[v];
    if (inside[v] && !lips[v]) continue;
    if (p.y > kSubnasaleY || p.z < -40.0f) continue;
    const float ax = std::abs(p.x);
    const float border = lipLineY(std::min(ax, kMouthHalfWidth)) - lowerVermilionHeight(std::min(ax, kMouthHalfWidth));
    const float down = 1.0f - smoothstep(border, border - 14.0f, p.y);
    const float side = 1.0f - smoothstep(kMouthHalfWidth, kMouthHalfWidth + 12.0f, ax);
    face.lipSealWeights[v] = lips[v] && ax <= kMouthHalfWidth ? 1.0f : down * side;
    if (face.lipSealWeights[v] < 1e-3f) face.lipSealWeights[v] = 0.0f;
  }
}

face::Face buildSurfaces() {
  face::Face face;
  buildSkin(face);
  buildParts(face);
  buildRig(face);
  buildHead(face);
  buildFolds(face);
  buildWrinkles(face);
  buildTongue(face);
  buildLipSeal(face);
  // The skin's look: oily T-zone and flushed cheeks, from the eyes' landmarks.
  face.skinZones = face::skinZonesFromLandmarks(face);
  return face;
}

face::Face buildFace() {
  face::Face face = buildSurfaces();
  buildFibres(face);
  return face;
}

}  // namespace faceanim::facegen
