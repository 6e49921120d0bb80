#include "anim/expressions.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"

namespace faceanim::anim {
namespace {

/// The muscles of the bundled face: the paper's 34 and the procerus (docs/face.md).
std::vector<std::string> faceMuscles() {
  std::vector<std::string> names = {"orbicularis_oris_upper", "orbicularis_oris_lower",
                                    "orbicularis_oris_l", "orbicularis_oris_r", "procerus"};
  for (const char* pair :
       {"zygomatic_major", "zygomatic_minor", "risorius", "levator_labii_superioris",
        "levator_labii_superioris_alaeque_nasi", "levator_anguli_oris", "depressor_anguli_oris",
        "depressor_labii_inferioris", "mentalis", "buccinator", "platysma", "frontalis_inner",
        "frontalis_outer", "corrugator_supercilii", "orbicularis_oculi"}) {
    names.push_back(std::string(pair) + "_l");
    names.push_back(std::string(pair) + "_r");
  }
  return names;
}

TEST(ExpressionDatabase, BundledFileLoadsAndUsesOnlyFaceMuscles) {
  const ExpressionDatabase db = ExpressionDatabase::load(ExpressionDatabase::defaultPath());
  ASSERT_EQ(faceMuscles().size(), 35u);
  std::vector<std::string> names;
  for (const Expression& e : db.expressions()) {
    names.push_back(e.name);
    EXPECT_FALSE(e.description.empty()) << e.name;
    EXPECT_EQ(e.degrees, 5) << e.name;
    EXPECT_FALSE(e.atMax.empty()) << e.name;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"SMILE", "EYEBROW", "HAPPINESS", "SADNESS", "ANGER",
                                             "FEAR", "SURPRISE", "DISGUST"}));
  core::Diagnostics diags;
  db.validateMuscles(faceMuscles(), diags);
  EXPECT_FALSE(diags.hasErrors()) << (diags.all().empty() ? "" : core::format(diags.all()[0]));
  // Paired muscles are set symmetrically.
  for (const Expression& e : db.expressions()) {
    for (const auto& [muscle, c] : e.musclesAt(3.0)) {
      if (muscle.ends_with("_l")) {
        EXPECT_EQ(c, e.contraction(muscle.substr(0, muscle.size() - 2) + "_r", 3.0)) << e.name << muscle;
      }
    }
  }
}

TEST(ExpressionDatabase, CatalogueAndCaseInsensitiveFind) {
  const ExpressionDatabase db = ExpressionDatabase::load(ExpressionDatabase::defaultPath());
  const text::ExpressionCatalogue cat = db.catalogue();
  ASSERT_EQ(cat.size(), 8u);
  EXPECT_EQ(cat[0].name, "SMILE");
  EXPECT_EQ(cat[0].degrees, 5);
  ASSERT_NE(db.find("eyebrow"), nullptr);
  EXPECT_EQ(db.find("eyebrow")->name, "EYEBROW");
  EXPECT_EQ(db.find("SMLE"), nullptr);
}

constexpr const char* kSmall = R"(version = 1
[SMILE]
description = "test"
degrees = 5
[SMILE.min]
zygomatic_major_l = 0.2
[SMILE.max]
zygomatic_major_l = 1.0
risorius_l = 0.4
)";

