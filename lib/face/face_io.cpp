#include "face/face_io.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <optional>
#include <vector>

#include "core/error.h"
#include "core/file_io.h"
#include "core/paths.h"
#include "core/toml_reader.h"
#include "face/obj.h"
#include "face/skin_zones.h"
#include "face/waters.h"

namespace faceanim::face {
namespace {

constexpr std::string_view kFormat = "faceanim-face 1";
/// How far a mirror partner may be from the exact mirror image, in mm (files written
/// by hand or by other tools round coordinates).
constexpr float kMirrorToleranceMm = 1e-3f;

bool isSnakeCase(std::string_view s) {
  if (s.empty() || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

bool nearlyMirrored(const glm::vec3& a, const glm::vec3& b, float tol) {
  return std::abs(a.x + b.x) <= tol && std::abs(a.y - b.y) <= tol && std::abs(a.z - b.z) <= tol;
}

std::string fmtVec(const glm::vec3& p) { return fmt::format("({}, {}, {})", p.x, p.y, p.z); }

/// The names of `values` (tagName or regionName), for the message of a wrong one.
template <class E, std::size_t N>
std::vector<std::string> namesOf(const std::array<E, N>& values, std::string_view (*name)(E)) {
  std::vector<std::string> out;
  for (E v : values) out.emplace_back(name(v));
  return out;
}

constexpr std::array<VertexTag, 5> kVertexTags{VertexTag::kUpper, VertexTag::kLower, VertexTag::kBoth,
                                               VertexTag::kNone, VertexTag::kJawRot};
constexpr std::array<MotionTag, 3> kMotionTags{MotionTag::kUpper, MotionTag::kLower, MotionTag::kBoth};
constexpr std::array<Region, 3> kRegions{Region::kUpper, Region::kIntermediate, Region::kLower};

/// Element `i` of a per-vertex list of names into `out`, one of `values`.
template <class E, std::size_t N>
void readName(core::TomlTable& t, const toml::array& a, std::string_view key, std::size_t i,
              const std::vector<std::string>& names, const std::array<E, N>& values, E& out) {
  std::string s;
  if (!t.document().readChoice(*a.get(i), t.label(key, static_cast<std::ptrdiff_t>(i)), names, s)) return;
  for (std::size_t k = 0; k < N; ++k) {
    if (names[k] == s) out = values[k];
  }
}

/// [skin] zones: one [oil, flush] pair per vertex, each 0..1 (SkinZone); without the
/// key, the zones estimated from the eyes (skinZonesFromLandmarks).
void readSkinZones(core::TomlTable& skin, Face& face) {
  const std::size_t n = face.skin.positions.size();
  const toml::array* a = skin.array("zones", n, "[oil, flush] pairs (one per skin vertex)");
  if (a == nullptr) {
    if (skin.peek("zones") == nullptr) face.skinZones = skinZonesFromLandmarks(face);
    return;
  }
  face.skinZones.assign(n, SkinZone{});
  for (std::size_t i = 0; i < n; ++i) {
    const toml::node& e = *a->get(i);
    const toml::array* pair = e.as_array();
    const std::string key = fmt::format("zones[{}]", i);
    if (pair == nullptr || pair->size() != 2) {
      skin.error(e, fmt::format("{} must be an array of 2 numbers [oil, flush], not {}", skin.label(key).str(),
                                pair != nullptr ? fmt::format("{} elements", pair->size())
                                                : std::string(core::tomlTypeName(e))));
      continue;
    }
    skin.document().read(*pair->get(0), skin.label(key, 0), face.skinZones[i].oil, {0.0, 1.0});
    skin.document().read(*pair->get(1), skin.label(key, 1), face.skinZones[i].flush, {0.0, 1.0});
  }
}

/// [skin] head_weights: with [head], each vertex's share of the head's turn, 0..1, the
/// same for a vertex and its mirror.
void readHeadWeights(core::TomlTable& skin, Face& face) {
  const std::size_t n = face.skin.positions.size();
  const toml::array* a = skin.array("head_weights", n, "numbers (one per skin vertex)");
  if (a == nullptr) return;
  face.headWeights.assign(n, 0.0f);
  std::vector<bool> ok(n, false);
  for (std::size_t i = 0; i < n; ++i) ok[i] = skin.element(*a, "head_weights", i, face.headWeights[i], {0.0, 1.0});
  if (face.mirrorOf.size() != n) return;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t m = face.mirrorOf[i];
    if (ok[i] && m < n && ok[m] && std::abs(face.headWeights[i] - face.headWeights[m]) > 1e-4f)
      skin.error(*a->get(i), fmt::format("vertex {} and its mirror {} have different head weights ({} and {})", i, m,
                                         face.headWeights[i], face.headWeights[m]));
  }
}

void readSkin(core::TomlTable& skin, Face& face) {
  const std::size_t n = face.skin.positions.size();
  int count = 0;
  if (skin.require("vertex_count", count) && static_cast<std::size_t>(count) != n) {
    skin.error(*skin.peek("vertex_count"),
               fmt::format("[skin] vertex_count = {} but the geometry's skin object has {} vertices", count, n));
  }
  face.vertexTags.assign(n, VertexTag::kNone);
  face.regions.assign(n, Region::kUpper);
  face.jawWeights.assign(n, 0.0f);
  face.mirrorOf.assign(n, 0);
  if (const toml::array* a = skin.array("tags", n, "strings (one per skin vertex)", core::Need::kRequired)) {
    const std::vector<std::string> names = namesOf(kVertexTags, tagName);
    for (std::size_t i = 0; i < n; ++i) readName(skin, *a, "tags", i, names, kVertexTags, face.vertexTags[i]);
  }
  if (const toml::array* a = skin.array("regions", n, "strings (one per skin vertex)", core::Need::kRequired)) {
    const std::vector<std::string> names = namesOf(kRegions, regionName);
    for (std::size_t i = 0; i < n; ++i) readName(skin, *a, "regions", i, names, kRegions, face.regions[i]);
  }
  const toml::array* weights = skin.array("jaw_weights", n, "numbers (one per skin vertex)", core::Need::kRequired);
  if (weights != nullptr) {
    for (std::size_t i = 0; i < n; ++i) skin.element(*weights, "jaw_weights", i, face.jawWeights[i], {0.0, 1.0});
  }
  // The lids' weights: optional (a face without lids has none), both or neither.
  for (auto [key, out] : {std::pair{"upper_lid_weights", &face.upperLidWeights},
                          std::pair{"lower_lid_weights", &face.lowerLidWeights}}) {
    if (const toml::array* a = skin.array(key, n, "numbers (one per skin vertex)")) {
      out->assign(n, 0.0f);
      for (std::size_t i = 0; i < n; ++i) skin.element(*a, key, i, (*out)[i], {0.0, 1.0});
    }
  }
  // The tongue's weights (both or neither, with [tongue]) and the lips' seal weights:
  // optional.
  for (auto [key, out] : {std::pair{"tongue_tip_weights", &face.tongueTipWeights},
                          std::pair{"tongue_back_weights", &face.tongueBackWeights},
                          std::pair{"lip_seal_weights", &face.lipSealWeights}}) {
    if (const toml::array* a = skin.array(key, n, "numbers (one per skin vertex)")) {
      out->assign(n, 0.0f);
      for (std::size_t i = 0; i < n; ++i) skin.element(*a, key, i, (*out)[i], {0.0, 1.0});
    }
  }
  if (const toml::array* a = skin.array("mirror", n, "vertex indices (one per skin vertex)", core::Need::kRequired)) {
    std::vector<bool> ok(n, false);
    for (std::size_t i = 0; i < n; ++i) {
      int m = 0;
      if (!skin.element(*a, "mirror", i, m, {0.0, static_cast<double>(n) - 1.0})) continue;
      face.mirrorOf[i] = static_cast<std::uint32_t>(m);
      ok[i] = true;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!ok[i]) continue;
      const std::uint32_t m = face.mirrorOf[i];
      const toml::node& e = *a->get(i);
      const glm::vec3& p = face.skin.positions[i];
      if (ok[m] && face.mirrorOf[m] != i) {
        skin.error(e, fmt::format("mirror[{}] = {} but mirror[{}] = {}: pairs must point at each other",
                                  i, m, m, face.mirrorOf[m]));
      } else if (!nearlyMirrored(p, face.skin.positions[m], kMirrorToleranceMm)) {
        skin.error(e, fmt::format("vertex {} at {} and its mirror {} at {} are not mirror images in "
                                  "x = 0",
                                  i, fmtVec(p), m, fmtVec(face.skin.positions[m])));
      } else if (ok[m] && face.vertexTags[i] != face.vertexTags[m]) {
        skin.error(e, fmt::format("vertex {} ({}) and its mirror {} ({}) have different tags", i,
                                  tagName(face.vertexTags[i]), m, tagName(face.vertexTags[m])));
      } else if (std::abs(face.jawWeights[i] - face.jawWeights[m]) > 1e-4f) {
        skin.error(e, fmt::format("vertex {} and its mirror {} have different jaw weights ({} and {})",
                                  i, m, face.jawWeights[i], face.jawWeights[m]));
      }
    }
  }
  // Table 1: the jaw moves only LOWER, BOTH and JAWROT vertices, so a weight on another
  // tag would be silently ignored; refuse it instead.
  if (weights != nullptr) {
    for (std::size_t i = 0; i < n; ++i)
      if (face.jawWeights[i] > 0.0f && !moves(MotionTag::kJawRot, face.vertexTags[i]))
        skin.error(*weights->get(i),
                   fmt::format("vertex {} has jaw weight {} but its tag {} is not moved by the jaw",
                               i, face.jawWeights[i], tagName(face.vertexTags[i])));
  }
  readHeadWeights(skin, face);
  readSkinZones(skin, face);
  skin.finish();
}

/// [head]: the neck pivot the head turns about (face::Head), on the midline.
void readHead(core::TomlTable& t, Face& face) {
  if (t.require("pivot", face.head.pivot) && std::abs(face.head.pivot.x) > kMirrorToleranceMm)
    t.error(*t.peek("pivot"), fmt::format("[head] pivot {} must lie on the midline (x = 0)", fmtVec(face.head.pivot)));
  t.finish();
}

/// [lids]: the eyelids' rig (face::Lids).
void readLids(core::TomlTable& t, Face& face) {
  Lids& l = face.lids;
  bool ok = t.require("axis_right", l.axisRight, {-1.0, 1.0});
  if (ok && !(glm::length(l.axisRight) > 0.5f && l.axisRight.x > 0.0f))
    t.error(*t.peek("axis_right"), "[lids] axis_right must point along +x (from the right eye's outer corner to its inner one)");
  else if (ok)
    l.axisRight = glm::normalize(l.axisRight);
  t.require("close_deg", l.closeDeg, core::Range::above(0.0, 90.0));
  t.require("upper_raise_deg", l.upperRaiseDeg, {0.0, 90.0});
  t.require("lower_raise_deg", l.lowerRaiseDeg, {0.0, 90.0});
  t.require("lower_drop_deg", l.lowerDropDeg, {0.0, 90.0});
  t.require("follow_gaze_upper", l.followGazeUpper, {0.0, 1.0});
  t.require("follow_gaze_lower", l.followGazeLower, {0.0, 1.0});
  t.finish();
}

/// [tongue]: the tongue's targets and anchors (face::Tongue), on the midline.
void readTongue(core::TomlTable& t, Face& face) {
  Tongue& g = face.tongue;
  g.present = true;
  for (auto [key, out] : {std::pair{"ridge", &g.ridge}, std::pair{"palate", &g.palate},
                          std::pair{"tip_anchor", &g.tipAnchor}, std::pair{"back_anchor", &g.backAnchor}}) {
    if (t.require(key, *out) && std::abs(out->x) > kMirrorToleranceMm)
      t.error(*t.peek(key), fmt::format("[tongue] {} must lie on the midline (x = 0), not x = {}", key, out->x));
  }
  t.finish();
}

/// `drivers = { muscle = weight, ... }` of a fold or wrinkle: muscles of the face.
std::vector<Driver> readDrivers(core::TomlTable& t, const Face& face) {
  std::vector<Driver> out;
  auto drivers = t.table("drivers", core::Need::kRequired);
  if (!drivers) return out;
  const std::vector<std::string> names = face.muscleNames();
  for (const core::TomlEntry& e : drivers->entries()) {
    Driver d;
    d.muscle = std::string(e.name());
    if (face.findMuscle(d.muscle) < 0) {
      t.document().unknownName(e.key->source(), "muscle", d.muscle, drivers->where(), names);
      continue;
    }
    if (t.document().read(*e.node, drivers->label(d.muscle), d.weight, {-10.0, 10.0})) out.push_back(d);
  }
  drivers->finish();
  if (out.empty() && !t.document().diagnostics().hasErrors()) t.error("drivers must name at least one muscle");
  return out;
}

void readFolds(std::vector<core::TomlTable>& tables, Face& face) {
  for (core::TomlTable& t : tables) {
    Fold f;
    t.require("name", f.name);
    f.drivers = readDrivers(t, face);
    t.require("from", f.from);
    t.require("to", f.to);
    t.require("radius_mm", f.radiusMm, core::Range::above(0.0, 50.0));
    t.require("depth_mm", f.depthMm, {-10.0, 10.0});
    t.finish();
    face.folds.push_back(std::move(f));
  }
}

void readWrinkles(std::vector<core::TomlTable>& tables, Face& face) {
  for (core::TomlTable& t : tables) {
    Wrinkle w;
    t.require("name", w.name);
    w.drivers = readDrivers(t, face);
    t.require("centre", w.centre);
    if (const toml::array* r = t.array("radii_mm", 2, "numbers (x, y)", core::Need::kRequired)) {
      t.element(*r, "radii_mm", 0, w.radiiMm.x, core::Range::above(0.0));
      t.element(*r, "radii_mm", 1, w.radiiMm.y, core::Range::above(0.0));
    }
    t.choice("lines", w.lines,
             {{linesName(Wrinkle::Lines::kHorizontal), Wrinkle::Lines::kHorizontal},
              {linesName(Wrinkle::Lines::kVertical), Wrinkle::Lines::kVertical},
              {linesName(Wrinkle::Lines::kRadial), Wrinkle::Lines::kRadial}},
             core::Need::kRequired);
    if (w.lines == Wrinkle::Lines::kRadial) t.require("origin", w.origin);
    t.require("spacing_mm", w.spacingMm, {0.5, 50.0});
    t.require("depth", w.depth, {0.0, 2.0});
    t.finish();
    face.wrinkles.push_back(std::move(w));
  }
}

void readMuscles(std::vector<core::TomlTable>& tables, Face& face) {
  const std::vector<std::string> tagNames = namesOf(kMotionTags, tagName);
  std::vector<std::string> mirrorNames;
  for (core::TomlTable& t : tables) {
    Muscle m;
    std::string mirror;
    bool ok = t.require("name", m.name);
    ok = t.require("v1", m.v1) && ok;
    ok = t.require("v2", m.v2) && ok;
    ok = t.require("zone_deg", m.zoneDeg, core::Range::above(0.0, 180.0)) && ok;
    ok = t.require("fall_start_mm", m.fallStart, core::Range::above(0.0)) && ok;
    ok = t.require("fall_finish_mm", m.fallFinish) && ok;
    ok = t.require("spring_k_mm", m.springK) && ok;
    if (const toml::array* c = t.array("clamp", 2, "numbers ([min, max])", core::Need::kRequired)) {
      if (t.element(*c, "clamp", 0, m.clampMin) && t.element(*c, "clamp", 1, m.clampMax) &&
          m.clampMin > m.clampMax) {
        t.error(*t.peek("clamp"), fmt::format("{} clamp min {} is greater than max {}", t.where(),
                                              m.clampMin, m.clampMax));
      }
    }
    if (const toml::node* n = t.node("tag", core::Need::kRequired)) {
      std::string tag;
      if (t.document().readChoice(*n, t.label("tag"), tagNames, tag)) {
        for (MotionTag c : kMotionTags) {
          if (tagName(c) == tag) m.tag = c;
        }
      } else {
        ok = false;
      }
    } else {
      ok = false;
    }
    ok = t.require("mirror", mirror) && ok;
    if (const toml::node* n = t.peek("name"); n && n->is_string()) {
      if (!isSnakeCase(m.name))
        t.error(*n, fmt::format("muscle name \"{}\" must be lower_snake_case", m.name));
      if (face.findMuscle(m.name) >= 0)
        t.error(*n, fmt::format("muscle \"{}\" is defined twice", m.name));
    }
    if (ok) {
      if (m.v1 == m.v2) t.error(*t.peek("v2"), "V1 and V2 are the same point: the muscle has no direction");
      if (!(m.fallFinish > m.fallStart))
        t.error(*t.peek("fall_finish_mm"),
                fmt::format("fall finish Rf = {} must be greater than fall start Rs = {}",
                            m.fallFinish, m.fallStart));
    }
    t.finish();
    face.muscles.push_back(m);
    mirrorNames.push_back(mirror);
  }
  // Pairs: each names the other, and the pair's geometry is mirror-symmetric.
  for (std::size_t i = 0; i < face.muscles.size(); ++i) {
    Muscle& m = face.muscles[i];
    core::TomlTable& t = tables[i];
    const toml::node* mn = t.peek("mirror");
    if (!mn || !mn->is_string()) continue;
    if (mirrorNames[i] == "none") {
      if (m.v1.x != 0.0f || m.v2.x != 0.0f)
        t.error(*mn, fmt::format("muscle \"{}\" has no mirror partner but is not on the midline "
                                 "(V1.x = {}, V2.x = {})",
                                 m.name, m.v1.x, m.v2.x));
      continue;
    }
    const int j = face.findMuscle(mirrorNames[i]);
    if (j < 0) {
      t.error(*mn, fmt::format("mirror \"{}\" is not a muscle of this face (or write \"none\")",
                               mirrorNames[i]));
      continue;
    }
    if (static_cast<std::size_t>(j) == i) {
      t.error(*mn, fmt::format("muscle \"{}\" names itself as its mirror (write \"none\")", m.name));
      continue;
    }
    m.mirror = j;
    const Muscle& o = face.muscles[static_cast<std::size_t>(j)];
    if (mirrorNames[static_cast<std::size_t>(j)] != m.name) {
      t.error(*mn, fmt::format("muscle \"{}\" names \"{}\" as its mirror, but \"{}\" names \"{}\"", m.name,
                               o.name, o.name, mirrorNames[static_cast<std::size_t>(j)]));
    } else if (!nearlyMirrored(m.v1, o.v1, kMirrorToleranceMm) ||
               !nearlyMirrored(m.v2, o.v2, kMirrorToleranceMm)) {
      t.error(*mn, fmt::format("muscles \"{}\" and \"{}\" are not mirror images in x = 0", m.name, o.name));
    } else if (m.zoneDeg != o.zoneDeg || m.fallStart != o.fallStart ||
               m.fallFinish != o.fallFinish || m.springK != o.springK ||
               m.clampMin != o.clampMin || m.clampMax != o.clampMax || m.tag != o.tag) {
      t.error(*mn, fmt::format("muscles \"{}\" and \"{}\" differ in zone, falloff, k, clamp or tag",
                               m.name, o.name));
    }
  }
}

bool readEye(core::TomlTable& eyes, std::string_view key, Eye& eye) {
  auto t = eyes.table(key, core::Need::kRequired);
  if (!t) return false;
  bool ok = t->require("centre", eye.centre);
  ok = t->require("radius_mm", eye.radiusMm, core::Range::above(0.0)) && ok;
  t->finish();
  return ok;
}

void assignObjects(std::vector<ObjObject>& objects, Face& face, const std::string& objName,
                   core::Diagnostics& d) {
  struct Slot {
    std::string_view name;
    TriMesh* mesh;
    bool found = false;
  };
  std::array<Slot, 4> slots{{{"skin", &face.skin}, {"upper_teeth", &face.upperTeeth},
                             {"lower_teeth", &face.lowerTeeth}, {"eyeball", &face.eyeball}}};
  for (ObjObject& o : objects) {
    bool known = false;
    for (Slot& s : slots) {
      if (o.name != s.name) continue;
      known = true;
      if (s.found) {
        d.error({objName, o.line, 3}, fmt::format("object '{}' appears twice", o.name));
      } else {
        s.found = true;
        *s.mesh = std::move(o.mesh);
      }
    }
    if (!known)
      d.error({objName, o.line, 3},
              fmt::format("unknown object '{}' (known: skin, upper_teeth, lower_teeth, eyeball)",
                          o.name));
  }
  for (const Slot& s : slots) {
    if (!s.found) {
      d.error({objName, 0, 0}, fmt::format("no object '{}' (every face needs skin, upper_teeth, "
                                           "lower_teeth and eyeball)",
                                           s.name));
    } else if (s.mesh->triangles.empty()) {
      d.error({objName, 0, 0}, fmt::format("object '{}' has no faces", s.name));
    }
  }
}

}  // namespace

std::filesystem::path defaultFacePath() { return core::dataDir() / "face"; }

namespace {

/// The OBJ file a parsed rig names (`geometry`, relative to the rig's folder). A
/// missing key, a value that is not a non-empty string and a name that is a folder or
/// not a regular file are one located core::InputError each, thrown before anything
/// is read; a file that does not exist is left to the read (core::IoError).
std::filesystem::path geometryPath(core::TomlDocument& doc, const std::filesystem::path& rig) {
  core::Diagnostics& d = doc.diagnostics();
  const toml::node* n = doc.rootTable().get("geometry");
  if (n == nullptr) {
    doc.root().error("missing key \"geometry\" (the face's OBJ file, named relative to the rig)");
    throw core::InputError(std::move(d));
  }
  const auto* s = n->as_string();
  if (s == nullptr) {
    doc.wrongType(*n, {"", "geometry"}, "a string");
    throw core::InputError(std::move(d));
  }
  const std::string& name = s->get();
  if (name.empty()) {
    doc.error(*n, "geometry must name the face's OBJ file, not be empty");
    throw core::InputError(std::move(d));
  }
  const std::filesystem::path obj = rig.parent_path() / name;
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(obj, ec);
  if (std::filesystem::is_directory(st)) {
    doc.error(*n, fmt::format("geometry = \"{}\" is a folder ({}), not an OBJ file", name, obj.string()));
    throw core::InputError(std::move(d));
  }
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) {
    doc.error(*n, fmt::format("geometry = \"{}\" is not a regular file ({}), not an OBJ file", name,
                              obj.string()));
    throw core::InputError(std::move(d));
  }
  return obj;
}

/// The fibres file a parsed rig names (`fibres`, relative to the rig's folder), if it
/// names one; an empty name or a folder is a located core::InputError.
std::optional<std::filesystem::path> fibresPath(core::TomlDocument& doc,
                                                const std::filesystem::path& rig) {
  const toml::node* n = doc.rootTable().get("fibres");
  if (n == nullptr) return std::nullopt;
  const auto* s = n->as_string();
  if (s == nullptr) return std::nullopt;  // parseFaceDocument reported the type
  const std::string& name = s->get();
  core::Diagnostics& d = doc.diagnostics();
  const std::filesystem::path file = rig.parent_path() / name;
  std::error_code ec;
  if (name.empty() || std::filesystem::is_directory(file, ec)) {
    doc.error(*n, fmt::format("fibres = \"{}\" must name the face's fibres file", name));
    throw core::InputError(std::move(d));
  }
  return file;
}

/// parseFace on a rig already parsed without a syntax error (`doc`, reporting into
/// `d`).
Face parseFaceDocument(core::TomlDocument& doc, core::Diagnostics& d, std::string_view objText,
                       const std::string& objName) {
  Face face;
  face.source = doc.fileName();
  {
    std::vector<ObjObject> objects = parseObj(objText, objName, d);
    assignObjects(objects, face, objName, d);
  }
  if (d.hasErrors()) throw core::InputError(std::move(d));

  core::TomlTable root = doc.root();
  std::string format;
  if (root.require("format", format) && format != kFormat)
    root.error(*root.peek("format"), fmt::format("unsupported format \"{}\" (expected \"{}\")", format, kFormat));
  root.require("name", face.name);
  std::string geometry;
  root.require("geometry", geometry);
  std::string fibresFile;  // read by loadFace (fibresPath)
  root.read("fibres", fibresFile);

  if (auto jaw = root.table("jaw", core::Need::kRequired)) {
    bool ok = jaw->require("joint_right", face.jaw.jointRight);
    ok = jaw->require("joint_left", face.jaw.jointLeft) && ok;
    ok = jaw->require("max_open_deg", face.jaw.maxOpenDeg, core::Range::above(0.0, 90.0)) && ok;
    if (ok) {
      if (!(face.jaw.jointLeft.x > 0.0f))
        jaw->error(*jaw->peek("joint_left"), "the left jaw joint must have x > 0 (the face's left)");
      if (!nearlyMirrored(face.jaw.jointLeft, face.jaw.jointRight, kMirrorToleranceMm))
        jaw->error(*jaw->peek("joint_right"), "the jaw joints are not mirror images in x = 0");
    }
    jaw->finish();
  }
  if (auto eyes = root.table("eyes", core::Need::kRequired)) {
    bool ok = readEye(*eyes, "right", face.eyes[0]);
    ok = readEye(*eyes, "left", face.eyes[1]) && ok;
    if (ok) {
      if (!(face.eyes[1].centre.x > 0.0f))
        eyes->error(*eyes->peek("left"), "the left eye must have x > 0 (the face's left)");
      else if (!nearlyMirrored(face.eyes[0].centre, face.eyes[1].centre, kMirrorToleranceMm) ||
               face.eyes[0].radiusMm != face.eyes[1].radiusMm)
        eyes->error(*eyes->peek("right"), "the eyes are not mirror images in x = 0");
    }
    eyes->finish();
  }
  if (auto lids = root.table("lids")) readLids(*lids, face);
  const bool head = root.peek("head") != nullptr;
  if (auto t = root.table("head")) readHead(*t, face);
  if (auto tongue = root.table("tongue")) readTongue(*tongue, face);
  if (auto skin = root.table("skin", core::Need::kRequired)) readSkin(*skin, face);
  if (auto muscles = root.tables("muscles", core::Need::kRequired)) readMuscles(*muscles, face);
  if (auto folds = root.tables("folds")) readFolds(*folds, face);
  if (auto wrinkles = root.tables("wrinkles")) readWrinkles(*wrinkles, face);
  // Lids need their weights and weights their lids.
  const bool weights = !face.upperLidWeights.empty() && !face.lowerLidWeights.empty();
  if (face.lids.present() && !weights)
    root.error(*root.peek("lids"), "[lids] needs both upper_lid_weights and lower_lid_weights in [skin]");
  if (!face.lids.present() && (!face.upperLidWeights.empty() || !face.lowerLidWeights.empty()))
    root.error(*root.peek("skin"), "upper_lid_weights / lower_lid_weights in [skin] need a [lids] table");
  // The head needs its weights and the weights their head; without both the whole
  // face turns rigidly about an estimated pivot.
  if (head && face.headWeights.empty())
    root.error(*root.peek("head"), "[head] needs head_weights in [skin]");
  if (!head && !face.headWeights.empty())
    root.error(*root.peek("skin"), "head_weights in [skin] need a [head] table");
  if (!head) face.head.pivot = estimatedHeadPivot(face);
  // The tongue needs both its weights and the weights their tongue.
  const bool tongueWeights = !face.tongueTipWeights.empty() && !face.tongueBackWeights.empty();
  if (face.tongue.present && !tongueWeights)
    root.error(*root.peek("tongue"), "[tongue] needs both tongue_tip_weights and tongue_back_weights in [skin]");
  if (!face.tongue.present && (!face.tongueTipWeights.empty() || !face.tongueBackWeights.empty()))
    root.error(*root.peek("skin"), "tongue_tip_weights / tongue_back_weights in [skin] need a [tongue] table");
  root.finish();
  if (d.hasErrors()) throw core::InputError(std::move(d));
  return face;
}

}  // namespace

