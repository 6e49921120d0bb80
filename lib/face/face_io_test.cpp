#include "face/face_io.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "face/skin_zones.h"

namespace faceanim::face {
namespace {

// A tiny but complete face: a midline triangle pair as skin, one triangle per other object.
constexpr std::string_view kObj = R"(o skin
v -1 0 0
v 1 0 0
v 0 1 0
v 0 -1 0
usemtl skin
f 1 2 3
f 2 1 4
o upper_teeth
v 0 0 0
v 1 0 0
v 0 1 0
usemtl teeth
f 5 6 7
o lower_teeth
v 0 0 0
v 1 0 0
v 0 1 0
usemtl teeth
f 8 9 10
o eyeball
v 0 0 0
v 1 0 0
v 0 1 0
usemtl sclera
f 11 12 13
)";

constexpr std::string_view kMuscleL = R"(
[[muscles]]
name = "zygomatic_major_l"
v1 = [50.0, -20.0, -20.0]
v2 = [28.0, -66.0, 10.0]
zone_deg = 30.0
fall_start_mm = 50.0
fall_finish_mm = 80.0
spring_k_mm = 10.0
clamp = [0.0, 1.0]
tag = "BOTH"
mirror = "zygomatic_major_r"
)";

constexpr std::string_view kMuscleR = R"(
[[muscles]]
name = "zygomatic_major_r"
v1 = [-50.0, -20.0, -20.0]
v2 = [-28.0, -66.0, 10.0]
zone_deg = 30.0
fall_start_mm = 50.0
fall_finish_mm = 80.0
spring_k_mm = 10.0
clamp = [0.0, 1.0]
tag = "BOTH"
mirror = "zygomatic_major_l"
)";

std::string rig(std::string_view skinBody = {}) {
  std::string s = R"(format = "faceanim-face 1"
name = "tiny"
geometry = "face.obj"

[jaw]
joint_right = [-50.0, -35.0, -75.0]
joint_left = [50.0, -35.0, -75.0]
max_open_deg = 30.0

[eyes.right]
centre = [-31.5, 0.0, 0.0]
radius_mm = 12.0

[eyes.left]
centre = [31.5, 0.0, 0.0]
radius_mm = 12.0

[skin]
)";
  if (skinBody.empty()) {
    s += R"(vertex_count = 4
tags = ["UPPER", "UPPER", "UPPER", "LOWER"]
regions = ["upper", "upper", "upper", "lower"]
jaw_weights = [0.0, 0.0, 0.0, 1.0]
mirror = [1, 0, 2, 3]
)";
  } else {
    s += skinBody;
  }
  s += kMuscleL;
  s += kMuscleR;
  return s;
}

