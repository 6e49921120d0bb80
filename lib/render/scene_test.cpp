#include "render/scene.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/paths.h"

namespace faceanim::render {
namespace {

std::string firstError(const std::string& text) {
  try {
    parseScene(text, "s.toml");
  } catch (const core::InputError& e) {
    if (!e.diagnostics().all().empty()) {
      const core::Diagnostic& d = e.diagnostics().all().front();
      return d.loc.str() + ": " + d.message;
    }
    return e.what();
  }
  return "no error";
}

TEST(Scene, ParsesOverAGivenBase) {
  Scene base = defaultScene();
  base.spp = 7;
  base.width = 321;
  const Scene s = parseScene("[image]\nheight = 200\n", "s.toml", base);
  EXPECT_EQ(s.spp, 7);
  EXPECT_EQ(s.width, 321);
  EXPECT_EQ(s.height, 200);
  EXPECT_EQ(s.lights.size(), base.lights.size());
}

TEST(Scene, ParsesAFullFile) {
  const Scene s = parseScene(R"(
[camera]
position = [0, 10, 500]
target = [0, 0, 0]
fov_deg = 25.5

[image]
width = 320
height = 200
samples = 9

[background]
transparent = true

[[light]]
kind = "directional"
direction = [0, 0, 2]
intensity = 1.5
angle_deg = 3

[[light]]
kind = "point"
position = [100, 0, 100]
radius_mm = 20
shadows = false

[materials.lips]
colour = [0.5, 0.1, 0.1]
roughness = 0.3

[output]
png_compression = 6
)", "s.toml");
  EXPECT_FLOAT_EQ(s.camera.position.y, 10.0f);
  EXPECT_FLOAT_EQ(s.camera.fovDeg, 25.5f);
  EXPECT_EQ(s.width, 320);
  EXPECT_EQ(s.height, 200);
  EXPECT_EQ(s.spp, 9);
  EXPECT_TRUE(s.background.transparent);
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_FLOAT_EQ(s.lights[0].direction.z, 1.0f);
  EXPECT_EQ(s.lights[1].kind, LightKind::kPoint);
  EXPECT_FALSE(s.lights[1].shadows);
  EXPECT_FLOAT_EQ(s.material(face::Material::kLips).roughness, 0.3f);
  // Unset keys keep the defaults.
  EXPECT_FLOAT_EQ(s.material(face::Material::kLips).specular,
                  defaultScene().material(face::Material::kLips).specular);
  EXPECT_EQ(s.output.pngCompression, 6);
}

struct ErrorCase {
  const char* text;
  const char* message;
};

class SceneErrors : public testing::TestWithParam<ErrorCase> {};

TEST_P(SceneErrors, ExactMessage) { EXPECT_EQ(firstError(GetParam().text), GetParam().message); }

INSTANTIATE_TEST_SUITE_P(
    Table, SceneErrors,
    testing::Values(
        ErrorCase{"[camera]\nfov = 30\n",
                  "s.toml:2:1: unknown key \"fov\" in [camera] (did you mean \"fov_deg\"?)"},
        ErrorCase{"[camera]\nfov_deg = \"wide\"\n",
                  "s.toml:2:11: [camera] fov_deg must be a number, not a string"},
        ErrorCase{"[camera]\nfov_deg = 200\n",
                  "s.toml:2:11: [camera] fov_deg = 200 is out of range (1 to 179)"},
        ErrorCase{"[image]\nwidth = 0\n",
                  "s.toml:2:9: [image] width = 0 is out of range (1 to 16384)"},
        ErrorCase{"[image]\nwidth = 64.5\n",
                  "s.toml:2:9: [image] width must be an integer, not a floating-point number"},
        ErrorCase{"[camera]\nposition = [1, 2]\n",
                  "s.toml:2:12: [camera] position must be an array of 3 numbers, not 2 elements"},
        ErrorCase{"[materials.lip]\ncolour = [1, 0, 0]\n",
                  "s.toml:1:12: unknown material \"lip\" in [materials] (did you mean \"lips\"?)"},
        ErrorCase{
            "[materials.skin]\ncolor = [1, 0, 0]\n",
            "s.toml:2:1: unknown key \"color\" in [materials.skin] (did you mean \"colour\"?)"},
        ErrorCase{"[materials.skin]\ncolour = [1, 2, 0]\n",
                  "s.toml:2:14: [materials.skin] colour[1] = 2 is out of range (0 to 1)"},
        ErrorCase{"[materials.lips]\noily_gloss = 0.1\n",
                  "s.toml:2:14: [materials.lips] oily_gloss is only for [materials.skin]"},
        ErrorCase{"[materials.teeth]\nflush_colour = [1, 1, 1]\n",
                  "s.toml:2:16: [materials.teeth] flush_colour is only for [materials.skin]"},
        ErrorCase{"[materials.skin]\ngloss_roughness = 0\n",
                  "s.toml:2:19: [materials.skin] gloss_roughness = 0 is out of range (0.02 to 1)"},
        ErrorCase{"[materials.skin]\nglos = 0.1\n",
                  "s.toml:2:1: unknown key \"glos\" in [materials.skin] (did you mean \"gloss\"?)"},
        ErrorCase{"[ambient]\nocclusion_mm = -1\n",
                  "s.toml:2:16: [ambient] occlusion_mm = -1 is out of range (0 to 200)"},
        ErrorCase{
            "[[light]]\nkind = \"spot\"\ndirection = [0, 0, 1]\n",
            "s.toml:2:8: [light #1] kind = \"spot\" is not one of \"directional\", \"point\""},
        ErrorCase{"[[light]]\nkind = \"point\"\n",
                  "s.toml:1:1: [light #1] a point light needs a position"},
        ErrorCase{"[output]\npng_compression = 12\n",
                  "s.toml:2:19: [output] png_compression = 12 is out of range (0 to 9)"},
        ErrorCase{"[skin]\nsubdivision = 3\n",
                  "s.toml:2:15: [skin] subdivision = 3 is out of range (0 to 2)"},
        ErrorCase{
            "[skin]\nsubdivision = 1.5\n",
            "s.toml:2:15: [skin] subdivision must be an integer, not a floating-point number"},
        ErrorCase{
            "[skin]\nsubdivisions = 1\n",
            "s.toml:2:1: unknown key \"subdivisions\" in [skin] (did you mean \"subdivision\"?)"},
        ErrorCase{"samples = 4\n",
                  "s.toml:1:1: unknown key \"samples\"; expected one of: camera, image, "
                  "background, ambient, light, materials, fibres, skin, output"},
        ErrorCase{"[camera\n",
                  "s.toml:1:8: invalid TOML in table header: expected ']', saw '\\n'"}));

TEST(Scene, ReadsTheSkinLookKeys) {
  const Scene s = parseScene(
      "[ambient]\nocclusion_mm = 30\n"
      "[materials.skin]\ngloss = 0.01\ngloss_roughness = 0.3\noily_gloss = 0.05\n"
      "flush_colour = [1.1, 0.9, 0.8]\n"
      "[materials.sclera]\ngloss = 0.03\ngloss_roughness = 0.05\n",
      "s.toml");
  EXPECT_FLOAT_EQ(s.ambient.occlusionMm, 30.0f);
  const MaterialParams& skin = s.material(face::Material::kSkin);
  EXPECT_FLOAT_EQ(skin.gloss, 0.01f);
  EXPECT_FLOAT_EQ(skin.glossRoughness, 0.3f);
  EXPECT_FLOAT_EQ(skin.oilyGloss, 0.05f);
  EXPECT_FLOAT_EQ(skin.flushColour.x, 1.1f);
  EXPECT_FLOAT_EQ(skin.flushColour.z, 0.8f);
  EXPECT_FLOAT_EQ(s.material(face::Material::kSclera).glossRoughness, 0.05f);
  // What a file leaves out keeps the default: the bundled portrait's lips are glossy.
  EXPECT_GT(s.material(face::Material::kLips).gloss, 0.0f);
}

TEST(Scene, BundledScenesLoad) {
  for (const char* name : {"portrait.toml", "three_quarter.toml", "mouth.toml"}) {
    const Scene s = loadScene(core::scenesDir() / name);
    EXPECT_EQ(s.lights.size(), 3U) << name;
    EXPECT_GT(s.material(face::Material::kSkin).oilyGloss, s.material(face::Material::kSkin).gloss) << name;
  }
}

TEST(Scene, TheDefaultIsThePortraitFile) {
  const Scene d = defaultScene();
  const Scene p = loadScene(core::scenesDir() / "portrait.toml");
  EXPECT_EQ(d.source, defaultScenePath().string());
  EXPECT_EQ(d.camera.position, p.camera.position);
  EXPECT_EQ(d.camera.target, p.camera.target);
  EXPECT_EQ(d.camera.fovDeg, p.camera.fovDeg);
  EXPECT_EQ(d.width, p.width);
  EXPECT_EQ(d.spp, p.spp);
  ASSERT_EQ(d.lights.size(), p.lights.size());
  for (size_t i = 0; i < d.lights.size(); ++i) {
    EXPECT_EQ(d.lights[i].direction, p.lights[i].direction);
    EXPECT_EQ(d.lights[i].intensity, p.lights[i].intensity);
  }
  EXPECT_EQ(d.ambient.sky, p.ambient.sky);
  EXPECT_EQ(d.background.colour, p.background.colour);
  for (std::size_t m = 0; m < d.materials.size(); ++m) {
    EXPECT_EQ(d.materials[m].colour, p.materials[m].colour) << m;
    EXPECT_EQ(d.materials[m].roughness, p.materials[m].roughness) << m;
    EXPECT_EQ(d.materials[m].gloss, p.materials[m].gloss) << m;
    // The file sets every material: none keeps the grey a MaterialParams starts with.
    EXPECT_NE(d.materials[m].colour, MaterialParams{}.colour) << m;
  }
  EXPECT_NE(d.camera.position, Camera{}.position);
}

TEST(Scene, ReportsEveryError) {
  try {
    parseScene("[camera]\nfov = 1\n[image]\nwidht = 3\n", "s.toml");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.diagnostics().errorCount(), 2);
  }
}

TEST(Scene, MissingFileIsIoError) {
  EXPECT_THROW(loadScene("/nonexistent/scene.toml"), core::IoError);
}

TEST(Scene, ADeviceIsRefusedAndAHugeFileIsALocatedError) {
  EXPECT_THROW(loadScene("/dev/zero"), core::IoError);  // was std::bad_alloc
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("faceanim_scene_test_" + std::to_string(::getpid()) + "_big.toml");
  std::ofstream(p, std::ios::binary) << std::string(kMaxSceneBytes + 1, '#');
  try {
    loadScene(p);
    ADD_FAILURE();
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(p.string() + ":1:1: error: file is too large: ", 0), 0u) << e.what();
  }
  std::filesystem::remove(p);
}

