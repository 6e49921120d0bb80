#include "face/face_io.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "core/error.h"
#include "core/paths.h"
#include "face/obj.h"
#include "face/waters.h"

namespace faceanim::face {
namespace {

constexpr std::string_view kFormat = "faceanim-face 1";
/// How far a mirror partner may be from the exact mirror image, in mm (files written
/// by hand or by other tools round coordinates).
constexpr float kMirrorToleranceMm = 1e-3f;

std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw core::IoError(fmt::format("{}: cannot open for reading", p.string()));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw core::IoError(fmt::format("{}: read error", p.string()));
  return ss.str();
}

std::string lineOf(std::string_view text, int line) {
  std::size_t pos = 0;
  for (int l = 1; l < line && pos != std::string_view::npos; ++l) {
    pos = text.find('\n', pos);
    if (pos != std::string_view::npos) ++pos;
  }
  if (pos == std::string_view::npos || pos > text.size()) return {};
  std::size_t end = text.find('\n', pos);
  std::string s(text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos));
  if (!s.empty() && s.back() == '\r') s.pop_back();
  return s;
}

/// Reads one rig file, reporting into Diagnostics with the TOML node's position.
class RigReader {
 public:
  RigReader(std::string_view text, std::string file, core::Diagnostics& d)
      : text_(text), file_(std::move(file)), diag_(d) {}

  core::SourceLoc loc(const toml::node& n) const {
    const auto& s = n.source();
    return {file_, static_cast<int>(s.begin.line), static_cast<int>(s.begin.column)};
  }
  void error(const toml::node& n, const std::string& msg) {
    const core::SourceLoc l = loc(n);
    diag_.error(l, msg, lineOf(text_, l.line));
  }
  void errorAt(const core::SourceLoc& l, const std::string& msg) {
    diag_.error(l, msg, lineOf(text_, l.line));
  }

  /// Reports every key of `t` not in `known` (pbrt's ReportUnused).
  void checkKeys(const toml::table& t, std::initializer_list<std::string_view> known,
                 std::string_view where) {
    for (const auto& [k, v] : t) {
      bool ok = false;
      for (std::string_view n : known) ok = ok || k.str() == n;
      if (!ok) {
        std::string list;
        for (std::string_view n : known) list += (list.empty() ? "" : ", ") + std::string(n);
        const std::string msg = fmt::format("unknown key '{}' in {} (known keys: {})", k.str(), where, list);
        if (k.source().begin.line > 0)
          errorAt({file_, static_cast<int>(k.source().begin.line), static_cast<int>(k.source().begin.column)}, msg);
        else
          error(v, msg);
      }
    }
  }

  const toml::node* require(const toml::table& t, std::string_view key, std::string_view where) {
    const toml::node* n = t.get(key);
    if (!n) {
      core::SourceLoc l{file_, static_cast<int>(t.source().begin.line),
                        static_cast<int>(t.source().begin.column)};
      errorAt(l, fmt::format("missing key '{}' in {}", key, where));
    }
    return n;
  }

  bool number(const toml::node& n, float& out, std::string_view what) {
    double v = 0.0;
    if (auto f = n.as_floating_point()) {
      v = f->get();
    } else if (auto i = n.as_integer()) {
      v = static_cast<double>(i->get());
    } else {
      error(n, fmt::format("{} must be a number", what));
      return false;
    }
    if (!std::isfinite(v)) {
      error(n, fmt::format("{} must be finite (got {})", what, v));
      return false;
    }
    out = static_cast<float>(v);
    return true;
  }

  bool string(const toml::node& n, std::string& out, std::string_view what) {
    if (auto s = n.as_string()) {
      out = s->get();
      return true;
    }
    error(n, fmt::format("{} must be a string", what));
    return false;
  }

  bool vec3(const toml::node& n, glm::vec3& out, std::string_view what) {
    const toml::array* a = n.as_array();
    if (!a || a->size() != 3) {
      error(n, fmt::format("{} must be an array of three numbers [x, y, z] in mm", what));
      return false;
    }
    bool ok = true;
    for (int i = 0; i < 3; ++i) ok = number(*a->get(static_cast<std::size_t>(i)), out[i], what) && ok;
    return ok;
  }

