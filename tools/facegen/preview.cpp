// A small z-buffer rasteriser for looking at the generated face without the renderer:
// smooth-shaded front, three-quarter and profile views. Back faces are drawn magenta,
// so holes and flipped triangles show at once.

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <vector>

#include "core/error.h"
#include "facegen.h"
#include "sculpt.h"

namespace faceanim::facegen {
namespace {

using face::Material;
using glm::vec3;

vec3 albedo(Material m) {
  switch (m) {
    case Material::kSkin: return {0.80f, 0.60f, 0.50f};
    case Material::kLips: return {0.72f, 0.38f, 0.36f};
    case Material::kBrow: return {0.30f, 0.20f, 0.14f};
    case Material::kHair: return {0.22f, 0.15f, 0.10f};
    case Material::kCavity: return {0.10f, 0.03f, 0.03f};
    case Material::kTongue: return {0.70f, 0.32f, 0.32f};
    case Material::kGums: return {0.80f, 0.42f, 0.42f};
    case Material::kTeeth: return {0.92f, 0.90f, 0.82f};
    case Material::kSclera: return {0.93f, 0.92f, 0.90f};
    case Material::kIris: return {0.30f, 0.20f, 0.10f};
    case Material::kPupil: return {0.02f, 0.02f, 0.02f};
    case Material::kCount: break;
  }
  return {1.0f, 0.0f, 1.0f};
}

struct Mesh {
  std::vector<vec3> p, n;
  std::vector<glm::uvec3> t;
  std::vector<Material> m;
};

Mesh withNormals(const face::TriMesh& tm, const std::vector<vec3>& positions) {
  Mesh out;
  out.p = positions;
  out.t = tm.triangles;
  out.m = tm.materials;
  out.n.assign(positions.size(), vec3(0.0f));
  for (const auto& t : tm.triangles) {
    const vec3 fn = glm::cross(positions[t.y] - positions[t.x], positions[t.z] - positions[t.x]);
    out.n[t.x] += fn;
    out.n[t.y] += fn;
    out.n[t.z] += fn;
  }
  for (vec3& v : out.n) {
    const float l = glm::length(v);
    v = l > 0.0f ? v / l : vec3(0.0f, 0.0f, 1.0f);
  }
  return out;
}

/// Rotation about the x axis through `pivot` by `rad` (the jaw; positive opens).
vec3 rotateJaw(const vec3& p, const vec3& pivot, float rad) {
  const vec3 q = p - pivot;
  const float c = std::cos(rad), s = std::sin(rad);
  return pivot + vec3(q.x, c * q.y - s * q.z, s * q.y + c * q.z);
}

void render(const std::vector<Mesh>& meshes, float yawDeg, int width, int height,
            const std::filesystem::path& file) {
  const float yaw = degToRad(yawDeg);
  const vec3 target{0.0f, -22.0f, -30.0f};
  const float dist = 700.0f;
  const vec3 eye = target + dist * vec3(std::sin(yaw), 0.08f, std::cos(yaw));
  const vec3 fwd = glm::normalize(target - eye);
  const vec3 right = glm::normalize(glm::cross(fwd, vec3(0.0f, 1.0f, 0.0f)));
  const vec3 up = glm::cross(right, fwd);
  const float focal = static_cast<float>(height) / (2.0f * std::tan(0.5f * 0.36f));
  const vec3 key = glm::normalize(vec3(-0.4f, 0.5f, 0.8f));
  const vec3 fill = glm::normalize(vec3(0.6f, 0.1f, 0.5f));
  std::vector<float> depth(static_cast<std::size_t>(width * height), 1e30f);
  std::vector<float> rgb(static_cast<std::size_t>(width * height * 3), 0.0f);
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = 0.55f;
    rgb[i + 1] = 0.6f;
    rgb[i + 2] = 0.65f;
  }
  for (const Mesh& mesh : meshes) {
    std::vector<vec3> s(mesh.p.size());  // screen x, y and view depth
    for (std::size_t i = 0; i < mesh.p.size(); ++i) {
      const vec3 d = mesh.p[i] - eye;
      const float z = glm::dot(d, fwd);
      s[i] = {0.5f * static_cast<float>(width) + focal * glm::dot(d, right) / z,
              0.5f * static_cast<float>(height) - focal * glm::dot(d, up) / z, z};
    }
    for (std::size_t ti = 0; ti < mesh.t.size(); ++ti) {
      const auto& t = mesh.t[ti];
      const vec3 a = s[t.x], b = s[t.y], c = s[t.z];
      const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
      if (std::abs(area) < 1e-9f) continue;
      const bool back = area > 0.0f;  // screen y points down: CCW in the world is area < 0
      const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
      const int x1 = std::min(width - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}))));
      const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
      const int y1 = std::min(height - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
      const vec3 alb = albedo(mesh.m[ti]);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const float px = static_cast<float>(x) + 0.5f, py = static_cast<float>(y) + 0.5f;
          const float w0 = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) / area;
          const float w1 = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) / area;
          const float w2 = 1.0f - w0 - w1;
          if (w0 < 0.0f || w1 < 0.0f || w2 < 0.0f) continue;
          const float z = w0 * a.z + w1 * b.z + w2 * c.z;
          const std::size_t pi = static_cast<std::size_t>(y * width + x);
          if (z >= depth[pi]) continue;
          depth[pi] = z;
          vec3 col;
          if (back) {
            col = {0.9f, 0.0f, 0.9f};
          } else {
            const vec3 n = glm::normalize(w0 * mesh.n[t.x] + w1 * mesh.n[t.y] + w2 * mesh.n[t.z]);
            const float diff = 0.75f * std::max(glm::dot(n, key), 0.0f) + 0.25f * std::max(glm::dot(n, fill), 0.0f);
            const vec3 h = glm::normalize(key - fwd);
            const float spec = 0.12f * std::pow(std::max(glm::dot(n, h), 0.0f), 30.0f);
            col = alb * (0.18f + diff) + vec3(spec);
          }
          for (int k = 0; k < 3; ++k) rgb[pi * 3 + static_cast<std::size_t>(k)] = col[k];
        }
    }
  }
  std::vector<unsigned char> bytes(rgb.size());
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    const float v = std::pow(std::clamp(rgb[i], 0.0f, 1.0f), 1.0f / 2.2f);
    bytes[i] = static_cast<unsigned char>(std::lround(v * 255.0f));
  }
  auto out = OIIO::ImageOutput::create(file.string());
  if (!out) throw core::IoError(fmt::format("{}: {}", file.string(), OIIO::geterror()));
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  if (!out->open(file.string(), spec) || !out->write_image(OIIO::TypeDesc::UINT8, bytes.data()) ||
      !out->close())
    throw core::IoError(fmt::format("{}: {}", file.string(), out->geterror()));
}

}  // namespace

