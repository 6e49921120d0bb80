#include "core/toml_reader.h"

#include <gtest/gtest.h>

#include <functional>

namespace faceanim::core {
namespace {

/// Every message of reading `text` with `read`, "line:column: message" one a line.
std::string messages(const std::string& text, const std::function<void(TomlTable&)>& read) {
  Diagnostics diags;
  TomlDocument doc(text, "t.toml", diags);
  if (doc.ok()) {
    TomlTable root = doc.root();
    read(root);
    root.finish();
  }
  std::string out;
  for (const Diagnostic& d : diags.all()) out += d.loc.str() + ": " + d.message + "\n";
  return out;
}

TEST(TomlReader, ReadsEveryTypeIntoItsTarget) {
  float f = 0.0f;
  int i = 0;
  bool b = false;
  std::string s;
  glm::vec3 v(0.0f);
  enum class Kind { kA, kB } k = Kind::kA;
  EXPECT_EQ(messages("f = 2\ni = 7\nb = true\ns = \"x\"\nv = [1, 2.5, 3]\nk = \"b\"\n",
                     [&](TomlTable& r) {
                       EXPECT_TRUE(r.read("f", f, {0.0, 5.0}));
                       EXPECT_TRUE(r.require("i", i, {1.0, 9.0}));
                       EXPECT_TRUE(r.read("b", b));
                       EXPECT_TRUE(r.read("s", s));
                       EXPECT_TRUE(r.read("v", v));
                       EXPECT_TRUE(r.choice("k", k, {{"a", Kind::kA}, {"b", Kind::kB}}));
                       EXPECT_FALSE(r.read("absent", f));
                     }),
            "");
  EXPECT_EQ(f, 2.0f);
  EXPECT_EQ(i, 7);
  EXPECT_TRUE(b);
  EXPECT_EQ(s, "x");
  EXPECT_EQ(v, glm::vec3(1.0f, 2.5f, 3.0f));
  EXPECT_EQ(k, Kind::kB);
}

struct Case {
  const char* name;
  std::string text;
  std::function<void(TomlTable&)> read;
  std::string expected;
};

class TomlReaderMessages : public testing::TestWithParam<Case> {};

TEST_P(TomlReaderMessages, OneWording) {
  EXPECT_EQ(messages(GetParam().text, GetParam().read), GetParam().expected);
}

float gF = 0.0f;
int gI = 0;
bool gB = false;
std::string gS;
glm::vec3 gV(0.0f);

void readCamera(TomlTable& r) {
  if (auto c = r.table("camera")) {
    c->read("fov_deg", gF, {1.0, 179.0});
    c->read("position", gV);
    c->finish();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, TomlReaderMessages,
    testing::Values(
        Case{"unknown_key_with_suggestion", "[camera]\nfov = 30\n", readCamera,
             "t.toml:2:1: unknown key \"fov\" in [camera] (did you mean \"fov_deg\"?)\n"},
        Case{"unknown_key_without_suggestion", "[camera]\nzoom = 30\n", readCamera,
             "t.toml:2:1: unknown key \"zoom\" in [camera]; expected one of: fov_deg, position\n"},
        Case{"unknown_top_level_key", "camra = 1\n", readCamera,
             "t.toml:1:1: unknown key \"camra\" (did you mean \"camera\"?)\n"},
        Case{"not_a_number", "[camera]\nfov_deg = \"wide\"\n", readCamera,
             "t.toml:2:11: [camera] fov_deg must be a number, not a string\n"},
        Case{"out_of_range", "[camera]\nfov_deg = 200\n", readCamera,
             "t.toml:2:11: [camera] fov_deg = 200 is out of range (1 to 179)\n"},
        Case{"not_finite", "[camera]\nfov_deg = nan\n", readCamera,
             "t.toml:2:11: [camera] fov_deg must be a finite number, not nan\n"},
        Case{"vector_size", "[camera]\nposition = [1, 2]\n", readCamera,
             "t.toml:2:12: [camera] position must be an array of 3 numbers, not 2 elements\n"},
        Case{"vector_element", "[camera]\nposition = [1, true, 3]\n", readCamera,
             "t.toml:2:16: [camera] position[1] must be a number, not a boolean\n"},
        Case{"not_a_table", "camera = 3\n", readCamera,
             "t.toml:1:10: camera must be a table, not an integer\n"},
        Case{"integer", "i = 2.5\n", [](TomlTable& r) { r.read("i", gI); },
             "t.toml:1:5: i must be an integer, not a floating-point number\n"},
        Case{"integer_out_of_int", "i = 9999999999\n", [](TomlTable& r) { r.read("i", gI, {0.0, 1e12}); },
             "t.toml:1:5: i = 9999999999 is out of range (0 to 2147483647)\n"},
        Case{"boolean", "b = 1\n", [](TomlTable& r) { r.read("b", gB); },
             "t.toml:1:5: b must be true or false, not an integer\n"},
        Case{"string", "s = 1979-05-27\n", [](TomlTable& r) { r.read("s", gS); },
             "t.toml:1:5: s must be a string, not a date\n"},
        Case{"open_range", "x = 0\n", [](TomlTable& r) { r.read("x", gF, Range::above(0.0, 180.0)); },
             "t.toml:1:5: x = 0 is out of range (more than 0, at most 180)\n"},
        Case{"lower_bound", "x = -1\n", [](TomlTable& r) { r.read("x", gF, {0.0}); },
             "t.toml:1:5: x = -1 is out of range (at least 0)\n"},
        Case{"choice", "[a]\nkind = \"pont\"\n",
             [](TomlTable& r) {
               enum class K { kD, kP } k = K::kD;
               if (auto a = r.table("a")) {
                 a->choice("kind", k, {{"directional", K::kD}, {"point", K::kP}});
                 a->finish();
               }
             },
             "t.toml:2:8: [a] kind = \"pont\" is not one of \"directional\", \"point\" (did you mean "
             "\"point\"?)\n"},
        Case{"missing_after_unknown", "[SMILE]\ndegree = 5\n",
             [](TomlTable& r) {
               if (auto smile = r.table("SMILE")) {
                 smile->require("degrees", gI);
                 smile->finish();
               }
             },
             "t.toml:2:1: unknown key \"degree\" in [SMILE] (did you mean \"degrees\"?)\n"
             "t.toml:1:2: missing key \"degrees\" in [SMILE]\n"},
        Case{"missing_top_level", "a = 1\n",
             [](TomlTable& r) {
               r.read("a", gI);
               r.require("version", gI);
             },
             "t.toml:1:1: missing key \"version\"\n"},
        Case{"array_of_tables", "[[light]]\nkind = 1\n[[light]]\nkid = 1\n",
             [](TomlTable& r) {
               if (auto ls = r.tables("light")) {
                 for (TomlTable& l : *ls) {
                   l.read("kind", gI);
                   l.finish();
                 }
               }
             },
             "t.toml:4:1: unknown key \"kid\" in [light #2] (did you mean \"kind\"?)\n"},
        Case{"not_an_array_of_tables", "light = 1\n", [](TomlTable& r) { r.tables("light"); },
             "t.toml:1:9: light must be an array of tables ([[light]]), not an integer\n"},
        Case{"sized_array", "[skin]\nw = [1, 2]\n",
             [](TomlTable& r) {
               if (auto s = r.table("skin")) {
                 s->array("w", 3, "numbers (one per vertex)");
                 s->finish();
               }
             },
             "t.toml:2:5: [skin] w must be an array of 3 numbers (one per vertex), not 2 elements\n"},
        Case{"array_element", "[skin]\nw = [0.5, 2]\n",
             [](TomlTable& r) {
               if (auto s = r.table("skin")) {
                 if (const toml::array* a = s->array("w", 2, "numbers")) {
                   for (std::size_t i = 0; i < a->size(); ++i) s->element(*a, "w", i, gF, {0.0, 1.0});
                 }
                 s->finish();
               }
             },
             "t.toml:2:11: [skin] w[1] = 2 is out of range (0 to 1)\n"},
        Case{"entries_in_file_order", "[muscles]\nzzzz = 1\naa = 2\n",
             [](TomlTable& r) {
               if (auto m = r.table("muscles")) {
                 const std::vector<std::string> known = {"ab"};
                 for (const TomlEntry& e : m->entries()) {
                   m->document().unknownName(e.key->source(), "muscle", e.name(), m->where(), known);
                 }
                 m->finish();
               }
             },
             "t.toml:2:1: unknown muscle \"zzzz\" in [muscles]\n"
             "t.toml:3:1: unknown muscle \"aa\" in [muscles] (did you mean \"ab\"?)\n"},
        Case{"syntax", "[camera\n", readCamera,
             "t.toml:1:8: invalid TOML in table header: expected ']', saw '\\n'\n"}),
    [](const testing::TestParamInfo<Case>& p) { return std::string(p.param.name); });

TEST(TomlReader, CaretLineAndWidth) {
  Diagnostics diags;
  TomlDocument doc("[camera]\nfov_dg = 3\n", "t.toml", diags);
  TomlTable root = doc.root();
  if (auto c = root.table("camera")) {
    c->read("fov_deg", gF);
    c->finish();
  }
  root.finish();
  ASSERT_EQ(diags.all().size(), 1u);
  EXPECT_EQ(diags.all()[0].lineText, "fov_dg = 3");
  EXPECT_EQ(diags.all()[0].caretWidth, 6);
}

TEST(TomlReader, RangeText) {
  EXPECT_EQ((Range{0.02, 1.0}).str(), "0.02 to 1");
  EXPECT_EQ(Range::above(0.0).str(), "more than 0");
  EXPECT_EQ((Range{-1e6, 1e6}).str(), "-1000000 to 1000000");
  EXPECT_FALSE(Range{}.contains(std::nan("")));
  EXPECT_TRUE(Range{}.contains(1e300));
}

}  // namespace
}  // namespace faceanim::core