  float getNumber(const toml::table& t, std::string_view key, std::string_view where, bool& ok) {
    float v = 0.0f;
    if (const toml::node* n = require(t, key, where)) {
      ok = number(*n, v, fmt::format("'{}'", key)) && ok;
    } else {
      ok = false;
    }
    return v;
  }
  glm::vec3 getVec3(const toml::table& t, std::string_view key, std::string_view where, bool& ok) {
    glm::vec3 v(0.0f);
    if (const toml::node* n = require(t, key, where)) {
      ok = vec3(*n, v, fmt::format("'{}'", key)) && ok;
    } else {
      ok = false;
    }
    return v;
  }
  std::string getString(const toml::table& t, std::string_view key, std::string_view where,
                        bool& ok) {
    std::string v;
    if (const toml::node* n = require(t, key, where)) {
      ok = string(*n, v, fmt::format("'{}'", key)) && ok;
    } else {
      ok = false;
    }
    return v;
  }
  const toml::table* getTable(const toml::table& t, std::string_view key, std::string_view where) {
    const toml::node* n = require(t, key, where);
    if (!n) return nullptr;
    if (!n->is_table()) {
      error(*n, fmt::format("'{}' must be a table", key));
      return nullptr;
    }
    return n->as_table();
  }
  /// A per-vertex array of `count` entries, or nullptr after reporting why not.
  const toml::array* getPerVertex(const toml::table& t, std::string_view key, std::size_t count) {
    const toml::node* n = require(t, key, "[skin]");
    if (!n) return nullptr;
    const toml::array* a = n->as_array();
    if (!a) {
      error(*n, fmt::format("'{}' must be an array with one entry per skin vertex", key));
      return nullptr;
    }
    if (a->size() != count) {
      error(*n, fmt::format("'{}' has {} entries but the skin has {} vertices", key, a->size(),
                            count));
      return nullptr;
    }
    return a;
  }

  const std::string& file() const { return file_; }

 private:
  std::string_view text_;
  std::string file_;
  core::Diagnostics& diag_;
};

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

bool parseVertexTag(std::string_view s, VertexTag& t) {
  for (VertexTag c : {VertexTag::kUpper, VertexTag::kLower, VertexTag::kBoth, VertexTag::kNone,
                      VertexTag::kJawRot})
    if (tagName(c) == s) {
      t = c;
      return true;
    }
  return false;
}

bool parseMotionTag(std::string_view s, MotionTag& t) {
  for (MotionTag c : {MotionTag::kUpper, MotionTag::kLower, MotionTag::kBoth})
    if (tagName(c) == s) {
      t = c;
      return true;
    }
  return false;
}

bool parseRegion(std::string_view s, Region& r) {
  for (Region c : {Region::kUpper, Region::kIntermediate, Region::kLower})
    if (regionName(c) == s) {
      r = c;
      return true;
    }
  return false;
}