void writePreviews(const face::Face& face, const std::filesystem::path& folder, int width,
                   float jawDeg) {
  std::filesystem::create_directories(folder);
  const float jawRad = degToRad(jawDeg);
  const vec3 pivot = 0.5f * (face.jaw.jointLeft + face.jaw.jointRight);
  std::vector<vec3> skin = face.skin.positions;
  for (std::size_t i = 0; i < skin.size(); ++i)
    if (face::moves(face::MotionTag::kJawRot, face.vertexTags[i]))
      skin[i] = rotateJaw(skin[i], pivot, jawRad * face.jawWeights[i]);
  std::vector<vec3> lower = face.lowerTeeth.positions;
  for (vec3& p : lower) p = rotateJaw(p, pivot, jawRad);
  std::vector<Mesh> meshes{withNormals(face.skin, skin), withNormals(face.upperTeeth, face.upperTeeth.positions),
                           withNormals(face.lowerTeeth, lower)};
  for (const face::Eye& e : face.eyes) {
    std::vector<vec3> p = face.eyeball.positions;
    for (vec3& v : p) v = v * (e.radiusMm / 12.0f) + e.centre;
    meshes.push_back(withNormals(face.eyeball, p));
  }
  const int height = width * 5 / 4;
  const std::string suffix = jawDeg != 0.0f ? fmt::format("_jaw{}", static_cast<int>(jawDeg)) : "";
  render(meshes, 0.0f, width, height, folder / ("front" + suffix + ".png"));
  render(meshes, 35.0f, width, height, folder / ("three_quarter" + suffix + ".png"));
  render(meshes, 90.0f, width, height, folder / ("profile" + suffix + ".png"));
}

}  // namespace faceanim::facegen