TEST(Expression, DegreesInterpolateLinearlyBetweenMinAndMax) {
  core::Diagnostics diags;
  const ExpressionDatabase db = ExpressionDatabase::parse(kSmall, "x.toml", diags);
  ASSERT_FALSE(diags.hasErrors());
  const Expression& e = *db.find("SMILE");
  EXPECT_FLOAT_EQ(e.contraction("zygomatic_major_l", 1.0), 0.2f);
  EXPECT_FLOAT_EQ(e.contraction("zygomatic_major_l", 5.0), 1.0f);
  EXPECT_FLOAT_EQ(e.contraction("zygomatic_major_l", 3.0), 0.6f);
  EXPECT_FLOAT_EQ(e.contraction("zygomatic_major_l", 2.5), 0.5f);
  EXPECT_FLOAT_EQ(e.contraction("zygomatic_major_l", 0.5), 0.1f);  // fading in
  EXPECT_FLOAT_EQ(e.contraction("zygomatic_major_l", 0.0), 0.0f);
  EXPECT_FLOAT_EQ(e.contraction("zygomatic_major_l", 9.0), 1.0f);  // clamped
  EXPECT_FLOAT_EQ(e.contraction("risorius_l", 1.0), 0.0f);  // missing from min
  EXPECT_FLOAT_EQ(e.contraction("risorius_l", 3.0), 0.2f);
  EXPECT_FLOAT_EQ(e.contraction("buccinator_l", 3.0), 0.0f);
  const auto m = db.musclesAt("smile", 3.0);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_FLOAT_EQ(m.at("risorius_l"), 0.2f);
}

TEST(Expression, JawDegIsInterpolatedLikeAContractionAndIsNoMuscle) {
  const std::string text =
      "version = 1\n[SURPRISE]\ndescription = \"s\"\ndegrees = 5\n"
      "[SURPRISE.min]\nfrontalis_inner_l = 0.2\njaw_deg = 2.0\n"
      "[SURPRISE.max]\nfrontalis_inner_l = 1.0\njaw_deg = 14.0\n";
  core::Diagnostics diags;
  const ExpressionDatabase db = ExpressionDatabase::parse(text, "x.toml", diags);
  ASSERT_FALSE(diags.hasErrors());
  const Expression& e = *db.find("SURPRISE");
  EXPECT_FLOAT_EQ(e.jawDegAt(1.0), 2.0f);
  EXPECT_FLOAT_EQ(e.jawDegAt(3.0), 8.0f);
  EXPECT_FLOAT_EQ(e.jawDegAt(5.0), 14.0f);
  EXPECT_EQ(e.musclesAt(5.0).count("jaw_deg"), 0u);
  core::Diagnostics v;
  db.validateMuscles({"frontalis_inner_l"}, v);
  EXPECT_EQ(v.errorCount(), 0);
  core::Diagnostics bad;
  ExpressionDatabase::parse("version = 1\n[S]\ndescription = \"s\"\ndegrees = 2\n[S.min]\n"
                            "[S.max]\njaw_deg = 31.0\n",
                            "x.toml", bad);
  ASSERT_TRUE(bad.hasErrors());
  EXPECT_EQ(bad.all()[0].loc.str(), "x.toml:7:11");
}

TEST(ExpressionDatabase, ReportsUnknownMusclesWithTheirLocation) {
  core::Diagnostics diags;
  const ExpressionDatabase db = ExpressionDatabase::parse(kSmall, "x.toml", diags);
  core::Diagnostics v;
  db.validateMuscles({"zygomatic_major_l", "risorius_r"}, v);
  ASSERT_EQ(v.errorCount(), 1);
  EXPECT_EQ(v.all()[0].loc.str(), "x.toml:9:14");
  EXPECT_EQ(v.all()[0].message, "unknown muscle \"risorius_l\" (did you mean \"risorius_r\"?)");
  EXPECT_EQ(v.all()[0].lineText, "risorius_l = 0.4");
}

struct BadDatabase {
  const char* name;
  std::string toml;
  std::string expected;  ///< first error, "file:line:column: message"
};

void PrintTo(const BadDatabase& b, std::ostream* os) { *os << b.name; }

class BadDatabases : public ::testing::TestWithParam<BadDatabase> {};

TEST_P(BadDatabases, GiveFileLineColumnErrors) {
  core::Diagnostics diags;
  ExpressionDatabase::parse(GetParam().toml, "e.toml", diags);
  ASSERT_TRUE(diags.hasErrors());
  const core::Diagnostic& d = diags.all()[0];
  EXPECT_EQ(d.loc.str() + ": " + d.message, GetParam().expected);
}