void readSkin(RigReader& rd, const toml::table& skin, Face& face) {
  rd.checkKeys(skin, {"vertex_count", "tags", "regions", "jaw_weights", "mirror"}, "[skin]");
  const std::size_t n = face.skin.positions.size();
  if (const toml::node* c = rd.require(skin, "vertex_count", "[skin]")) {
    const auto* i = c->as_integer();
    if (!i)
      rd.error(*c, "'vertex_count' must be an integer");
    else if (i->get() != static_cast<std::int64_t>(n))
      rd.error(*c, fmt::format("'vertex_count' is {} but the geometry's skin object has {} vertices",
                               i->get(), n));
  }
  face.vertexTags.assign(n, VertexTag::kNone);
  face.regions.assign(n, Region::kUpper);
  face.jawWeights.assign(n, 0.0f);
  face.mirrorOf.assign(n, 0);
  if (const toml::array* a = rd.getPerVertex(skin, "tags", n)) {
    for (std::size_t i = 0; i < n; ++i) {
      const toml::node& e = *a->get(i);
      std::string s;
      if (!rd.string(e, s, fmt::format("tags[{}]", i))) continue;
      if (!parseVertexTag(s, face.vertexTags[i]))
        rd.error(e, fmt::format("unknown vertex tag '{}' (known: UPPER, LOWER, BOTH, NONE, JAWROT)", s));
    }
  }
  if (const toml::array* a = rd.getPerVertex(skin, "regions", n)) {
    for (std::size_t i = 0; i < n; ++i) {
      const toml::node& e = *a->get(i);
      std::string s;
      if (!rd.string(e, s, fmt::format("regions[{}]", i))) continue;
      if (!parseRegion(s, face.regions[i]))
        rd.error(e, fmt::format("unknown region '{}' (known: upper, intermediate, lower)", s));
    }
  }
  if (const toml::array* a = rd.getPerVertex(skin, "jaw_weights", n)) {
    for (std::size_t i = 0; i < n; ++i) {
      const toml::node& e = *a->get(i);
      float w = 0.0f;
      if (!rd.number(e, w, fmt::format("jaw_weights[{}]", i))) continue;
      if (w < 0.0f || w > 1.0f)
        rd.error(e, fmt::format("jaw weight {} of vertex {} is outside 0..1", w, i));
      face.jawWeights[i] = w;
    }
  }
  if (const toml::array* a = rd.getPerVertex(skin, "mirror", n)) {
    std::vector<bool> ok(n, false);
    for (std::size_t i = 0; i < n; ++i) {
      const toml::node& e = *a->get(i);
      const auto* v = e.as_integer();
      if (!v) {
        rd.error(e, fmt::format("mirror[{}] must be a vertex index", i));
        continue;
      }
      if (v->get() < 0 || v->get() >= static_cast<std::int64_t>(n)) {
        rd.error(e, fmt::format("mirror[{}] = {} is out of range (the skin has {} vertices)", i,
                                v->get(), n));
        continue;
      }
      face.mirrorOf[i] = static_cast<std::uint32_t>(v->get());
      ok[i] = true;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!ok[i]) continue;
      const std::uint32_t m = face.mirrorOf[i];
      const toml::node& e = *a->get(i);
      const glm::vec3& p = face.skin.positions[i];
      if (ok[m] && face.mirrorOf[m] != i) {
        rd.error(e, fmt::format("mirror[{}] = {} but mirror[{}] = {}: pairs must point at each other",
                                i, m, m, face.mirrorOf[m]));
      } else if (!nearlyMirrored(p, face.skin.positions[m], kMirrorToleranceMm)) {
        rd.error(e, fmt::format("vertex {} at {} and its mirror {} at {} are not mirror images in "
                                "x = 0",
                                i, fmtVec(p), m, fmtVec(face.skin.positions[m])));
      } else if (ok[m] && face.vertexTags[i] != face.vertexTags[m]) {
        rd.error(e, fmt::format("vertex {} ({}) and its mirror {} ({}) have different tags", i,
                                tagName(face.vertexTags[i]), m, tagName(face.vertexTags[m])));
      } else if (std::abs(face.jawWeights[i] - face.jawWeights[m]) > 1e-4f) {
        rd.error(e, fmt::format("vertex {} and its mirror {} have different jaw weights ({} and {})",
                                i, m, face.jawWeights[i], face.jawWeights[m]));
      }
    }
  }
  // Table 1: the jaw moves only LOWER, BOTH and JAWROT vertices, so a weight on another
  // tag would be silently ignored; refuse it instead.
  if (const toml::node* w = skin.get("jaw_weights"); w && w->is_array() &&
                                                    w->as_array()->size() == n &&
                                                    face.vertexTags.size() == n) {
    for (std::size_t i = 0; i < n; ++i)
      if (face.jawWeights[i] > 0.0f && !moves(MotionTag::kJawRot, face.vertexTags[i]))
        rd.error(*w->as_array()->get(i),
                 fmt::format("vertex {} has jaw weight {} but its tag {} is not moved by the jaw",
                             i, face.jawWeights[i], tagName(face.vertexTags[i])));
  }
}

