#include "face/obj.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>

namespace faceanim::face {
namespace {

struct Token {
  std::string_view text;
  int column = 1;  // 1-based, in characters (OBJ statements are ASCII)
};

/// The tokens of `line` into `tokens` (cleared first; reused from line to line).
void splitTokens(std::string_view line, std::vector<Token>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    tokens.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
  }
}

bool parseFloat(std::string_view s, float& out) {
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end;
}

bool parseInt(std::string_view s, long long& out) {
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end;
}

}  // namespace

std::vector<ObjObject> parseObj(std::string_view text, const std::string& fileName,
                                core::Diagnostics& diagnostics) {
  std::vector<ObjObject> objects;
  std::size_t totalVertices = 0;   // all `v` lines so far
  std::size_t objectBase = 0;      // global index of the current object's first vertex
  Material material = Material::kCount;
  int lineNo = 0;
  std::size_t pos = 0;
  std::vector<Token> tok;
  while (pos <= text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++lineNo;
    std::string_view rawLine = line;
    if (!rawLine.empty() && rawLine.back() == '\r') rawLine.remove_suffix(1);
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    splitTokens(line, tok);
    if (tok.empty()) {
      if (eol == text.size()) break;
      continue;
    }
    // Each kind of error is reported at most core::kMaxDiagnosticsPerKind times, then
    // counted: a broken file of a million lines gives a screenful, not a million lines.
    auto err = [&](int column, const char* kind, std::string message) {
      core::Diagnostic d;
      d.severity = core::Severity::Error;
      d.loc = {fileName, lineNo, column};
      d.kind = kind;
      d.message = std::move(message);
      if (diagnostics.keeps(d.severity, d.kind)) d.lineText = std::string(rawLine);
      diagnostics.add(std::move(d));
    };
    const std::string_view kw = tok[0].text;
    if (kw == "o") {
      if (tok.size() != 2) {
        err(tok[0].column, "obj-object-name", "'o' takes exactly one object name");
        continue;
      }
      objects.push_back({std::string(tok[1].text), lineNo, {}});
      objectBase = totalVertices;
      material = Material::kCount;
    } else if (kw == "v") {
      ++totalVertices;
      if (objects.empty()) {
        err(tok[0].column, "obj-vertex-before-object", "vertex before the first 'o' statement");
        continue;
      }
      if (tok.size() != 4 && tok.size() != 5) {
        err(tok[0].column, "obj-vertex-coordinates", "'v' takes three coordinates (x y z)");
        objects.back().mesh.positions.emplace_back(0.0f);
        continue;
      }
      glm::vec3 p(0.0f);
      for (int k = 0; k < 3; ++k) {
        const Token& t = tok[static_cast<std::size_t>(k) + 1];
        float value = 0.0f;
        if (!parseFloat(t.text, value)) {
          err(t.column, "obj-not-a-number", fmt::format("'{}' is not a number", t.text));
        } else if (!std::isfinite(value)) {
          err(t.column, "obj-not-finite", fmt::format("coordinate '{}' is not finite", t.text));
        } else {
          p[k] = value;
        }
      }
      objects.back().mesh.positions.push_back(p);
    } else if (kw == "f") {
      if (objects.empty()) {
        err(tok[0].column, "obj-face-before-object", "face before the first 'o' statement");
        continue;
      }
      if (tok.size() < 4) {
        err(tok[0].column, "obj-face-vertices", "a face needs at least three vertices");
        continue;
      }
      if (material == Material::kCount) {
        err(tok[0].column, "obj-face-before-usemtl",
            fmt::format("face in object '{}' before any 'usemtl'", objects.back().name));
        continue;
      }
      ObjObject& obj = objects.back();
      std::vector<std::uint32_t> idx;
      bool ok = true;
      for (std::size_t k = 1; k < tok.size(); ++k) {
        const Token& t = tok[k];
        const std::string_view ref = t.text.substr(0, t.text.find('/'));
        long long i = 0;
        if (!parseInt(ref, i) || i == 0) {
          err(t.column, "obj-not-a-reference",
              fmt::format("'{}' is not a vertex reference", t.text));
          ok = false;
          continue;
        }
        // OBJ indices are 1-based and global; negative ones count back from the last vertex.
        const long long global = i > 0 ? i - 1 : static_cast<long long>(totalVertices) + i;
        if (global < 0 || global >= static_cast<long long>(totalVertices)) {
          err(t.column, "obj-vertex-out-of-range",
              fmt::format("vertex {} out of range (there are {} vertices so far)", i,
                          totalVertices));
          ok = false;
          continue;
        }
        if (global < static_cast<long long>(objectBase)) {
          err(t.column, "obj-vertex-of-earlier-object",
              fmt::format("vertex {} belongs to an earlier object, not to '{}'", i, obj.name));
          ok = false;
          continue;
        }
        const auto local = static_cast<std::uint32_t>(global - static_cast<long long>(objectBase));
        for (std::uint32_t prev : idx)
          if (prev == local) {
            err(t.column, "obj-vertex-twice",
                fmt::format("vertex {} appears twice in one face", i));
            ok = false;
          }
        idx.push_back(local);
      }
      if (!ok) continue;
      for (std::size_t k = 1; k + 1 < idx.size(); ++k) {
        obj.mesh.triangles.emplace_back(idx[0], idx[k], idx[k + 1]);
        obj.mesh.materials.push_back(material);
      }
    } else if (kw == "usemtl") {
      if (tok.size() != 2) {
        err(tok[0].column, "obj-usemtl-name", "'usemtl' takes exactly one material name");
        continue;
      }
      const Material m = materialFromName(tok[1].text);
      if (m == Material::kCount) {
        std::string known;
        for (int i = 0; i < static_cast<int>(Material::kCount); ++i)
          known += (i ? ", " : "") + std::string(materialName(static_cast<Material>(i)));
        err(tok[1].column, "obj-unknown-material",
            fmt::format("unknown material '{}' (known: {})", tok[1].text, known));
        continue;
      }
      material = m;
    } else if (kw == "g" || kw == "s" || kw == "vn" || kw == "vt" || kw == "mtllib") {
      // Accepted and not used (see obj.h).
    } else {
      err(tok[0].column, "obj-unknown-statement", fmt::format("unknown OBJ statement '{}'", kw));
    }
    if (eol == text.size()) break;
  }
  return objects;
}

void appendObjObject(std::string& out, std::string_view name, const TriMesh& mesh,
                     std::size_t vertexBase, const ObjPart& part) {
  out += fmt::format("o {}\n", name);
  if (part.group) out += fmt::format("g {}\n", name);
  const std::span<const glm::vec3> positions = part.positions.empty() ? mesh.positions : part.positions;
  for (const glm::vec3& p : positions) out += fmt::format("v {} {} {}\n", p.x, p.y, p.z);
  for (const glm::vec3& n : part.normals) out += fmt::format("vn {} {} {}\n", n.x, n.y, n.z);
  Material current = Material::kCount;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Material m = i < mesh.materials.size() ? mesh.materials[i] : Material::kSkin;
    if (m != current) {
      current = m;
      out += fmt::format("usemtl {}\n", materialName(current));
    }
    const glm::uvec3& t = mesh.triangles[i];
    const std::size_t a = vertexBase + t.x + 1, b = vertexBase + t.y + 1, c = vertexBase + t.z + 1;
    if (part.normals.empty()) {
      out += fmt::format("f {} {} {}\n", a, b, c);
    } else {
      out += fmt::format("f {}//{} {}//{} {}//{}\n", a, a, b, b, c, c);
    }
  }
}

}  // namespace faceanim::face