std::string replaced(std::string s, std::string_view from, std::string_view to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

/// Every error message of parsing, one a line, or "" when it parses.
std::string firstError(const std::string& rigText, std::string_view objText = kObj) {
  try {
    parseFace(rigText, "rig.toml", objText, "face.obj");
  } catch (const core::InputError& e) {
    std::string all;
    for (const core::Diagnostic& d : e.diagnostics().all())
      all += d.loc.str() + ": error: " + d.message + "\n";
    return all.empty() ? e.what() : all;
  }
  return "";
}

TEST(FaceIo, ParsesAValidFace) {
  const Face f = parseFace(rig(), "rig.toml", kObj, "face.obj");
  EXPECT_EQ(f.name, "tiny");
  ASSERT_EQ(f.skin.positions.size(), 4u);
  EXPECT_EQ(f.skin.triangles.size(), 2u);
  EXPECT_EQ(f.upperTeeth.triangles[0], glm::uvec3(0, 1, 2));  // indices local to the object
  EXPECT_EQ(f.vertexTags[3], VertexTag::kLower);
  EXPECT_EQ(f.regions[3], Region::kLower);
  EXPECT_EQ(f.jawWeights[3], 1.0f);
  EXPECT_EQ(f.mirrorOf[0], 1u);
  ASSERT_EQ(f.muscles.size(), 2u);
  EXPECT_EQ(f.muscles[0].mirror, 1);
  EXPECT_EQ(f.muscles[1].mirror, 0);
  EXPECT_EQ(f.muscles[0].tag, MotionTag::kBoth);
  EXPECT_FLOAT_EQ(f.muscles[0].fallFinish, 80.0f);
  EXPECT_EQ(f.jaw.jointLeft, glm::vec3(50.0f, -35.0f, -75.0f));
  EXPECT_EQ(f.eyes[1].centre.x, 31.5f);
}

struct Broken {
  const char* what;
  std::string rig;
  std::string obj;
  const char* expected;  // a substring of the first error, with its position
};

TEST(FaceIo, ReportsEveryKindOfBrokenRigWithItsPosition) {
  const std::string good = rig();
  const std::string obj(kObj);
  const std::vector<Broken> cases = {
      {"unknown top-level key", good + "colour = 3\n", obj, "rig.toml:"},
      {"unknown key in a muscle", replaced(good, "tag = \"BOTH\"\nmirror = \"zygomatic_major_r\"",
                                           "tag = \"BOTH\"\nmirror = \"zygomatic_major_r\"\nstrength = 2"),
       obj, "unknown key \"strength\" in [muscles #1]"},
      {"misspelt key", replaced(good, "max_open_deg", "max_open_degs"), obj,
       "rig.toml:8:1: error: unknown key \"max_open_degs\" in [jaw] (did you mean \"max_open_deg\"?)"},
      {"wrong type", replaced(good, "radius_mm = 12.0\n\n[eyes.left]", "radius_mm = \"big\"\n\n[eyes.left]"),
       obj, "rig.toml:12:13: error: [eyes.right] radius_mm must be a number, not a string"},
      {"NaN", replaced(good, "zone_deg = 30.0", "zone_deg = nan"), obj, "[muscles #1] zone_deg must be a finite number, not nan"},
      {"infinity", replaced(good, "spring_k_mm = 10.0", "spring_k_mm = inf"), obj, "spring_k_mm must be a finite number, not inf"},
      {"V1 = V2", replaced(good, "v2 = [28.0, -66.0, 10.0]", "v2 = [50.0, -20.0, -20.0]"), obj,
       "V1 and V2 are the same point"},
      {"Rf <= Rs", replaced(good, "fall_start_mm = 50.0", "fall_start_mm = 90.0"), obj,
       "must be greater than fall start"},
      {"clamp min > max", replaced(good, "clamp = [0.0, 1.0]", "clamp = [1.0, 0.5]"), obj,
       "clamp min 1 is greater than max 0.5"},
      {"unknown muscle tag", replaced(good, "tag = \"BOTH\"", "tag = \"SIDEWAYS\""), obj,
       "[muscles #1] tag = \"SIDEWAYS\" is not one of \"UPPER\", \"LOWER\", \"BOTH\""},
      {"unknown vertex tag", replaced(good, "[\"UPPER\", \"UPPER\", \"UPPER\", \"LOWER\"]",
                                      "[\"UPPER\", \"UPER\", \"UPPER\", \"LOWER\"]"),
       obj, "rig.toml:20:18: error: [skin] tags[1] = \"UPER\" is not one of \"UPPER\", \"LOWER\", \"BOTH\", "
       "\"NONE\", \"JAWROT\" (did you mean \"UPPER\"?)"},
      {"unknown region", replaced(good, "\"upper\", \"upper\", \"upper\", \"lower\"",
                                  "\"upper\", \"upper\", \"middle\", \"lower\""),
       obj, "[skin] regions[2] = \"middle\" is not one of \"upper\", \"intermediate\", \"lower\""},
      {"index out of range", replaced(good, "mirror = [1, 0, 2, 3]", "mirror = [1, 0, 2, 7]"), obj,
       "rig.toml:23:20: error: [skin] mirror[3] = 7 is out of range (0 to 3)"},
      {"per-vertex list too short", replaced(good, "jaw_weights = [0.0, 0.0, 0.0, 1.0]", "jaw_weights = [0.0, 0.0, 0.0]"),
       obj, "[skin] jaw_weights must be an array of 4 numbers (one per skin vertex), not 3 elements"},
      {"vertex count", replaced(good, "vertex_count = 4", "vertex_count = 5"), obj,
       "[skin] vertex_count = 5 but the geometry's skin object has 4 vertices"},
      {"jaw weight out of range", replaced(good, "[0.0, 0.0, 0.0, 1.0]", "[0.0, 0.0, 0.0, 1.5]"), obj,
       "[skin] jaw_weights[3] = 1.5 is out of range (0 to 1)"},
      {"jaw weight on an UPPER vertex", replaced(good, "[0.0, 0.0, 0.0, 1.0]", "[0.0, 0.0, 0.5, 1.0]"),
       obj, "tag UPPER is not moved by the jaw"},
      {"mirror pair not mirror images", good, replaced(obj, "v 1 0 0\nv 0 1 0\nv 0 -1 0", "v 1.5 0 0\nv 0 1 0\nv 0 -1 0"),
       "are not mirror images in x = 0"},
      {"mirror pair not pointing back", replaced(good, "mirror = [1, 0, 2, 3]", "mirror = [1, 1, 2, 3]"), obj,
       "pairs must point at each other"},
      {"asymmetric muscle pair", replaced(good, "v1 = [-50.0, -20.0, -20.0]", "v1 = [-51.0, -20.0, -20.0]"),
       obj, "are not mirror images"},
      {"unknown mirror muscle", replaced(good, "mirror = \"zygomatic_major_l\"", "mirror = \"zygomatic_minor_l\""),
       obj, "mirror \"zygomatic_minor_l\" is not a muscle"},
      {"midline muscle off the midline", replaced(good, "mirror = \"zygomatic_major_l\"", "mirror = \"none\""),
       obj, "has no mirror partner but is not on the midline"},
      {"missing key", replaced(good, "spring_k_mm = 10.0\n", ""), obj, "missing key \"spring_k_mm\" in [muscles #1]"},
      {"eyes not symmetric", replaced(good, "centre = [31.5, 0.0, 0.0]", "centre = [30.0, 0.0, 0.0]"), obj,
       "the eyes are not mirror images"},
      {"TOML syntax", replaced(good, "name = \"tiny\"", "name = \"tiny"), obj, "rig.toml:2:"},
      {"wrong format", replaced(good, "faceanim-face 1", "faceanim-face 9"), obj, "unsupported format"},
      // OBJ problems carry the OBJ's line and column.
      {"OBJ bad number", good, replaced(obj, "v 0 1 0\nv 0 -1 0", "v 0 1 0\nv 0 -x 0"),
       "face.obj:5:5: error: '-x' is not a number"},
      {"OBJ index out of range", good, replaced(obj, "f 2 1 4", "f 2 1 40"),
       "face.obj:8:7: error: vertex 40 out of range"},
      {"OBJ unknown material", good, replaced(obj, "usemtl skin", "usemtl chrome"),
       "face.obj:6:8: error: unknown material 'chrome'"},
      {"OBJ face before usemtl", good, replaced(obj, "usemtl skin\n", ""), "before any 'usemtl'"},
      {"OBJ other object's vertex", good, replaced(obj, "f 8 9 10", "f 1 9 10"),
       "belongs to an earlier object"},
      {"OBJ unknown statement", good, replaced(obj, "o eyeball", "curv 1\no eyeball"),
       "unknown OBJ statement 'curv'"},
      {"OBJ NaN coordinate", good, replaced(obj, "v 0 -1 0", "v 0 nan 0"), "is not finite"},
      {"OBJ missing object", good, replaced(obj, "o eyeball", "o eyeballs"), "unknown object 'eyeballs'"},
      {"OBJ repeated vertex", good, replaced(obj, "f 2 1 4", "f 2 1 2"), "appears twice in one face"},
  };
  for (const Broken& c : cases) {
    const std::string err = firstError(c.rig, c.obj);
    EXPECT_NE(err.find(c.expected), std::string::npos)
        << c.what << ": expected \"" << c.expected << "\" in \"" << err << "\"";
  }
}

TEST(FaceIo, CollectsAllErrorsOfAFile) {
  std::string r = replaced(rig(), "zone_deg = 30.0", "zone_deg = 300.0");
  r = replaced(r, "clamp = [0.0, 1.0]", "clamp = [2.0, 1.0]");
  try {
    parseFace(r, "rig.toml", kObj, "face.obj");
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_GE(e.diagnostics().errorCount(), 2);
  }
}

TEST(FaceIo, WriteThenLoadRoundTripsExactly) {
  const Face f = parseFace(rig(), "rig.toml", kObj, "face.obj");
  const auto dir = std::filesystem::temp_directory_path() /
                   ("faceanim_face_io_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  writeFace(f, dir);
  const Face g = loadFace(dir);
  EXPECT_EQ(g.skin.positions, f.skin.positions);
  EXPECT_EQ(g.skin.triangles, f.skin.triangles);
  EXPECT_EQ(g.skin.materials, f.skin.materials);
  EXPECT_EQ(g.vertexTags, f.vertexTags);
  EXPECT_EQ(g.jawWeights, f.jawWeights);
  EXPECT_EQ(g.mirrorOf, f.mirrorOf);
  ASSERT_EQ(g.muscles.size(), f.muscles.size());
  EXPECT_EQ(g.muscles[1].v2, f.muscles[1].v2);
  std::filesystem::remove_all(dir);
}

TEST(FaceIo, SkinZonesAreReadOrEstimatedFromTheEyes) {
  const std::string zones = "zones = [[0, 0], [0.25, 1], [1, 0.5], [0, 0.125]]\n";
  const std::string withZones = replaced(rig(), "mirror = [1, 0, 2, 3]\n", "mirror = [1, 0, 2, 3]\n" + zones);
  const Face f = parseFace(withZones, "rig.toml", kObj, "face.obj");
  ASSERT_EQ(f.skinZones.size(), 4u);
  EXPECT_EQ(f.skinZones[1].oil, 0.25f);
  EXPECT_EQ(f.skinZones[1].flush, 1.0f);
  EXPECT_EQ(f.skinZones[3].flush, 0.125f);
  // Without the key: the landmarks' estimate, one per vertex.
  const Face g = parseFace(rig(), "rig.toml", kObj, "face.obj");
  const std::vector<SkinZone> estimated = skinZonesFromLandmarks(g);
  ASSERT_EQ(g.skinZones.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(g.skinZones[i].oil, estimated[i].oil);
    EXPECT_EQ(g.skinZones[i].flush, estimated[i].flush);
  }
  // Written and read back exactly.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("faceanim_face_io_zones_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  writeFace(f, dir);
  const Face h = loadFace(dir);
  ASSERT_EQ(h.skinZones.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(h.skinZones[i].oil, f.skinZones[i].oil);
    EXPECT_EQ(h.skinZones[i].flush, f.skinZones[i].flush);
  }
  std::filesystem::remove_all(dir);
  // Broken zones, each with its position.
  const std::vector<std::pair<std::string, std::string>> broken = {
      {"zones = [[0, 0], [0, 0], [0, 0]]",
       "rig.toml:24:9: error: [skin] zones must be an array of 4 [oil, flush] pairs (one per skin vertex), not 3 elements"},
      {"zones = [[0, 0], [0, 1.5], [0, 0], [0, 0]]", "rig.toml:24:22: error: [skin] zones[1][1] = 1.5 is out of range (0 to 1)"},
      {"zones = [[0, 0], [0, 0], [0, 0], [0.5]]",
       "rig.toml:24:34: error: [skin] zones[3] must be an array of 2 numbers [oil, flush], not 1 elements"},
      {"zones = [[0, 0], [0, 0], \"oily\", [0, 0]]",
       "rig.toml:24:26: error: [skin] zones[2] must be an array of 2 numbers [oil, flush], not a string"},
  };
  for (const auto& [line, expected] : broken) {
    const std::string err = firstError(replaced(rig(), "mirror = [1, 0, 2, 3]\n", "mirror = [1, 0, 2, 3]\n" + line + "\n"));
    EXPECT_NE(err.find(expected), std::string::npos) << line << ": expected \"" << expected << "\" in \"" << err << "\"";
  }
}

TEST(FaceIo, HeadIsReadOrEstimatedFromTheEyes) {
  auto withHead = [](std::string_view pivot, std::string_view weights) {
    std::string r = replaced(rig(), "[skin]\n", fmt::format("[head]\npivot = {}\n\n[skin]\n", pivot));
    return replaced(r, "mirror = [1, 0, 2, 3]\n", fmt::format("mirror = [1, 0, 2, 3]\nhead_weights = {}\n", weights));
  };
  const Face f = parseFace(withHead("[0, -100, -88]", "[1, 1, 0.5, 0]"), "rig.toml", kObj, "face.obj");
  EXPECT_EQ(f.head.pivot, glm::vec3(0.0f, -100.0f, -88.0f));
  EXPECT_EQ(f.headWeights, (std::vector<float>{1.0f, 1.0f, 0.5f, 0.0f}));
  // Without them: no weights (the whole face turns rigidly) about the eyes' estimate.
  const Face g = parseFace(rig(), "rig.toml", kObj, "face.obj");
  EXPECT_TRUE(g.headWeights.empty());
  EXPECT_EQ(g.head.pivot, estimatedHeadPivot(g));
  EXPECT_NEAR(g.head.pivot.y, -100.8f, 1e-3f);
  EXPECT_NEAR(g.head.pivot.z, -88.2f, 1e-3f);
  // Written and read back exactly.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("faceanim_face_io_head_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  writeFace(f, dir);
  const Face h = loadFace(dir);
  EXPECT_EQ(h.head.pivot, f.head.pivot);
  EXPECT_EQ(h.headWeights, f.headWeights);
  std::filesystem::remove_all(dir);
  // Broken heads, each with its position.
  const std::vector<std::pair<std::string, std::string>> broken = {
      {withHead("[2, -100, -88]", "[1, 1, 0.5, 0]"),
       "rig.toml:19:9: error: [head] pivot (2, -100, -88) must lie on the midline (x = 0)"},
      {withHead("[0, -100, -88]", "[1, 0.5, 0.5, 0]"),
       "error: vertex 0 and its mirror 1 have different head weights (1 and 0.5)"},
      {withHead("[0, -100, -88]", "[1, 1, 1.5, 0]"), "[skin] head_weights[2] = 1.5 is out of range (0 to 1)"},
      {withHead("[0, -100, -88]", "[1, 1, 0]"),
       "[skin] head_weights must be an array of 4 numbers (one per skin vertex), not 3 elements"},
      {replaced(rig(), "[skin]\n", "[head]\npivot = [0, -100, -88]\n\n[skin]\n"), "[head] needs head_weights in [skin]"},
      {replaced(rig(), "mirror = [1, 0, 2, 3]\n", "mirror = [1, 0, 2, 3]\nhead_weights = [1, 1, 1, 1]\n"),
       "head_weights in [skin] need a [head] table"},
      {replaced(rig(), "[skin]\n", "[head]\npivot = [0, -100, -88]\nneck = 1\n\n[skin]\n"),
       "unknown key \"neck\" in [head]"},
  };
  for (const auto& [text, expected] : broken) {
    const std::string err = firstError(text);
    EXPECT_NE(err.find(expected), std::string::npos) << "expected \"" << expected << "\" in \"" << err << "\"";
  }
}

TEST(FaceIo, TheTongueAndTheLipSealAreReadWrittenAndChecked) {
  const std::string weights =
      "tongue_tip_weights = [0, 0, 1, 0.5]\ntongue_back_weights = [0, 0, 0.25, 1]\nlip_seal_weights = [0, 0, 0, 1]\n";
  const std::string tongue =
      "[tongue]\nridge = [0, -58, -1]\npalate = [0, -57, -27]\ntip_anchor = [0, -73, -6.5]\nback_anchor = [0, -72, -27]\n\n";
  const std::string withTongue =
      replaced(replaced(rig(), "mirror = [1, 0, 2, 3]\n", "mirror = [1, 0, 2, 3]\n" + weights), "[skin]\n", tongue + "[skin]\n");
  const Face f = parseFace(withTongue, "rig.toml", kObj, "face.obj");
  ASSERT_TRUE(f.tongue.present);
  EXPECT_EQ(f.tongue.ridge, glm::vec3(0.0f, -58.0f, -1.0f));
  EXPECT_EQ(f.tongue.backAnchor, glm::vec3(0.0f, -72.0f, -27.0f));
  EXPECT_EQ(f.tongueTipWeights, (std::vector<float>{0.0f, 0.0f, 1.0f, 0.5f}));
  EXPECT_EQ(f.tongueBackWeights, (std::vector<float>{0.0f, 0.0f, 0.25f, 1.0f}));
  EXPECT_EQ(f.lipSealWeights, (std::vector<float>{0.0f, 0.0f, 0.0f, 1.0f}));
  const auto dir = std::filesystem::temp_directory_path() /
                   ("faceanim_face_io_tongue_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  writeFace(f, dir);
  const Face g = loadFace(dir);
  EXPECT_TRUE(g.tongue.present);
  EXPECT_EQ(g.tongue.palate, f.tongue.palate);
  EXPECT_EQ(g.tongue.tipAnchor, f.tongue.tipAnchor);
  EXPECT_EQ(g.tongueTipWeights, f.tongueTipWeights);
  EXPECT_EQ(g.tongueBackWeights, f.tongueBackWeights);
  EXPECT_EQ(g.lipSealWeights, f.lipSealWeights);
  std::filesystem::remove_all(dir);
  // Without any of it: no tongue rig, no seal weights.
  const Face plain = parseFace(rig(), "rig.toml", kObj, "face.obj");
  EXPECT_FALSE(plain.tongue.present);
  EXPECT_TRUE(plain.tongueTipWeights.empty());
  EXPECT_TRUE(plain.lipSealWeights.empty());
  // Broken: the table without its weights, weights without the table, a target off the
  // midline, a weight out of range.
  const std::vector<std::pair<std::string, std::string>> broken = {
      {replaced(rig(), "[skin]\n", tongue + "[skin]\n"), "[tongue] needs both tongue_tip_weights and tongue_back_weights"},
      {replaced(rig(), "mirror = [1, 0, 2, 3]\n", "mirror = [1, 0, 2, 3]\n" + weights), "need a [tongue] table"},
      {replaced(withTongue, "ridge = [0, -58, -1]", "ridge = [2, -58, -1]"), "[tongue] ridge must lie on the midline"},
      {replaced(withTongue, "lip_seal_weights = [0, 0, 0, 1]", "lip_seal_weights = [0, 0, 0, 2]"),
       "[skin] lip_seal_weights[3] = 2 is out of range (0 to 1)"},
  };
  for (const auto& [text, expected] : broken) {
    const std::string err = firstError(text);
    EXPECT_NE(err.find(expected), std::string::npos) << "expected \"" << expected << "\" in \"" << err << "\"";
  }
}

TEST(FaceIo, ARigSyntaxErrorComesBeforeTheGeometrysErrors) {
  // Before, an OBJ without objects gave four "no object" errors and hid the rig's.
  EXPECT_EQ(firstError("name = [\n", ""), "rig.toml:1:10: error: invalid TOML in array: encountered end-of-file\n");
}

/// A folder of its own for a loadFace test, holding face.obj (kObj) and rig.toml.
class LoadFace : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("faceanim_face_io_" + std::to_string(::getpid()) + "_" +
            testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    std::ofstream(dir_ / "face.obj", std::ios::binary) << kObj;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// Every error of loadFace on `rigText`, one a line.
  std::string errors(const std::string& rigText) const {
    std::ofstream(dir_ / "rig.toml", std::ios::binary) << rigText;
    try {
      loadFace(dir_);
    } catch (const core::InputError& e) {
      std::string all;
      for (const core::Diagnostic& d : e.diagnostics().all()) all += d.loc.str() + ": error: " + d.message + "\n";
      return all.empty() ? std::string(e.what()) + "\n" : all;
    }
    return "";
  }

  std::filesystem::path dir_;
};

TEST_F(LoadFace, TheRigIsCheckedBeforeItsGeometryIsRead) {
  const std::string good = rig();
  ASSERT_EQ(errors(good), "");
  const std::string rigName = (dir_ / "rig.toml").string();
  EXPECT_EQ(errors("format = [\n"), rigName + ":1:12: error: invalid TOML in array: encountered end-of-file\n");
  EXPECT_EQ(errors(replaced(good, "geometry = \"face.obj\"\n", "")),
            rigName + ":1:1: error: missing key \"geometry\" (the face's OBJ file, named relative to the rig)\n");
  EXPECT_EQ(errors(replaced(good, "geometry = \"face.obj\"", "geometry = 3")),
            rigName + ":3:12: error: geometry must be a string, not an integer\n");
  EXPECT_EQ(errors(replaced(good, "geometry = \"face.obj\"", "geometry = \".\"")),
            rigName + ":3:12: error: geometry = \".\" is a folder (" + (dir_ / ".").string() +
                "), not an OBJ file\n");
  EXPECT_EQ(errors(replaced(good, "geometry = \"face.obj\"", "geometry = \"/dev/zero\"")),
            rigName + ":3:12: error: geometry = \"/dev/zero\" is not a regular file (/dev/zero), not an OBJ file\n");
}

TEST_F(LoadFace, AHugeRigOrGeometryIsALocatedError) {
  std::ofstream(dir_ / "rig.toml", std::ios::binary) << rig();
  std::filesystem::resize_file(dir_ / "rig.toml", kMaxRigBytes + 1);  // sparse: no disk used
  try {
    loadFace(dir_);
    ADD_FAILURE();
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind((dir_ / "rig.toml").string() + ":1:1: error: file is too large: ", 0), 0u)
        << e.what();
  }
  std::ofstream(dir_ / "rig.toml", std::ios::binary) << rig();
  std::filesystem::resize_file(dir_ / "face.obj", kMaxObjBytes + 1);  // sparse: no disk used
  try {
    loadFace(dir_);
    ADD_FAILURE();
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind((dir_ / "face.obj").string() + ":1:1: error: file is too large: ", 0), 0u)
        << e.what();
  }
}

TEST(FaceIo, MissingFilesAreIoErrors) {
  EXPECT_THROW(loadFace("/dev/zero"), core::IoError);  // a --face that is a device: was std::bad_alloc
  EXPECT_THROW(loadFace("/nonexistent/rig.toml"), core::IoError);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("faceanim_face_io_empty_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  EXPECT_THROW(loadFace(dir), core::IoError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace faceanim::face
