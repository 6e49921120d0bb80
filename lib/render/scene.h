#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <glm/vec3.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "face/face.h"
#include "render/subdivision.h"
#include "render/hair.h"

namespace faceanim::render {

/// A pinhole camera. Millimetres, in the face's frame (see face/face.h).
struct Camera {
  glm::vec3 position{0.0f, -10.0f, 700.0f};
  glm::vec3 target{0.0f, -10.0f, 0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fovDeg = 30.0f;  ///< vertical field of view
};

enum class LightKind : std::uint8_t {
  kDirectional,  ///< parallel light from `direction`; `angleDeg` is its angular radius
  kPoint,        ///< a sphere of `radiusMm` at `position`; inverse-square falloff
};

/// One light. Its irradiance on a surface facing it is colour · intensity (for a point
/// light, at 1000 mm; it falls off as (1000 mm / distance)²). Soft shadows come from
/// sampling the light's extent (angleDeg or radiusMm) once per pixel sample.
struct Light {
  LightKind kind = LightKind::kDirectional;
  glm::vec3 direction{0.0f, 0.0f, 1.0f};  ///< unit, from the subject towards the light
  glm::vec3 position{0.0f, 0.0f, 1000.0f};
  glm::vec3 colour{1.0f};
  float intensity = 1.0f;
  float angleDeg = 0.0f;  ///< directional: angular radius of the source; 0 = hard shadows
  float radiusMm = 0.0f;  ///< point: radius of the spherical source; 0 = hard shadows
  bool shadows = true;    ///< trace a shadow ray per sample (costs one ray per sample)
};

/// The look of one face::Material. Linear-light values.
struct MaterialParams {
  glm::vec3 colour{0.7f};      ///< diffuse albedo
  float specular = 0.04f;      ///< reflectance at normal incidence (Schlick's F0), 0..1
  float roughness = 0.5f;      ///< 0.02 (mirror-like) .. 1 (very broad highlight)
  float wrap = 0.0f;           ///< 0..1, how far light wraps past the terminator
  glm::vec3 wrapColour{1.0f};  ///< tint of the wrapped light (a cheap subsurface look)
  /// A second, sharper specular lobe: the thin oily or wet film over skin, lips and eyes
  /// (skin's two-lobe specular, d'Eon & Luebke, GPU Gems 3 ch. 14). Its reflectance at
  /// normal incidence, 0..1; 0 = no second lobe.
  float gloss = 0.0f;
  float glossRoughness = 0.2f;  ///< 0.02..1, like roughness
  /// Skin only: the gloss on the forehead and the nose (the oily "T-zone"), blended
  /// in smoothly from `gloss` elsewhere. Negative = the same as `gloss`.
  float oilyGloss = -1.0f;
  /// Skin only: the albedo multiplier on the cheeks, the nose tip and the ears (more
  /// blood under thinner skin), blended in smoothly. 1 = no flush.
  glm::vec3 flushColour{1.0f};
};

/// Hemispherical ambient light: `sky` from above (+y), `ground` from below, blended by
/// the normal's y. Unshadowed.
struct Ambient {
  glm::vec3 sky{0.0f};
  glm::vec3 ground{0.0f};
  /// Ambient occlusion of the skin and the teeth, traced per vertex and frame within
  /// this distance (mm): it dims the ambient and the unshadowed lights (fill, rim) in
  /// the mouth, the nostrils and creases. 0 = off.
  float occlusionMm = 0.0f;
};

struct Background {
  bool transparent = false;  ///< alpha 0 where no surface is hit (needs PNG/EXR alpha)
  glm::vec3 colour{0.0f};    ///< linear RGB, used when not transparent
};

/// The [skin] table's shading keys (scenes/README.md; the model: render/skin.h).
struct SkinLook {
  /// Pre-integrated scattering and the red-shifted shadow edge; false: Green's wrap
  /// (the material's wrap and wrap_colour), as for every other material.
  bool scattering = true;
  /// Multiplies the diffusion profile's distances (1: d'Eon & Luebke's measured skin).
  float scatterScale = 1.0f;
  float pores = 1.0f;     ///< strength of pores and micro-normals, 0 = smooth
  float blotches = 1.0f;  ///< strength of the albedo's faint blotches, 0 = none
  float beard = 0.5f;     ///< the beard shadow's darkness on the jaw and upper lip, 0..1
  float lipLines = 1.0f;  ///< depth of the lips' vertical lines, 0 = smooth lips