void readMuscles(RigReader& rd, const toml::node& node, Face& face) {
  const toml::array* arr = node.as_array();
  if (!arr || !arr->is_array_of_tables()) {
    rd.error(node, "'muscles' must be an array of tables ([[muscles]])");
    return;
  }
  std::vector<std::string> mirrorNames;
  std::vector<const toml::table*> tables;
  for (const toml::node& e : *arr) {
    const toml::table& t = *e.as_table();
    rd.checkKeys(t, {"name", "v1", "v2", "zone_deg", "fall_start_mm", "fall_finish_mm",
                     "spring_k_mm", "clamp", "tag", "mirror"},
                 "[[muscles]]");
    Muscle m;
    bool ok = true;
    m.name = rd.getString(t, "name", "[[muscles]]", ok);
    m.v1 = rd.getVec3(t, "v1", "[[muscles]]", ok);
    m.v2 = rd.getVec3(t, "v2", "[[muscles]]", ok);
    m.zoneDeg = rd.getNumber(t, "zone_deg", "[[muscles]]", ok);
    m.fallStart = rd.getNumber(t, "fall_start_mm", "[[muscles]]", ok);
    m.fallFinish = rd.getNumber(t, "fall_finish_mm", "[[muscles]]", ok);
    m.springK = rd.getNumber(t, "spring_k_mm", "[[muscles]]", ok);
    const std::string tag = rd.getString(t, "tag", "[[muscles]]", ok);
    const std::string mirror = rd.getString(t, "mirror", "[[muscles]]", ok);
    if (const toml::node* c = rd.require(t, "clamp", "[[muscles]]")) {
      const toml::array* ca = c->as_array();
      if (!ca || ca->size() != 2) {
        rd.error(*c, "'clamp' must be [min, max]");
      } else if (rd.number(*ca->get(0), m.clampMin, "clamp min") &&
                 rd.number(*ca->get(1), m.clampMax, "clamp max") && m.clampMin > m.clampMax) {
        rd.error(*c, fmt::format("clamp min {} is greater than max {}", m.clampMin, m.clampMax));
      }
    }
    if (const toml::node* n = t.get("name"); n && ok) {
      if (!isSnakeCase(m.name))
        rd.error(*n, fmt::format("muscle name '{}' must be lower_snake_case", m.name));
      if (face.findMuscle(m.name) >= 0)
        rd.error(*n, fmt::format("muscle '{}' is defined twice", m.name));
    }
    if (const toml::node* n = t.get("tag"); n && !tag.empty() && !parseMotionTag(tag, m.tag))
      rd.error(*n, fmt::format("unknown muscle tag '{}' (known: UPPER, LOWER, BOTH)", tag));
    if (ok) {
      if (m.v1 == m.v2) rd.error(*t.get("v2"), "V1 and V2 are the same point: the muscle has no direction");
      if (!(m.zoneDeg > 0.0f && m.zoneDeg <= 180.0f))
        rd.error(*t.get("zone_deg"), fmt::format("zone {} degrees is outside (0, 180]", m.zoneDeg));
      if (!(m.fallStart > 0.0f))
        rd.error(*t.get("fall_start_mm"), fmt::format("fall start Rs = {} must be > 0", m.fallStart));
      if (!(m.fallFinish > m.fallStart))
        rd.error(*t.get("fall_finish_mm"),
                 fmt::format("fall finish Rf = {} must be greater than fall start Rs = {}",
                             m.fallFinish, m.fallStart));
    }
    face.muscles.push_back(m);
    mirrorNames.push_back(mirror);
    tables.push_back(&t);
  }
  // Pairs: each names the other, and the pair's geometry is mirror-symmetric.
  for (std::size_t i = 0; i < face.muscles.size(); ++i) {
    Muscle& m = face.muscles[i];
    const toml::table& t = *tables[i];
    const toml::node* mn = t.get("mirror");
    if (!mn || !mn->is_string()) continue;
    if (mirrorNames[i] == "none") {
      if (m.v1.x != 0.0f || m.v2.x != 0.0f)
        rd.error(*mn, fmt::format("muscle '{}' has no mirror partner but is not on the midline "
                                  "(V1.x = {}, V2.x = {})",
                                  m.name, m.v1.x, m.v2.x));
      continue;
    }
    const int j = face.findMuscle(mirrorNames[i]);
    if (j < 0) {
      rd.error(*mn, fmt::format("mirror '{}' is not a muscle of this face (or write \"none\")",
                                mirrorNames[i]));
      continue;
    }
    if (static_cast<std::size_t>(j) == i) {
      rd.error(*mn, fmt::format("muscle '{}' names itself as its mirror (write \"none\")", m.name));
      continue;
    }
    m.mirror = j;
    const Muscle& o = face.muscles[static_cast<std::size_t>(j)];
    if (mirrorNames[static_cast<std::size_t>(j)] != m.name) {
      rd.error(*mn, fmt::format("muscle '{}' names '{}' as its mirror, but '{}' names '{}'", m.name,
                                o.name, o.name, mirrorNames[static_cast<std::size_t>(j)]));
    } else if (!nearlyMirrored(m.v1, o.v1, kMirrorToleranceMm) ||
               !nearlyMirrored(m.v2, o.v2, kMirrorToleranceMm)) {
      rd.error(*mn, fmt::format("muscles '{}' and '{}' are not mirror images in x = 0", m.name, o.name));
    } else if (m.zoneDeg != o.zoneDeg || m.fallStart != o.fallStart ||
               m.fallFinish != o.fallFinish || m.springK != o.springK ||
               m.clampMin != o.clampMin || m.clampMax != o.clampMax || m.tag != o.tag) {
      rd.error(*mn, fmt::format("muscles '{}' and '{}' differ in zone, falloff, k, clamp or tag",
                                m.name, o.name));
    }
  }
}