Face parseFace(std::string_view rigText, const std::string& rigName, std::string_view objText,
               const std::string& objName) {
  // The rig's syntax first: its error is the one to see, not the OBJ's.
  core::Diagnostics d;
  core::TomlDocument doc(rigText, rigName, d);
  if (!doc.ok()) throw core::InputError(std::move(d));
  return parseFaceDocument(doc, d, objText, objName);
}

Face loadFace(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::path rig = path;
  if (std::filesystem::is_directory(path, ec)) {
    if (std::filesystem::exists(path / "rig.toml", ec)) {
      rig = path / "rig.toml";
    } else if (std::filesystem::exists(path / "faceline.dat", ec)) {
      return loadWatersFace(path);
    } else {
      throw core::IoError(fmt::format(
          "{}: the folder holds neither a rig.toml (faceanim face) nor a faceline.dat (Waters' face)",
          path.string()));
    }
  }
  // The rig first (its syntax and the name of its geometry), then the OBJ it names,
  // then the whole check, whose OBJ errors come before the rig's.
  const std::string rigTextStr = core::readDataFile(rig, kMaxRigBytes, "a face rig");
  core::Diagnostics d;
  core::TomlDocument doc(rigTextStr, rig.string(), d);
  if (!doc.ok()) throw core::InputError(std::move(d));
  const std::filesystem::path obj = geometryPath(doc, rig);
  const std::string objTextStr = core::readDataFile(obj, kMaxObjBytes, "an OBJ face geometry");
  Face face = parseFaceDocument(doc, d, objTextStr, obj.string());
  face.source = path.string();
  if (const std::optional<std::filesystem::path> fibres = fibresPath(doc, rig)) {
    const std::string text = core::readDataFile(*fibres, kMaxFibresBytes, "a fibres file");
    face.fibres = parseFibres(text, fibres->string(), face.skin);
  }
  return face;
}

