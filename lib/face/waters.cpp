#include "face/waters.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <glm/geometric.hpp>
#include <map>
#include <numbers>
#include <string>
#include <unordered_map>

#include "core/error.h"
#include "core/file_io.h"
#include "face/skin_zones.h"

namespace faceanim::face {

namespace {

constexpr float kCmToMm = 10.0f;
constexpr int kMaxCount = 1'000'000;
constexpr std::uint32_t kNoVertex = 0xffffffffu;

struct Token {
  std::string_view text;
  int line = 0;
  int column = 0;
};

/// Whitespace-separated tokens of a whole file, each with its line and column.
class TokenReader {
 public:
  explicit TokenReader(const std::filesystem::path& file) : file_(file.string()) {
    text_ = core::readDataFile(file, kMaxWatersFileBytes, "a Waters face file");
    int line = 1, column = 1;
    size_t i = 0;
    while (i < text_.size()) {
      const char ch = text_[i];
      if (ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n' || ch == '\f' || ch == '\v') {
        if (ch == '\n') {
          ++line;
          column = 1;
        } else {
          ++column;
        }
        ++i;
        continue;
      }
      const size_t start = i;
      const int startColumn = column;
      while (i < text_.size() && !std::isspace(static_cast<unsigned char>(text_[i]))) {
        ++i;
        ++column;
      }
      tokens_.push_back({std::string_view(text_).substr(start, i - start), line, startColumn});
    }
    endLoc_ = {file_, line, column};
  }

  bool atEnd() const { return pos_ >= tokens_.size(); }
  size_t position() const { return pos_; }
  void seek(size_t pos) { pos_ = pos; }
  const Token* peek(size_t ahead = 0) const {
    return pos_ + ahead < tokens_.size() ? &tokens_[pos_ + ahead] : nullptr;
  }

  core::SourceLoc loc(const Token& t) const { return {file_, t.line, t.column}; }
  [[noreturn]] void fail(const Token& t, const std::string& message) const {
    throw core::InputError(loc(t), message);
  }

  const Token& next(std::string_view what) {
    if (atEnd()) {
      throw core::InputError(endLoc_, fmt::format("unexpected end of file: expected {}", what));
    }
    return tokens_[pos_++];
  }

  float number(std::string_view what) {
    const Token& t = next(what);
    float v = 0.0f;
    if (!parseFloat(t.text, v)) fail(t, fmt::format("expected {}, found '{}'", what, t.text));
    if (!std::isfinite(v)) fail(t, fmt::format("{} is not a finite number: '{}'", what, t.text));
    return v;
  }