void readEye(RigReader& rd, const toml::table& eyes, std::string_view key, Eye& eye, bool& ok) {
  const toml::table* t = rd.getTable(eyes, key, "[eyes]");
  if (!t) {
    ok = false;
    return;
  }
  const std::string where = fmt::format("[eyes.{}]", key);
  rd.checkKeys(*t, {"centre", "radius_mm"}, where);
  eye.centre = rd.getVec3(*t, "centre", where, ok);
  eye.radiusMm = rd.getNumber(*t, "radius_mm", where, ok);
  if (ok && !(eye.radiusMm > 0.0f))
    rd.error(*t->get("radius_mm"), fmt::format("eye radius {} must be > 0", eye.radiusMm));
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

Face parseFace(std::string_view rigText, const std::string& rigName, std::string_view objText,
               const std::string& objName) {
  core::Diagnostics d;
  Face face;
  face.source = rigName;
  {
    std::vector<ObjObject> objects = parseObj(objText, objName, d);
    assignObjects(objects, face, objName, d);
  }
  if (d.hasErrors()) throw core::InputError(std::move(d));

  toml::table root;
  try {
    root = toml::parse(rigText, rigName);
  } catch (const toml::parse_error& e) {
    const auto& s = e.source();
    d.error({rigName, static_cast<int>(s.begin.line), static_cast<int>(s.begin.column)},
            std::string(e.description()), lineOf(rigText, static_cast<int>(s.begin.line)));
    throw core::InputError(std::move(d));
  }
  RigReader rd(rigText, rigName, d);
  rd.checkKeys(root, {"format", "name", "geometry", "jaw", "eyes", "skin", "muscles"}, "the rig file");
  bool ok = true;
  const std::string format = rd.getString(root, "format", "the rig file", ok);
  if (ok && format != kFormat)
    rd.error(*root.get("format"), fmt::format("unsupported format '{}' (expected '{}')", format, kFormat));
  face.name = rd.getString(root, "name", "the rig file", ok);
  rd.getString(root, "geometry", "the rig file", ok);

  if (const toml::table* jaw = rd.getTable(root, "jaw", "the rig file")) {
    rd.checkKeys(*jaw, {"joint_right", "joint_left", "max_open_deg"}, "[jaw]");
    bool jok = true;
    face.jaw.jointRight = rd.getVec3(*jaw, "joint_right", "[jaw]", jok);
    face.jaw.jointLeft = rd.getVec3(*jaw, "joint_left", "[jaw]", jok);
    face.jaw.maxOpenDeg = rd.getNumber(*jaw, "max_open_deg", "[jaw]", jok);
    if (jok) {
      if (!(face.jaw.jointLeft.x > 0.0f))
        rd.error(*jaw->get("joint_left"), "the left jaw joint must have x > 0 (the face's left)");
      if (!nearlyMirrored(face.jaw.jointLeft, face.jaw.jointRight, kMirrorToleranceMm))
        rd.error(*jaw->get("joint_right"), "the jaw joints are not mirror images in x = 0");
      if (!(face.jaw.maxOpenDeg > 0.0f && face.jaw.maxOpenDeg <= 90.0f))
        rd.error(*jaw->get("max_open_deg"),
                 fmt::format("max_open_deg {} is outside (0, 90]", face.jaw.maxOpenDeg));
    }
  }
  if (const toml::table* eyes = rd.getTable(root, "eyes", "the rig file")) {
    rd.checkKeys(*eyes, {"right", "left"}, "[eyes]");
    bool eok = true;
    readEye(rd, *eyes, "right", face.eyes[0], eok);
    readEye(rd, *eyes, "left", face.eyes[1], eok);
    if (eok) {
      if (!(face.eyes[1].centre.x > 0.0f))
        rd.error(*eyes->get("left"), "the left eye must have x > 0 (the face's left)");
      else if (!nearlyMirrored(face.eyes[0].centre, face.eyes[1].centre, kMirrorToleranceMm) ||
               face.eyes[0].radiusMm != face.eyes[1].radiusMm)
        rd.error(*eyes->get("right"), "the eyes are not mirror images in x = 0");
    }
  }
  if (const toml::table* skin = rd.getTable(root, "skin", "the rig file")) readSkin(rd, *skin, face);
  if (const toml::node* m = rd.require(root, "muscles", "the rig file")) readMuscles(rd, *m, face);
  if (d.hasErrors()) throw core::InputError(std::move(d));
  return face;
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
  const std::string rigTextStr = readFile(rig);
  // The geometry file is named by the rig; find it before the full check so that its
  // errors come first.
  std::string geometry;
  try {
    toml::table root = toml::parse(rigTextStr, rig.string());
    if (auto g = root["geometry"].value<std::string>()) geometry = *g;
  } catch (const toml::parse_error&) {
    // parseFace reports it with its position.
  }
  if (geometry.empty()) return parseFace(rigTextStr, rig.string(), "", "(no geometry)");
  const std::filesystem::path obj = rig.parent_path() / geometry;
  Face face = parseFace(rigTextStr, rig.string(), readFile(obj), obj.string());
  face.source = path.string();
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
  o += fmt::format("geometry = \"{}\"\n\n", geometryFile);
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
  perVertex("mirror", 16, [&](std::size_t i) { return fmt::format("{}", face.mirrorOf[i]); });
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
  return o;
}

void writeFace(const Face& face, const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw core::IoError(fmt::format("{}: cannot create folder: {}", folder.string(), ec.message()));
  const std::array<std::pair<std::string, std::string>, 2> files{
      {{"face.obj", objText(face)}, {"rig.toml", rigText(face, "face.obj")}}};
  for (const auto& [name, text] : files) {
    const std::filesystem::path target = folder / name;
    const std::filesystem::path tmp = folder / (name + ".tmp");
    {
      std::ofstream out(tmp, std::ios::binary);
      out << text;
      if (!out) throw core::IoError(fmt::format("{}: cannot write", tmp.string()));
    }
    std::filesystem::rename(tmp, target, ec);
    if (ec) throw core::IoError(fmt::format("{}: cannot rename to {}: {}", tmp.string(),
                                            target.string(), ec.message()));
  }
}

}  // namespace faceanim::face