std::string objText(const Face& face) {
  std::string out =
      "# faceanim face geometry (millimetres; +y up, +z towards the viewer; origin on the\n"
      "# midline at the eyeball centres). Objects: skin (the deformable surface, whose\n"
      "# vertices the rig file's per-vertex lists follow in order), upper_teeth, lower_teeth,\n"
      "# eyeball (one eye at the origin looking down +z, placed at each [eyes] centre).\n";
  std::size_t base = 0;
  const std::array<std::pair<std::string_view, const TriMesh*>, 4> objs{
      {{"skin", &face.skin}, {"upper_teeth", &face.upperTeeth}, {"lower_teeth", &face.lowerTeeth},
       {"eyeball", &face.eyeball}}};
  for (const auto& [name, mesh] : objs) {
    appendObjObject(out, name, *mesh, base);
    base += mesh->positions.size();
  }
  return out;
}

std::string rigText(const Face& face, const std::string& geometryFile) {
  std::string o;
  o += "# faceanim face rig: see data/face/README.md for every key.\n";
  o += fmt::format("format = \"{}\"\n", kFormat);
  o += fmt::format("name = \"{}\"\n", face.name);
  o += fmt::format("geometry = \"{}\"\n", geometryFile);
  if (!face.fibres.empty())
    o += "# Hair, brows and lashes rooted on the skin.\nfibres = \"fibres.txt\"\n";
  o += "\n";
  auto v3 = [](const glm::vec3& p) { return fmt::format("[{}, {}, {}]", p.x, p.y, p.z); };
  o += "# The lower jaw turns about the axis through the two condyles (paper section 4.3).\n";
  o += "[jaw]\n";
  o += fmt::format("joint_right = {}\njoint_left = {}\nmax_open_deg = {}\n\n", v3(face.jaw.jointRight),
                   v3(face.jaw.jointLeft), face.jaw.maxOpenDeg);
  o += "# Eyeball centres; the eyeball object is placed at each (paper section 4.4).\n";
  o += fmt::format("[eyes.right]\ncentre = {}\nradius_mm = {}\n\n", v3(face.eyes[0].centre),
                   face.eyes[0].radiusMm);
  o += fmt::format("[eyes.left]\ncentre = {}\nradius_mm = {}\n\n", v3(face.eyes[1].centre),
                   face.eyes[1].radiusMm);
  if (face.lids.present()) {
    const Lids& l = face.lids;
    o += "# The eyelids turn about an axis through each eye centre; a skin vertex follows its\n"
         "# lid by its upper_lid_weights / lower_lid_weights entry (data/face/README.md).\n";
    o += fmt::format("[lids]\naxis_right = {}\nclose_deg = {}\nupper_raise_deg = {}\nlower_raise_deg = {}\n"
                     "lower_drop_deg = {}\nfollow_gaze_upper = {}\nfollow_gaze_lower = {}\n\n",
                     v3(l.axisRight), l.closeDeg, l.upperRaiseDeg, l.lowerRaiseDeg, l.lowerDropDeg,
                     l.followGazeUpper, l.followGazeLower);
  }
  if (!face.headWeights.empty()) {
    o += "# The head turns about this point in the neck; a skin vertex follows by its\n"
         "# head_weights entry (data/face/README.md).\n";
    o += fmt::format("[head]\npivot = {}\n\n", v3(face.head.pivot));
  }
  if (face.tongue.present) {
    const Tongue& g = face.tongue;
    o += "# The tongue: its tip goes to the ridge, its back to the palate, each vertex by its\n"
         "# tongue_tip_weights / tongue_back_weights entry (data/face/README.md).\n";
    o += fmt::format("[tongue]\nridge = {}\npalate = {}\ntip_anchor = {}\nback_anchor = {}\n\n", v3(g.ridge),
                     v3(g.palate), v3(g.tipAnchor), v3(g.backAnchor));
  }
  const std::size_t n = face.skin.positions.size();
  o += "# One entry per vertex of the skin object, in its order (the comment at the end of\n"
       "# each line is the index of the line's first vertex).\n";
  o += fmt::format("[skin]\nvertex_count = {}\n", n);
  auto perVertex = [&](std::string_view key, std::size_t perLine, auto&& item) {
    o += fmt::format("{} = [\n", key);
    for (std::size_t i = 0; i < n; i += perLine) {
      o += " ";
      for (std::size_t k = i; k < std::min(n, i + perLine); ++k) o += " " + item(k) + ",";
      o += fmt::format("  # {}\n", i);
    }
    o += "]\n";
  };
  perVertex("tags", 10, [&](std::size_t i) { return fmt::format("\"{}\"", tagName(face.vertexTags[i])); });
  perVertex("regions", 8, [&](std::size_t i) { return fmt::format("\"{}\"", regionName(face.regions[i])); });
  perVertex("jaw_weights", 12, [&](std::size_t i) { return fmt::format("{}", face.jawWeights[i]); });
  if (face.lids.present()) {
    perVertex("upper_lid_weights", 12, [&](std::size_t i) { return fmt::format("{}", face.upperLidWeights[i]); });
    perVertex("lower_lid_weights", 12, [&](std::size_t i) { return fmt::format("{}", face.lowerLidWeights[i]); });
  }
  if (face.tongue.present) {
    perVertex("tongue_tip_weights", 12, [&](std::size_t i) { return fmt::format("{}", face.tongueTipWeights[i]); });
    perVertex("tongue_back_weights", 12, [&](std::size_t i) { return fmt::format("{}", face.tongueBackWeights[i]); });
  }
  if (face.lipSealWeights.size() == n)
    perVertex("lip_seal_weights", 12, [&](std::size_t i) { return fmt::format("{}", face.lipSealWeights[i]); });
  perVertex("mirror", 16, [&](std::size_t i) { return fmt::format("{}", face.mirrorOf[i]); });
  if (face.skinZones.size() == n) {
    o += "# [oil, flush] of each vertex: the oily T-zone and the flushed cheeks, nose tip, ears.\n";
    perVertex("zones", 8, [&](std::size_t i) {
      return fmt::format("[{}, {}]", face.skinZones[i].oil, face.skinZones[i].flush);
    });
  }
  if (!face.headWeights.empty())
    perVertex("head_weights", 12, [&](std::size_t i) { return fmt::format("{}", face.headWeights[i]); });
  o += "\n# The linear muscles (Waters 1987; paper section 4.2). The muscle pulls a skin point P\n"
       "# inside the cone of half-angle zone_deg around V1->V2 and within fall_finish_mm of V1\n"
       "# towards V1 by spring_k_mm * contraction * a * r (design.md).\n";
  for (const Muscle& m : face.muscles) {
    o += "\n[[muscles]]\n";
    o += fmt::format("name = \"{}\"\n", m.name);
    o += fmt::format("v1 = {}\nv2 = {}\n", v3(m.v1), v3(m.v2));
    o += fmt::format("zone_deg = {}\nfall_start_mm = {}\nfall_finish_mm = {}\nspring_k_mm = {}\n",
                     m.zoneDeg, m.fallStart, m.fallFinish, m.springK);
    o += fmt::format("clamp = [{}, {}]\ntag = \"{}\"\n", m.clampMin, m.clampMax, tagName(m.tag));
    o += fmt::format("mirror = \"{}\"\n",
                     m.mirror >= 0 ? face.muscles[static_cast<std::size_t>(m.mirror)].name : "none");
  }
  auto drivers = [](const std::vector<Driver>& ds) {
    std::string s = "{ ";
    for (std::size_t i = 0; i < ds.size(); ++i) s += fmt::format("{}{} = {}", i ? ", " : "", ds[i].muscle, ds[i].weight);
    return s + " }";
  };
  if (!face.folds.empty())
    o += "\n# Folds and bulges that contractions deepen: skin within radius_mm of the segment\n"
         "# from -> to moves along its normal by depth_mm * (sum of weight * contraction)\n"
         "# (data/face/README.md).\n";
  for (const Fold& f : face.folds) {
    o += fmt::format("\n[[folds]]\nname = \"{}\"\ndrivers = {}\nfrom = {}\nto = {}\nradius_mm = {}\ndepth_mm = {}\n",
                     f.name, drivers(f.drivers), v3(f.from), v3(f.to), f.radiusMm, f.depthMm);
  }
  if (!face.wrinkles.empty())
    o += "\n# Fine wrinkles the renderer shades as grooves, as deep as their drivers contract\n"
         "# (data/face/README.md).\n";
  for (const Wrinkle& w : face.wrinkles) {
    o += fmt::format("\n[[wrinkles]]\nname = \"{}\"\ndrivers = {}\ncentre = {}\nradii_mm = [{}, {}]\nlines = \"{}\"\n",
                     w.name, drivers(w.drivers), v3(w.centre), w.radiiMm.x, w.radiiMm.y, linesName(w.lines));
    if (w.lines == Wrinkle::Lines::kRadial) o += fmt::format("origin = {}\n", v3(w.origin));
    o += fmt::format("spacing_mm = {}\ndepth = {}\n", w.spacingMm, w.depth);
  }
  return o;
}

void writeFace(const Face& face, const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw core::IoError(fmt::format("{}: cannot create folder: {}", folder.string(), ec.message()));
  std::vector<std::pair<std::string, std::string>> files{
      {{"face.obj", objText(face)}, {"rig.toml", rigText(face, "face.obj")}}};
  if (!face.fibres.empty()) files.emplace_back("fibres.txt", fibresText(face.fibres));
  for (const auto& [name, text] : files) core::writeFileAtomically(folder / name, text);
}

}  // namespace faceanim::face
