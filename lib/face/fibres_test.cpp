#include "face/fibres.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "face/face.h"
#include "face/face_io.h"

namespace faceanim::face {
namespace {

/// A skin of two triangles.
TriMesh twoTriangles() {
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  m.triangles = {{0, 1, 2}, {1, 3, 2}};
  m.materials = {Material::kHair, Material::kHair};
  return m;
}

/// The first message of parsing `text`, or "" when it parses.
std::string firstError(const std::string& text) {
  try {
    parseFibres(text, "fibres.txt", twoTriangles());
  } catch (const core::InputError& e) {
    return format(e.diagnostics().all().at(0));
  }
  return "";
}

const std::string kHeader = "format faceanim-fibres-1\nradius hair 0.05 0.02\n";

TEST(Fibres, TextRoundTrips) {
  Fibres f;
  f.rootRadiusMm = {0.09f, 0.05f, 0.06f};
  f.tipRadiusMm = {0.045f, 0.02f, 0.015f};
  f.fibres.push_back({FibreKind::kHair, 1, {0.25f, 0.5f}, 40.0f, -30.5f, 12.0f, 0.0125f});
  f.fibres.push_back({FibreKind::kLash, 0, {0.0f, 1.0f}, 8.5f, 90.0f, 55.0f, -0.1f});
  const Fibres g = parseFibres(fibresText(f), "x", twoTriangles());
  ASSERT_EQ(g.fibres.size(), 2u);
  EXPECT_EQ(g.fibres[0].kind, FibreKind::kHair);
  EXPECT_EQ(g.fibres[0].triangle, 1u);
  EXPECT_FLOAT_EQ(g.fibres[0].bary.y, 0.5f);
  EXPECT_FLOAT_EQ(g.fibres[0].lengthMm, 40.0f);
  EXPECT_FLOAT_EQ(g.fibres[0].azimuthDeg, -30.5f);
  EXPECT_FLOAT_EQ(g.fibres[1].curvaturePerMm, -0.1f);
  EXPECT_EQ(g.fibres[1].kind, FibreKind::kLash);
  EXPECT_FLOAT_EQ(g.rootRadius(FibreKind::kLash), 0.06f);
  EXPECT_FLOAT_EQ(g.tipRadius(FibreKind::kHair), 0.045f);
}

TEST(Fibres, ErrorsAreLocated) {
  EXPECT_NE(firstError(kHeader + "hair 2 0.1 0.1 10 0 0 0\n")
                .find("fibres.txt:3:6: error: triangle 2 is past the skin's last triangle (1)"),
            std::string::npos);
  EXPECT_NE(firstError(kHeader + "hair 0 0.7 0.6 10 0 0 0\n")
                .find("fibres.txt:3:8: error: b1 + b2 = 1.3"),
            std::string::npos);
  EXPECT_NE(firstError(kHeader + "hair 0 0.1 0.1 -4 0 0 0\n")
                .find("fibres.txt:3:16: error: length_mm = -4 is out of range"),
            std::string::npos);
  EXPECT_NE(firstError(kHeader + "hair 0 0.1 0.1 4 x 0 0\n")
                .find("fibres.txt:3:18: error: azimuth_deg must be a number, not \"x\""),
            std::string::npos);
  EXPECT_NE(firstError(kHeader + "hair 0 0.1 0.1 4 0 0\n")
                .find("fibres.txt:3:1: error: a fibre needs 7 fields"),
            std::string::npos);
  EXPECT_NE(firstError(kHeader + "hiar 0 0.1 0.1 4 0 0 0\n")
                .find("fibres.txt:3:1: error: unknown record \"hiar\" (did you mean \"hair\"?)"),
            std::string::npos);
  EXPECT_NE(firstError(kHeader + "brow 0 0.1 0.1 4 0 0 0\n")
                .find("fibres.txt:3:1: error: a brow fibre before the \"radius brow\" line"),
            std::string::npos);
  EXPECT_NE(firstError(kHeader + "radius fur 0.1 0.1\n")
                .find("fibres.txt:3:8: error: unknown fibre kind \"fur\""),
            std::string::npos);
  EXPECT_NE(firstError("radius hair 0.05 0.02\n")
                .find("fibres.txt:1:1: error: a fibres file starts with"),
            std::string::npos);
  EXPECT_NE(firstError("").find("fibres.txt:1:1: error: a fibres file starts with"),
            std::string::npos);
  EXPECT_NE(firstError(kHeader + "hair 0 0.1 0.1 4 0 95 0\n")
                .find("fibres.txt:3:20: error: elevation_deg = 95 is out of range"),
            std::string::npos);
}

TEST(Fibres, EveryBadLineIsReported) {
  try {
    parseFibres(kHeader + "hair 9 0.1 0.1 10 0 0 0\nhair 0 0.1 0.1 10 0 0 nan\n", "f",
                twoTriangles());
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.diagnostics().errorCount(), 2);
  }
}

/// A copy of the bundled face in a folder of this test's own, with `fibresLine` as the
/// last line of its fibres file and the rig's fibres key set to `fibresKey`.
std::filesystem::path faceCopy(const std::string& test, const std::string& fibresLine,
                               const std::string& fibresKey) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("faceanim_fibres_" + std::to_string(::getpid()) + "_" + test);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const char* name : {"face.obj", "rig.toml", "fibres.txt"})
    std::filesystem::copy_file(defaultFacePath() / name, dir / name);
  std::ofstream(dir / "fibres.txt", std::ios::app) << fibresLine << "\n";
  std::ifstream in(dir / "rig.toml");
  std::string rig((std::istreambuf_iterator<char>(in)), {});
  in.close();
  const std::string key = "fibres = \"fibres.txt\"";
  const std::size_t at = rig.find(key);
  if (at != std::string::npos) rig.replace(at, key.size(), fibresKey);
  std::ofstream(dir / "rig.toml") << rig;
  return dir;
}