const std::string kHead = "version = 1\n[SMILE]\ndescription = \"s\"\n";

INSTANTIATE_TEST_SUITE_P(
    Expressions, BadDatabases,
    ::testing::Values(
        BadDatabase{"syntax", "version = \n",
                    "e.toml:1:11: invalid TOML in key-value pair: expected value, saw '\\n'"},
        BadDatabase{"unknown key", kHead + "degree = 5\n[SMILE.min]\n[SMILE.max]\n",
                    "e.toml:4:1: unknown key \"degree\" in [SMILE] (did you mean \"degrees\"?)"},
        BadDatabase{"wrong type", kHead + "degrees = \"5\"\n[SMILE.min]\n[SMILE.max]\n",
                    "e.toml:4:11: [SMILE] degrees must be an integer, not a string"},
        BadDatabase{"degrees out of range", kHead + "degrees = 0\n[SMILE.min]\n[SMILE.max]\n",
                    "e.toml:4:11: [SMILE] degrees = 0 is out of range (1 to 20)"},
        BadDatabase{"contraction out of range",
                    kHead + "degrees = 5\n[SMILE.min]\n[SMILE.max]\nrisorius_l = 1.5\n",
                    "e.toml:7:14: [SMILE.max] risorius_l = 1.5 is out of range (0 to 1)"},
        BadDatabase{"contraction not a number",
                    kHead + "degrees = 5\n[SMILE.min]\nrisorius_l = true\n[SMILE.max]\n",
                    "e.toml:6:14: [SMILE.min] risorius_l must be a number, not a boolean"},
        BadDatabase{"bad muscle name", kHead + "degrees = 5\n[SMILE.min]\nRisorius = 0.1\n[SMILE.max]\n",
                    "e.toml:6:1: \"Risorius\" in [SMILE.min] is not a muscle name (lower case "
                    "letters, digits and _, as in zygomatic_major_l)"},
        BadDatabase{"missing max", kHead + "degrees = 5\n[SMILE.min]\n",
                    "e.toml:2:2: missing key \"max\" in [SMILE]"},
        BadDatabase{"lower-case name", "version = 1\n[smile]\ndegrees = 5\n",
                    "e.toml:2:2: expression name \"smile\" must be upper case (A-Z, 0-9, _), as "
                    "in [SMILE]"},
        BadDatabase{"top-level value", "version = 1\ncolour = 3\n",
                    "e.toml:2:1: unknown key \"colour\": the top level holds \"version\" and one "
                    "[NAME] table per expression"},
        BadDatabase{"wrong version", "version = 2\n",
                    "e.toml:1:11: version must be 1 (the format this faceanim reads)"},
        BadDatabase{"no version", "[SMILE]\ndescription = \"s\"\ndegrees = 5\n[SMILE.min]\n[SMILE.max]\n",
                    "e.toml:1:1: missing key \"version\""}),
    [](const ::testing::TestParamInfo<BadDatabase>& p) {
      std::string n = p.param.name;
      for (char& ch : n) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      }
      return n;
    });

TEST(ExpressionDatabase, LoadThrowsTypedErrors) {
  EXPECT_THROW(ExpressionDatabase::load("/nonexistent/expressions.toml"), core::IoError);
  EXPECT_THROW(ExpressionDatabase::load("/dev/zero"), core::IoError);  // was std::bad_alloc
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("faceanim_expressions_test_" + std::to_string(::getpid()) + "_big.toml");
  std::ofstream(p, std::ios::binary) << std::string(kMaxExpressionsBytes + 1, '#');
  try {
    ExpressionDatabase::load(p);
    ADD_FAILURE();
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(p.string() + ":1:1: error: file is too large: ", 0), 0u) << e.what();
  }
  std::filesystem::remove(p);
}

}  // namespace
}  // namespace faceanim::anim