  /// None of it: the skin shaded as every other material (Green's wrap, one colour).
  static SkinLook none() { return {false, 1.0f, 0.0f, 0.0f, 0.0f, 0.0f}; }
  /// Whether any of it applies (otherwise the skin model is skipped altogether).
  bool active() const {
    return scattering || pores > 0.0f || blotches > 0.0f || beard > 0.0f || lipLines > 0.0f;
  }
};

/// How the skin is rendered (the scene file's [skin] table).
struct SkinSettings {
  /// Loop subdivision levels of the skin mesh, 0..2 (render/subdivision.h): 0 renders
  /// the mesh's own triangles (a fast preview), each level makes 4× the triangles.
  int subdivisionLevels = 0;
  SkinLook look;
};

/// The face's fibres (hair, brows, lashes: face::Fibres): whether they are drawn and the
/// look of each kind (index face::FibreKind).
struct FibreSettings {
  bool enabled = true;  ///< false: no fibres, a fast preview (the scalp shows bare)
  std::array<FibreLook, 3> looks{};
  const FibreLook& look(face::FibreKind k) const { return looks[static_cast<std::size_t>(k)]; }
};

/// Options that the output module reads (lib/output); kept here so one file says all.
struct OutputSettings {
  int pngCompression = 1;  ///< zlib level 0..9 (1 by default; docs/performance.md, "Image writing")
};

/// Everything a scene file describes (see scenes/README.md for the file format). The
/// member initializers here and in the types above are only what scenes/portrait.toml
/// is read over; the default scene's values are that file's (defaultScene()).
struct Scene {
  std::string source;  ///< the file it was loaded from, for messages
  Camera camera;
  int width = 640;
  int height = 480;
  int spp = 4;      ///< samples per pixel
  /// Adaptive sampling: one centred sample where the image is smooth, spp elsewhere
  /// (adaptive.h); false: spp everywhere.
  bool adaptive = false;
  int threads = 0;  ///< 0 = all cores; set only from the command line (Overrides)
  std::vector<Light> lights;
  Ambient ambient;
  std::array<MaterialParams, static_cast<std::size_t>(face::Material::kCount)> materials{};
  Background background;
  SkinSettings skin;
  FibreSettings fibres;
  OutputSettings output;

  const MaterialParams& material(face::Material m) const {
    return materials[static_cast<std::size_t>(m)];
  }
};

/// The largest image side (width or height) a scene or --size may ask for, in pixels.
inline constexpr int kMaxImageSide = 16384;
/// The most samples per pixel a scene or --spp may ask for.
inline constexpr int kMaxSpp = 1024;
/// The most render threads --threads may ask for (0 is all cores).
inline constexpr int kMaxThreads = 1024;

/// The largest scene file faceanim reads: 1 MiB (the bundled scenes are 2-3 KB). A
/// larger one is a located "file is too large" error (core::readDataFile).
inline constexpr std::size_t kMaxSceneBytes = std::size_t{1} << 20;

/// core::scenesDir()/portrait.toml: the default scene's file.
std::filesystem::path defaultScenePath();

/// The default scene, read from defaultScenePath() (a frontal portrait with key, fill and
/// rim lights and a material for every face::Material) over the values a Scene starts
/// with. Every command films with it when given no scene, and every scene file is read
/// over it. Errors as loadScene.
Scene defaultScene();

/// Reads a scene file (TOML) over defaultScene(): what it leaves out keeps the default's
/// value. Every problem (syntax, unknown key, wrong type, value out of range) is
/// reported as "file:line:column: error: ..." in one core::InputError that carries all of
/// them, as is a file over kMaxSceneBytes; a file that cannot be read, or one that is
/// not a regular file (a FIFO, /dev/zero), is a core::IoError.
Scene loadScene(const std::filesystem::path& path);

/// The same from text; `sourceName` names it in messages.
Scene parseScene(std::string_view text, const std::string& sourceName);

/// The same over `base` instead of defaultScene() (which reads portrait.toml each time).
Scene parseScene(std::string_view text, const std::string& sourceName, const Scene& base);

/// Command-line settings applied over a scene after loading (--size, --spp, --threads,
/// --alpha, --preview).
struct Overrides {
  std::optional<int> width;
  std::optional<int> height;
  std::optional<int> spp;
  std::optional<int> threads;
  /// --alpha: the background is transparent (alpha = coverage) whatever the scene file
  /// says; false leaves the scene's own `background.transparent`.
  bool transparentBackground = false;
  /// --preview: fast iteration: 1 sample per pixel (unless `spp` is given), no
  /// ambient occlusion, the skin's own triangles (no subdivision) and no fibres.
  bool preview = false;
};

struct Size {
  int width = 0;
  int height = 0;
};

/// Parses "WxH" (e.g. "640x480"; 'X' also accepted), each 1..16384. Throws
/// core::InputError naming `what` (e.g. "--size") with the reason.
Size parseSize(std::string_view text, std::string_view what = "--size");

/// Applies the overrides; throws core::InputError when one is out of range
/// (spp 1..1024, threads 0..1024, size 1..16384).
void applyOverrides(Scene& scene, const Overrides& overrides);

}  // namespace faceanim::render
