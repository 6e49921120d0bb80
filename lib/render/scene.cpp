#include "render/scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>

#include <glm/geometric.hpp>

#include "core/diagnostics.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/paths.h"
#include "core/toml_reader.h"

namespace faceanim::render {

namespace {

void readCamera(core::TomlTable& r, Camera& cam) {
  r.read("position", cam.position, {-1e6, 1e6});
  r.read("target", cam.target, {-1e6, 1e6});
  r.read("up", cam.up, {-1e6, 1e6});
  r.read("fov_deg", cam.fovDeg, {1.0, 179.0});
  r.finish();
  const glm::vec3 forward = cam.target - cam.position;
  if (glm::length(forward) < 1e-3f) {
    r.error("[camera] position and target must differ");
  } else if (glm::length(glm::cross(forward, cam.up)) < 1e-6f * glm::length(forward)) {
    r.error("[camera] up must not be parallel to the viewing direction (or zero)");
  }
}

void readMaterial(core::TomlTable& r, bool skin, MaterialParams& m) {
  r.read("colour", m.colour, {0.0, 1.0});
  r.read("specular", m.specular, {0.0, 1.0});
  r.read("roughness", m.roughness, {0.02, 1.0});
  r.read("wrap", m.wrap, {0.0, 1.0});
  r.read("wrap_colour", m.wrapColour, {0.0, 1.0});
  r.read("gloss", m.gloss, {0.0, 1.0});
  r.read("gloss_roughness", m.glossRoughness, {0.02, 1.0});
  // The face regions these two follow exist only on the skin.
  for (const char* key : {"oily_gloss", "flush_colour"}) {
    if (const toml::node* n = skin ? nullptr : r.node(key)) {
      r.error(*n, fmt::format("{} {} is only for [materials.skin]", r.where(), key));
    }
  }
  if (skin) {
    r.read("oily_gloss", m.oilyGloss, {0.0, 1.0});
    r.read("flush_colour", m.flushColour, {0.0, 2.0});
  }
  r.finish();
}

void readLight(core::TomlTable& r, Light& light) {
  r.choice("kind", light.kind, {{"directional", LightKind::kDirectional}, {"point", LightKind::kPoint}});
  const std::string where = r.where();
  if (light.kind == LightKind::kDirectional) {
    glm::vec3 direction(0.0f);
    if (r.peek("direction") == nullptr) {
      r.error(fmt::format("{} a directional light needs a direction", where));
    } else if (r.read("direction", direction, {-1e6, 1e6})) {
      if (glm::length(direction) < 1e-6f) {
        r.error(*r.peek("direction"), fmt::format("{} direction must not be zero", where));
      } else {
        light.direction = glm::normalize(direction);
      }
    }
    if (const toml::node* n = r.node("position")) {
      r.error(*n, fmt::format("{} a directional light has no position (use direction)", where));
    }
  } else {
    if (r.peek("position") == nullptr) {
      r.error(fmt::format("{} a point light needs a position", where));
    } else {
      r.read("position", light.position, {-1e6, 1e6});
    }
    if (const toml::node* n = r.node("direction")) {
      r.error(*n, fmt::format("{} a point light has no direction (use position)", where));
    }
  }
  r.read("colour", light.colour, {0.0, 1e3});
  r.read("intensity", light.intensity, {0.0, 1e6});
  if (r.read("angle_deg", light.angleDeg, {0.0, 45.0}) && light.kind == LightKind::kPoint) {
    r.error(*r.peek("angle_deg"), fmt::format("{} angle_deg is for directional lights (use radius_mm)", where));
  }
  if (r.read("radius_mm", light.radiusMm, {0.0, 1e5}) && light.kind == LightKind::kDirectional) {
    r.error(*r.peek("radius_mm"), fmt::format("{} radius_mm is for point lights (use angle_deg)", where));
  }
  r.read("shadows", light.shadows);
  r.finish();
}

void checkInt(const char* what, int value, int lo, int hi) {
  if (value < lo || value > hi) {
    throw core::InputError(fmt::format("{}: error: {} is out of range ({} to {})", what, value, lo, hi));
  }
}

/// Reads a scene's text over `scene`: what the text leaves out keeps its value there.
Scene parseSceneOver(Scene scene, std::string_view text, const std::string& sourceName) {
  core::Diagnostics diagnostics;
  core::TomlDocument doc(text, sourceName, diagnostics);
  if (!doc.ok()) throw core::InputError(std::move(diagnostics));

  scene.source = sourceName;
  core::TomlTable r = doc.root();

  if (auto t = r.table("camera")) readCamera(*t, scene.camera);

  if (auto t = r.table("image")) {
    t->read("width", scene.width, {1, kMaxImageSide});
    t->read("height", scene.height, {1, kMaxImageSide});
    t->read("samples", scene.spp, {1, kMaxSpp});
    t->read("adaptive", scene.adaptive);
    t->finish();
  }

  if (auto t = r.table("background")) {
    t->read("colour", scene.background.colour, {0.0, 1e3});
    t->read("transparent", scene.background.transparent);
    t->finish();
  }

  if (auto t = r.table("ambient")) {
    t->read("sky", scene.ambient.sky, {0.0, 1e3});
    t->read("ground", scene.ambient.ground, {0.0, 1e3});
    t->read("occlusion_mm", scene.ambient.occlusionMm, {0.0, 200.0});
    t->finish();
  }

  if (auto lights = r.tables("light")) {
    scene.lights.clear();
    for (core::TomlTable& t : *lights) {
      Light light;
      readLight(t, light);
      scene.lights.push_back(light);
    }
  }

  if (auto t = r.table("materials")) {
    std::vector<std::string> names;
    for (int i = 0; i < static_cast<int>(face::Material::kCount); ++i) {
      names.emplace_back(face::materialName(static_cast<face::Material>(i)));
    }
    for (const core::TomlEntry& e : t->entries()) {
      const face::Material m = face::materialFromName(std::string(e.name()));
      if (m == face::Material::kCount) {
        doc.unknownName(e.key->source(), "material", e.name(), t->where(), names);
      } else if (auto mt = t->table(e)) {
        readMaterial(*mt, m == face::Material::kSkin, scene.materials[static_cast<std::size_t>(m)]);
      }
    }
    t->finish();
  }

  if (auto t = r.table("fibres")) {
    FibreSettings& f = scene.fibres;
    t->read("enabled", f.enabled);
    // `specular` and `shift_deg` set every kind; HAIR_specular etc. then one kind's own.
    float specular = 0.0f, shift = 0.0f;
    const bool anySpecular = t->read("specular", specular, {0.0, 1.0});
    const bool anyShift = t->read("shift_deg", shift, {0.0, 20.0});
    for (std::size_t k = 0; k < f.looks.size(); ++k) {
      FibreLook& l = f.looks[k];
      const std::string kind(face::fibreKindName(static_cast<face::FibreKind>(k)));
      if (anySpecular) l.specular = specular;
      if (anyShift) l.shiftDeg = shift;
      t->read(kind + "_colour", l.colour, {0.0, 1.0});
      t->read(kind + "_specular", l.specular, {0.0, 1.0});
    }
    t->finish();
  }

  if (auto t = r.table("skin")) {
    t->read("subdivision", scene.skin.subdivisionLevels, {0, kMaxSubdivisionLevels});
    SkinLook& look = scene.skin.look;
    t->read("scattering", look.scattering);
    t->read("scatter_scale", look.scatterScale, {0.25, 8.0});
    t->read("pores", look.pores, {0.0, 2.0});
    t->read("blotches", look.blotches, {0.0, 2.0});
    t->read("beard", look.beard, {0.0, 1.0});
    t->read("lip_lines", look.lipLines, {0.0, 2.0});
    t->finish();
  }

  if (auto t = r.table("output")) {
    t->read("png_compression", scene.output.pngCompression, {0, 9});
    t->finish();
  }

  r.finish();
  if (diagnostics.hasErrors()) throw core::InputError(std::move(diagnostics));
  return scene;
}

}  // namespace

std::filesystem::path defaultScenePath() { return core::scenesDir() / "portrait.toml"; }

Scene defaultScene() {
  const std::filesystem::path path = defaultScenePath();
  return parseSceneOver(Scene{}, core::readDataFile(path, kMaxSceneBytes, "a scene file"), path.string());
}

Scene parseScene(std::string_view text, const std::string& sourceName) {
  return parseSceneOver(defaultScene(), text, sourceName);
}

Scene parseScene(std::string_view text, const std::string& sourceName, const Scene& base) {
  return parseSceneOver(base, text, sourceName);
}

Scene loadScene(const std::filesystem::path& path) {
  const std::string text = core::readDataFile(path, kMaxSceneBytes, "a scene file");
  return parseScene(text, path.string());
}

Size parseSize(std::string_view text, std::string_view what) {
  const std::size_t x = text.find_first_of("xX");
  auto parsePart = [&](std::string_view part, const char* name) {
    int v = 0;
    const char* end = part.data() + part.size();
    auto [ptr, ec] = std::from_chars(part.data(), end, v);
    if (part.empty() || ec != std::errc() || ptr != end) {
      throw core::InputError(fmt::format(
          "{} \"{}\": error: the {} is not a whole number (expected WIDTHxHEIGHT, e.g. 640x480)", what,
          text, name));
    }
    if (v < 1 || v > kMaxImageSide) {
      throw core::InputError(fmt::format("{} \"{}\": error: the {} {} is out of range (1 to {})", what,
                                         text, name, v, kMaxImageSide));
    }
    return v;
  };
  if (x == std::string_view::npos) {
    throw core::InputError(
        fmt::format("{} \"{}\": error: expected WIDTHxHEIGHT, e.g. 640x480", what, text));
  }
  return {parsePart(text.substr(0, x), "width"), parsePart(text.substr(x + 1), "height")};
}

void applyOverrides(Scene& scene, const Overrides& o) {
  if (o.width) {
    checkInt("image width", *o.width, 1, kMaxImageSide);
    scene.width = *o.width;
  }
  if (o.height) {
    checkInt("image height", *o.height, 1, kMaxImageSide);
    scene.height = *o.height;
  }
  if (o.spp) {
    checkInt("--spp", *o.spp, 1, kMaxSpp);
    scene.spp = *o.spp;
  }
  if (o.threads) {
    checkInt("--threads", *o.threads, 0, kMaxThreads);
    scene.threads = *o.threads;
  }
  if (o.transparentBackground) scene.background.transparent = true;
  if (o.preview) {
    if (!o.spp) scene.spp = 1;
    scene.ambient.occlusionMm = 0.0f;
    scene.skin.subdivisionLevels = 0;
    scene.fibres.enabled = false;
    // The skin's fine detail is finer than a preview's pixels.
    scene.skin.look.pores = 0.0f;
    scene.skin.look.lipLines = 0.0f;
  }
}

}  // namespace faceanim::render