std::string loadError(const std::filesystem::path& dir) {
  try {
    loadFace(dir);
  } catch (const core::InputError& e) {
    std::filesystem::remove_all(dir);
    return e.diagnostics().all().empty() ? e.what() : format(e.diagnostics().all().at(0));
  }
  std::filesystem::remove_all(dir);
  return "";
}

TEST(Fibres, BundledFaceLoadsItsFibres) {
  const Face f = loadFace(defaultFacePath());
  EXPECT_GT(f.fibres.fibres.size(), 10000u);
}

TEST(Fibres, ABadLineInTheFaceFibresFileIsLocated) {
  const std::filesystem::path dir =
      faceCopy("BadLine", "lash 0 0.5 0.5 4 0 0 1e9", "fibres = \"fibres.txt\"");
  const std::string text = [&] {
    std::ifstream in(dir / "fibres.txt");
    return std::string((std::istreambuf_iterator<char>(in)), {});
  }();
  const long lines = std::count(text.begin(), text.end(), '\n');
  const std::string e = loadError(dir);
  EXPECT_NE(e.find("fibres.txt:" + std::to_string(lines) +
                   ":22: error: curvature_per_mm = 1e9 is out of range"),
            std::string::npos)
      << e;
}

TEST(Fibres, AnEmptyFibresKeyIsLocated) {
  const std::string e = loadError(faceCopy("EmptyKey", "", "fibres = \"\""));
  EXPECT_NE(e.find("rig.toml:"), std::string::npos) << e;
  EXPECT_NE(e.find("error: fibres = \"\" must name the face's fibres file"), std::string::npos)
      << e;
}

TEST(Fibres, AFibresKeyOfTheWrongTypeIsLocated) {
  const std::string e = loadError(faceCopy("WrongType", "", "fibres = 3"));
  EXPECT_NE(e.find("rig.toml:"), std::string::npos) << e;
  EXPECT_NE(e.find("fibres must be a string"), std::string::npos) << e;
}

}  // namespace
}  // namespace faceanim::face