  int integer(std::string_view what, int lo, int hi) {
    const Token& t = next(what);
    int v = 0;
    const auto [p, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
    if (ec != std::errc() || p != t.text.data() + t.text.size())
      fail(t, fmt::format("expected {} (an integer), found '{}'", what, t.text));
    if (v < lo || v > hi) fail(t, fmt::format("{} is {}, outside [{}, {}]", what, v, lo, hi));
    return v;
  }

  void expectEnd(std::string_view after) const {
    if (const Token* t = peek()) fail(*t, fmt::format("unexpected '{}' after {}", t->text, after));
  }

  static bool parseFloat(std::string_view s, float& v) {
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && p == s.data() + s.size() && !s.empty();
  }

 private:
  std::string file_;
  std::string text_;
  std::vector<Token> tokens_;
  size_t pos_ = 0;
  core::SourceLoc endLoc_;
};

bool isNumber(const Token* t) {
  float v = 0.0f;
  return t != nullptr && TokenReader::parseFloat(t->text, v);
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

/// His name without its side prefix, mapped to ours (see waters.h).
std::string ourMuscleName(std::string_view his) {
  for (std::string_view prefix : {"Left_", "Right_", "L_", "R_"}) {
    if (his.substr(0, prefix.size()) == prefix) {
      his.remove_prefix(prefix.size());
      break;
    }
  }
  static const std::map<std::string, std::string> kNames = {
      {"zygomatic_major", "zygomatic_major"},
      {"angular_depressor", "depressor_anguli_oris"},
      {"frontalis_inner", "frontalis_inner"},
      {"frontalis_major", "frontalis_major"},
      {"frontalis_outer", "frontalis_outer"},
      {"labi_nasi", "levator_labii_superioris"},
      {"inner_labi_nasi", "levator_labii_superioris_alaeque_nasi"},
      {"lateral_corigator", "corrugator_supercilii"},
      {"secondary_frontalis", "frontalis_secondary"},
  };
  const std::string key = lower(his);
  const auto it = kNames.find(key);
  return it != kNames.end() ? it->second : key;
}

struct HalfMesh {
  std::vector<glm::vec3> positions;  // cm, as read
  std::vector<glm::uvec3> triangles;
};

HalfMesh readHalfFace(const std::filesystem::path& folder) {
  HalfMesh half;
  {
    TokenReader r(folder / "faceline.dat");
    const int n = r.integer("the vertex count", 3, kMaxCount);
    half.positions.reserve(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      glm::vec3 p;
      p.x = r.number(fmt::format("x of vertex {}", i + 1));
      p.y = r.number(fmt::format("y of vertex {}", i + 1));
      p.z = r.number(fmt::format("z of vertex {}", i + 1));
      half.positions.push_back(p);
    }
    r.expectEnd(fmt::format("the {} vertices", n));
  }
  {
    TokenReader r(folder / "index.dat");
    const int n = r.integer("the polygon count", 1, kMaxCount);
    const int nv = static_cast<int>(half.positions.size());
    for (int i = 0; i < n; ++i) {
      std::array<std::uint32_t, 4> idx{};
      std::array<const Token*, 4> at{};
      for (int k = 0; k < 4; ++k) {
        at[static_cast<size_t>(k)] = r.peek();
        const int v = r.integer(fmt::format("vertex {} of polygon {}", k + 1, i + 1), 1,
                                k == 0 ? std::max(nv, 1000) : nv);
        if (k == 0 && v > nv && v != 1000)
          r.fail(*at[0], fmt::format("vertex 1 of polygon {} is {}, outside [1, {}] "
                                     "(1000 marks a triangle)", i + 1, v, nv));
        idx[static_cast<size_t>(k)] = static_cast<std::uint32_t>(v);
      }
      const bool triangle = idx[0] == 1000;
      const size_t first = triangle ? 1 : 0;
      for (size_t a = first; a < 4; ++a)
        for (size_t b = a + 1; b < 4; ++b)
          if (idx[a] == idx[b])
            r.fail(*at[b], fmt::format("polygon {} uses vertex {} twice", i + 1, idx[b]));
      for (auto& v : idx) v -= 1;
      if (triangle) {
        half.triangles.emplace_back(idx[1], idx[2], idx[3]);
      } else {
        half.triangles.emplace_back(idx[0], idx[1], idx[2]);
        half.triangles.emplace_back(idx[0], idx[2], idx[3]);
      }
    }
    r.expectEnd(fmt::format("the {} polygons", n));
  }
  return half;
}

struct RawMuscle {
  std::string hisName;
  core::SourceLoc loc;
  glm::vec3 head{}, tail{};  // cm
  float fallStart = 0, fallFinish = 0, zoneDeg = 0, clamp = 0;
};

std::vector<RawMuscle> readMuscles(const std::filesystem::path& file, core::Diagnostics* warnings) {
  TokenReader r(file);
  const Token* countToken = r.peek();
  const int m = r.integer("the muscle count", 1, 10'000);
  std::vector<RawMuscle> out;
  for (int i = 0; i < m; ++i) {
    RawMuscle mu;
    const Token& name = r.next(fmt::format("the name of muscle {}", i + 1));
    if (isNumber(&name)) r.fail(name, fmt::format("expected the name of muscle {}, found the number '{}'", i + 1, name.text));
    mu.hisName = std::string(name.text);
    mu.loc = r.loc(name);
    std::array<float, 10> v{};
    static constexpr std::array<const char*, 10> kWhat = {
        "head x", "head y", "head z", "tail x", "tail y", "tail z",
        "fall start", "fall finish", "zone of influence", "clamp"};
    bool restarted = false;
    for (size_t k = 0; k < v.size(); ++k) {
      // The distributed file repeats its first lines: a record cut short by the muscle
      // count followed by a name is the file starting over.
      if (i == 0 && k == 6 && countToken != nullptr && r.peek() != nullptr &&
          r.peek()->text == countToken->text && r.peek(1) != nullptr && !isNumber(r.peek(1))) {
        if (warnings != nullptr) {
          warnings->warning(r.loc(*r.peek()),
                            fmt::format("muscle count repeated after an incomplete record for "
                                        "'{}'; reading the muscles from here", mu.hisName));
        }
        r.next("the muscle count");
        restarted = true;
        break;
      }
      v[k] = r.number(fmt::format("the {} of muscle '{}'", kWhat[k], mu.hisName));
    }
    if (restarted) {
      --i;
      continue;
    }
    mu.head = {v[0], v[1], v[2]};
    mu.tail = {v[3], v[4], v[5]};
    mu.fallStart = v[6];
    mu.fallFinish = v[7];
    mu.zoneDeg = v[8];
    mu.clamp = v[9];
    if (mu.head == mu.tail) r.fail(name, fmt::format("muscle '{}' has its head at its tail (V1 = V2)", mu.hisName));
    if (!(mu.fallStart >= 0.0f) || !(mu.fallFinish > mu.fallStart))
      r.fail(name, fmt::format("muscle '{}': fall start {} and fall finish {} must satisfy 0 <= Rs < Rf",
                               mu.hisName, mu.fallStart, mu.fallFinish));
    if (!(mu.zoneDeg > 0.0f) || !(mu.zoneDeg < 180.0f))
      r.fail(name, fmt::format("muscle '{}': zone of influence {} is outside (0, 180) degrees", mu.hisName, mu.zoneDeg));
    if (!(mu.clamp >= 0.0f)) r.fail(name, fmt::format("muscle '{}': clamp {} is negative", mu.hisName, mu.clamp));
    out.push_back(std::move(mu));
  }
  r.expectEnd(fmt::format("the {} muscles", m));
  return out;
}

/// Connected groups of the mesh's boundary edges (edges used by one triangle only).
std::vector<std::vector<std::uint32_t>> boundaryLoops(size_t vertexCount,
                                                      const std::vector<glm::uvec3>& tris) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edgeUse;
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a > b) std::swap(a, b);
      ++edgeUse[{a, b}];
    }
  std::vector<std::uint32_t> parent(vertexCount);
  for (size_t i = 0; i < vertexCount; ++i) parent[i] = static_cast<std::uint32_t>(i);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<bool> onBoundary(vertexCount, false);
  for (const auto& [e, n] : edgeUse) {
    if (n != 1) continue;
    onBoundary[e.first] = onBoundary[e.second] = true;
    parent[find(e.first)] = find(e.second);
  }
  std::map<std::uint32_t, std::vector<std::uint32_t>> groups;
  for (size_t v = 0; v < vertexCount; ++v)
    if (onBoundary[v]) groups[find(static_cast<std::uint32_t>(v))].push_back(static_cast<std::uint32_t>(v));
  std::vector<std::vector<std::uint32_t>> loops;
  for (auto& [root, g] : groups) loops.push_back(std::move(g));
  return loops;
}

glm::vec3 centroid(const std::vector<glm::vec3>& p, const std::vector<std::uint32_t>& ids) {
  glm::vec3 c(0.0f);
  for (auto i : ids) c += p[i];
  return c / static_cast<float>(ids.size());
}

float smoothstep01(float t) {
  t = std::clamp(t, 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

}  // namespace

Face loadWatersFace(const std::filesystem::path& folder, core::Diagnostics* warnings) {
  const HalfMesh half = readHalfFace(folder);
  const std::vector<RawMuscle> raw = readMuscles(folder / "muscle.dat", warnings);

  Face face;
  face.name = "waters";
  face.source = folder.string();

  // Mirror the half face: midline vertices (x == 0 exactly) are shared.
  const size_t nHalf = half.positions.size();
  std::vector<std::uint32_t> mirrorIndex(nHalf);
  auto& pos = face.skin.positions;
  for (size_t i = 0; i < nHalf; ++i) pos.push_back(half.positions[i] * kCmToMm);
  face.mirrorOf.assign(nHalf, kNoVertex);
  for (size_t i = 0; i < nHalf; ++i) {
    if (half.positions[i].x == 0.0f) {
      mirrorIndex[i] = static_cast<std::uint32_t>(i);
      face.mirrorOf[i] = static_cast<std::uint32_t>(i);
    } else {
      mirrorIndex[i] = static_cast<std::uint32_t>(pos.size());
      face.mirrorOf[i] = mirrorIndex[i];
      face.mirrorOf.push_back(static_cast<std::uint32_t>(i));
      pos.push_back({-pos[i].x, pos[i].y, pos[i].z});
    }
  }
  // Winding: counter-clockwise seen from the front (area-weighted normals towards +z).
  float frontness = 0.0f;
  for (const auto& t : half.triangles)
    frontness += glm::cross(pos[t.y] - pos[t.x], pos[t.z] - pos[t.x]).z;
  const bool flip = frontness < 0.0f;
  for (const auto& t : half.triangles) {
    const glm::uvec3 ccw = flip ? glm::uvec3(t.y, t.x, t.z) : t;
    face.skin.triangles.push_back(ccw);
    // The mirror image reverses the orientation: swap its first two vertices.
    face.skin.triangles.emplace_back(mirrorIndex[ccw.y], mirrorIndex[ccw.x], mirrorIndex[ccw.z]);
  }
  face.skin.materials.assign(face.skin.triangles.size(), Material::kSkin);
  const size_t n = pos.size();

  // Eye openings and the mouth slit from the boundary loops (see waters.h).
  const auto loops = boundaryLoops(n, face.skin.triangles);
  size_t perimeter = 0;
  for (size_t i = 1; i < loops.size(); ++i)
    if (loops[i].size() > loops[perimeter].size()) perimeter = i;
  int eyeLoop = -1, mouthLoop = -1;
  float eyeY = -1e30f, mouthY = 1e30f;
  for (size_t i = 0; i < loops.size(); ++i) {
    if (i == perimeter) continue;
    const glm::vec3 c = centroid(pos, loops[i]);
    if (c.x < -1.0f && c.y > eyeY) {
      eyeY = c.y;
      eyeLoop = static_cast<int>(i);
    }
    if (std::abs(c.x) <= 1.0f && c.y < mouthY) {
      mouthY = c.y;
      mouthLoop = static_cast<int>(i);
    }
  }
  if (eyeLoop < 0 || mouthLoop < 0) {
    throw core::InputError(core::SourceLoc{(folder / "index.dat").string(), 0, 0},
                           "cannot find the eye openings and the mouth slit of the face "
                           "(holes in the mesh) to place the eyes and the jaw");
  }
  glm::vec3 eyeR = centroid(pos, loops[static_cast<size_t>(eyeLoop)]);
  eyeR.z -= kEyeCentreBehindOpeningMm;
  const glm::vec3 origin(0.0f, eyeR.y, eyeR.z);
  for (auto& p : pos) p -= origin;
  eyeR -= origin;
  face.eyes[0].centre = eyeR;
  face.eyes[1].centre = {-eyeR.x, eyeR.y, eyeR.z};
  face.eyes[0].radiusMm = face.eyes[1].radiusMm = 12.0f;

  // Jaw weights: harmonic between the fixed upper and lower parts (see waters.h).
  const auto& slit = loops[static_cast<size_t>(mouthLoop)];
  const float yMouth = mouthY - origin.y;
  std::vector<std::vector<std::uint32_t>> neighbours(n);
  for (const auto& t : face.skin.triangles)
    for (int k = 0; k < 3; ++k) {
      neighbours[t[k]].push_back(t[(k + 1) % 3]);
      neighbours[t[(k + 1) % 3]].push_back(t[k]);
    }
  for (auto& nb : neighbours) {
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
  }
  std::vector<signed char> fixed(n, -1);  // -1 free, 0 or 1 fixed weight
  std::vector<float> w(n, 0.0f);
  for (size_t v = 0; v < n; ++v) {
    if (pos[v].y < yMouth - 12.0f) fixed[v] = 1;
    if (pos[v].y > yMouth + 8.0f) fixed[v] = 0;
  }
  std::vector<bool> inSlit(n, false);
  for (auto v : slit) inSlit[v] = true;
  float cornerX = 0.0f;
  for (auto v : slit) cornerX = std::max(cornerX, std::abs(pos[v].x));
  for (auto v : slit) {
    if (std::abs(pos[v].x) >= cornerX - 1e-3f) continue;  // the corners stay free
    float sumY = 0.0f;
    int count = 0;
    for (auto u : neighbours[v])
      if (!inSlit[u]) {
        sumY += pos[u].y;
        ++count;
      }
    if (count > 0) fixed[v] = sumY / static_cast<float>(count) < pos[v].y ? 1 : 0;
  }
  for (size_t v = 0; v < n; ++v)
    w[v] = fixed[v] >= 0 ? static_cast<float>(fixed[v])
                         : smoothstep01((yMouth + 8.0f - pos[v].y) / 20.0f);
  for (int iter = 0; iter < 400; ++iter) {  // Gauss-Seidel, deterministic order
    for (size_t v = 0; v < n; ++v) {
      if (fixed[v] >= 0 || neighbours[v].empty()) continue;
      float s = 0.0f;
      for (auto u : neighbours[v]) s += w[u];
      w[v] = s / static_cast<float>(neighbours[v].size());
    }
  }
  // Exact symmetry: the mirrored half copies the original half's weights (the
  // iteration's rounding depends on the vertex order).
  for (size_t v = nHalf; v < n; ++v) w[v] = w[face.mirrorOf[v]];
  face.jawWeights.resize(n);
  face.regions.resize(n);
  for (size_t v = 0; v < n; ++v) {
    const float x = std::clamp(w[v], 0.0f, 1.0f);
    const float wv = x < 1e-3f ? 0.0f : (x > 0.999f ? 1.0f : x);
    face.jawWeights[v] = wv;
    face.regions[v] = wv == 0.0f ? Region::kUpper : (wv == 1.0f ? Region::kLower : Region::kIntermediate);
  }
  face.vertexTags.assign(n, VertexTag::kBoth);
  face.jaw.jointRight = {-50.0f, eyeR.y - 20.0f, eyeR.z - 70.0f};
  face.jaw.jointLeft = {50.0f, eyeR.y - 20.0f, eyeR.z - 70.0f};
  face.jaw.maxOpenDeg = 30.0f;
  // His data has no skin zones: estimate them from the eyes.
  face.skinZones = skinZonesFromLandmarks(face);
  face.head.pivot = estimatedHeadPivot(face);  // no neck: the whole mask turns rigidly

  // Muscles: his tail is V1, his head V2 (see waters.h for the k and clamp mapping).
  for (const RawMuscle& r : raw) {
    Muscle m;
    const std::string base = ourMuscleName(r.hisName);
    m.v1 = r.tail * kCmToMm - origin;
    m.v2 = r.head * kCmToMm - origin;
    const float side = m.v1.x + m.v2.x;  // the corrugator's tail is on the midline
    m.name = base + (side < 0.0f ? "_r" : (side > 0.0f ? "_l" : ""));
    m.zoneDeg = r.zoneDeg;
    m.fallStart = r.fallStart * kCmToMm;
    m.fallFinish = r.fallFinish * kCmToMm;
    const float zoneRad = r.zoneDeg * std::numbers::pi_v<float> / 180.0f;
    m.springK = std::abs(1.0f - 1.0f / std::cos(zoneRad)) * glm::length(m.v2 - m.v1);
    m.clampMin = 0.0f;
    m.clampMax = r.clamp;
    m.tag = MotionTag::kBoth;
    if (face.findMuscle(m.name) >= 0)
      throw core::InputError(r.loc, fmt::format("muscle '{}' ('{}') appears twice", m.name, r.hisName));
    face.muscles.push_back(std::move(m));
  }
  for (size_t i = 0; i < face.muscles.size(); ++i) {
    Muscle& m = face.muscles[i];
    if (m.v1.x + m.v2.x == 0.0f) continue;
    const std::string& nm = m.name;
    const std::string other = nm.substr(0, nm.size() - 2) + (nm.back() == 'r' ? "_l" : "_r");
    const int j = face.findMuscle(other);
    if (j < 0) throw core::InputError(raw[i].loc, fmt::format("muscle '{}' ('{}') has no partner on the other side", nm, raw[i].hisName));
    m.mirror = j;
  }
  return face;
}

}  // namespace faceanim::face