TEST(ParseSize, GoodAndBad) {
  const Size s = parseSize("640x480");
  EXPECT_EQ(s.width, 640);
  EXPECT_EQ(s.height, 480);
  EXPECT_EQ(parseSize("8X6").height, 6);
  EXPECT_THROW(parseSize("640"), core::InputError);
  EXPECT_THROW(parseSize("640x"), core::InputError);
  EXPECT_THROW(parseSize("0x480"), core::InputError);
  EXPECT_THROW(parseSize("64ax48"), core::InputError);
  try {
    parseSize("640*480");
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), "--size \"640*480\": error: expected WIDTHxHEIGHT, e.g. 640x480");
  }
}

TEST(Overrides, Apply) {
  Scene s = defaultScene();
  Overrides o;
  o.width = 100;
  o.height = 50;
  o.spp = 16;
  o.threads = 1;
  applyOverrides(s, o);
  EXPECT_EQ(s.width, 100);
  EXPECT_EQ(s.height, 50);
  EXPECT_EQ(s.spp, 16);
  EXPECT_EQ(s.threads, 1);
  o.spp = 0;
  EXPECT_THROW(applyOverrides(s, o), core::InputError);
}

TEST(Overrides, AlphaMakesTheBackgroundTransparent) {
  Scene s = defaultScene();
  ASSERT_FALSE(s.background.transparent);  // scenes/portrait.toml
  applyOverrides(s, Overrides{});
  EXPECT_FALSE(s.background.transparent);  // without --alpha the scene decides
  Overrides o;
  o.transparentBackground = true;
  applyOverrides(s, o);
  EXPECT_TRUE(s.background.transparent);
  Scene t = defaultScene();
  t.background.transparent = true;  // a transparent scene stays so without --alpha
  applyOverrides(t, Overrides{});
  EXPECT_TRUE(t.background.transparent);
}

TEST(Overrides, PreviewIsOneSampleWithoutOcclusion) {
  Scene s = defaultScene();
  ASSERT_GT(s.spp, 1);  // scenes/portrait.toml: 4 spp, occlusion on
  ASSERT_GT(s.ambient.occlusionMm, 0.0f);
  ASSERT_GT(s.skin.subdivisionLevels, 0);
  ASSERT_TRUE(s.fibres.enabled);
  const Scene before = s;
  Overrides o;
  o.preview = true;
  applyOverrides(s, o);
  EXPECT_EQ(s.spp, 1);
  EXPECT_EQ(s.ambient.occlusionMm, 0.0f);
  EXPECT_EQ(s.skin.subdivisionLevels, 0);
  EXPECT_FALSE(s.fibres.enabled);
  EXPECT_EQ(s.width, before.width);  // nothing else changes
  EXPECT_EQ(s.lights.size(), before.lights.size());
  Scene t = defaultScene();
  o.spp = 8;  // an explicit --spp wins over the preview's 1
  applyOverrides(t, o);
  EXPECT_EQ(t.spp, 8);
  EXPECT_EQ(t.ambient.occlusionMm, 0.0f);
}

}  // namespace
}  // namespace faceanim::render
