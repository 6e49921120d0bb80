// End-to-end tests of `faceanim check` and `faceanim plan`: they run the binary on
// files and compare its exit code, stdout and stderr.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>

#include "run.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using e2e::kSource;
using CliRun = e2e::Run;

fs::path tempDir() {
  return e2e::testDir("faceanim_cli");
}

/// Runs faceanim with `args` (already shell-quoted) from the source root.
CliRun faceanim(const std::string& args) {
  return e2e::faceanim(args, tempDir());
}

fs::path writeFile(const std::string& name, const std::string& bytes) {
  const fs::path p = tempDir() / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

TEST(PlanCommand, PaperExampleAsJson) {
  const CliRun r = faceanim("plan examples/paper.txt --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["fps"], 25.0);
  const double duration = j["duration_s"];
  EXPECT_EQ(j["frame_count"], static_cast<int>(std::floor(duration * 25.0 + 1e-9)) + 1);
  const auto& keys = j["keyframes"];
  ASSERT_GT(keys.size(), 30u);
  const nlohmann::json smile3 = {{"SMILE", 3}};
  const nlohmann::json both = {{"EYEBROW", 4}, {"SMILE", 2}};
  const nlohmann::json eyebrow = {{"EYEBROW", 4}};
  int line1 = 0;
  int line2 = 0;
  for (const auto& k : keys) {
    if (k["kind"] == "rest") continue;
    if (k["line"] == 1) {
      EXPECT_EQ(k["expressions"], smile3) << k.dump();
      ++line1;
    } else {
      EXPECT_EQ(k["expressions"], both) << k.dump();
      ++line2;
    }
  }
  // merhaba , nasılsın ? — each pause and each closure letter (m, b) has a hold
  // keyframe too.
  EXPECT_EQ(line1, 21);
  EXPECT_EQ(line2, 18);
  EXPECT_EQ(keys[1]["letter"], "m");
  EXPECT_EQ(keys[1]["source"], "1:13");
  EXPECT_EQ(keys[2]["letter"], "m");  // the closure's release, 50 ms on
  EXPECT_EQ(keys[2]["hold"], true);
  EXPECT_DOUBLE_EQ(keys[2]["time_s"].get<double>() - keys[1]["time_s"].get<double>(), 0.05);
  EXPECT_EQ(keys.back()["kind"], "rest");
  EXPECT_EQ(keys.back()["expressions"], eyebrow);
  // The changes: SMILE to 3, then SMILE to 2 with EYEBROW to 4 at "yeni", then SMILE off.
  const auto& changes = j["expression_changes"];
  ASSERT_EQ(changes.size(), 4u);
  EXPECT_EQ(changes[0]["name"], "SMILE");
  EXPECT_EQ(changes[0]["to"], 3);
  EXPECT_EQ(changes[1]["name"], "EYEBROW");
  EXPECT_EQ(changes[1]["to"], 4);
  EXPECT_EQ(changes[2]["name"], "SMILE");
  EXPECT_EQ(changes[2]["to"], 2);
  EXPECT_EQ(keys[changes[1]["keyframe"].get<int>()]["letter"], "y");
  EXPECT_EQ(changes[3]["name"], "SMILE");
  EXPECT_EQ(changes[3]["to"], 0);
  EXPECT_FALSE(j.contains("frames"));
}

TEST(PlanCommand, FramesFpsAndRate) {
  const CliRun r = faceanim("plan examples/paper.txt --json --frames --fps 50 --rate 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["duration_s"].get<double>(), 4.1 / 2 + 0.2 + 0.4);  // speech at twice the rate
  const auto& frames = j["frames"];
  ASSERT_EQ(frames.size(), j["frame_count"].get<std::size_t>());
  EXPECT_EQ(frames[0]["keyframe"], true);
  EXPECT_DOUBLE_EQ(frames[10]["time_s"].get<double>(), 0.2);
  const nlohmann::json eyebrow = {{"EYEBROW", 4.0}};
  EXPECT_EQ(frames.back()["expressions"], eyebrow);
}

TEST(PlanCommand, InterpolationDecidesTheFramesFraction) {
  const CliRun smooth = faceanim("plan examples/paper.txt --json --frames");
  const CliRun cosine = faceanim("plan examples/paper.txt --json --frames --interpolation cosine");
  ASSERT_EQ(smooth.code, 0) << smooth.err;
  ASSERT_EQ(cosine.code, 0) << cosine.err;
  const nlohmann::json a = nlohmann::json::parse(smooth.out);
  const nlohmann::json b = nlohmann::json::parse(cosine.out);
  EXPECT_EQ(a["interpolation"], "smooth");
  EXPECT_EQ(b["interpolation"], "cosine");
  ASSERT_EQ(a["frames"].size(), b["frames"].size());
  // Frame 7 (0.28 s) lies 0.6 of the way from the m's release (0.25 s) to the e (0.3 s):
  // smooth reports the normalised time, cosine its shape fraction (2/π)·arccos(1 − u).
  EXPECT_EQ(a["frames"][7]["from"], 2);
  EXPECT_NEAR(a["frames"][7]["s"].get<double>(), 0.6, 1e-6);
  EXPECT_NEAR(b["frames"][7]["s"].get<double>(), 2.0 / 3.141592653589793 * std::acos(1.0 - 0.6), 1e-6);
  EXPECT_NE(faceanim("plan examples/paper.txt --frames --interpolation linear").code, 0);
}

TEST(PlanCommand, AudioTimesTheLettersByTheVoice) {
  const CliRun model = faceanim("plan examples/paper.txt --json");
  const CliRun voice = faceanim("plan examples/paper.txt --json --audio");
  ASSERT_EQ(voice.code, 0) << voice.err;
  const nlohmann::json a = nlohmann::json::parse(model.out), b = nlohmann::json::parse(voice.out);
  ASSERT_EQ(a["keyframes"].size(), b["keyframes"].size());  // the same keys, other times
  EXPECT_NE(a["keyframes"], b["keyframes"]);
  double previous = -1.0;
  for (const auto& k : b["keyframes"]) {
    EXPECT_GE(k["time_s"].get<double>(), previous);
    previous = k["time_s"];
  }
  EXPECT_DOUBLE_EQ(b["keyframes"][1]["time_s"].get<double>(), 0.2);  // "m" as the voice starts
  EXPECT_EQ(faceanim("plan examples/paper.txt --voice tr").code, 1);  // --voice needs --audio
}

TEST(PlanCommand, TableListsKeyframes) {
  const CliRun r = faceanim("plan examples/paper.txt");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("examples/paper.txt: 41 keyframes"));
  // m closes the lips for 50 ms, then releases into the e over the other 50.
  EXPECT_THAT(r.out, HasSubstr("   1    0.200   0.050  m                  1:13     SMILE 3\n"));
  EXPECT_THAT(r.out, HasSubstr("   2    0.250   0.050  m (hold)           1:13     SMILE 3\n"));
  EXPECT_THAT(r.out, HasSubstr("EYEBROW 4, SMILE 2"));
}

TEST(PlanCommand, RejectsBadOptionsAndBadInput) {
  EXPECT_EQ(faceanim("plan examples/paper.txt --fps 0").code, 1);
  EXPECT_EQ(faceanim("plan examples/paper.txt --rate 50").code, 1);
  const CliRun bad = faceanim("plan " + writeFile("bad_plan.txt", "\\b{SMILE 7} a").string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_EQ(bad.out, "");
  EXPECT_THAT(bad.err, HasSubstr("1:10: error: level 7 is out of range: SMILE has degrees 1 to 5"));
}

TEST(CommandLine, UsageErrorsNameTheCommandAndTheFix) {
  // Each is one line in faceanim's form, then where the help is; exit 1, nothing on stdout.
  const std::pair<std::string, std::string> cases[] = {
      {"frob",
       "faceanim: error: unknown command \"frob\"; the commands are say, check, plan, "
       "pose, sheet, info\n"},
      {"sya examples/paper.txt",
       "faceanim: error: unknown command \"sya\" (did you mean "
       "\"say\"?); the commands are say, check, plan, pose, sheet, info\n"},
      {"", "faceanim: error: a command is required: say, check, plan, pose, sheet or info\n"},
      {"say examples/paper.txt -o", "faceanim say: error: --output needs a value\n"},
      {"say examples/paper.txt -o out --threds 2",
       "faceanim say: error: unknown option --threds (did you mean \"--threads\"?)\n"},
      {"say examples/paper.txt -o out --format tiff",
       "faceanim say: error: --format must be one of png, exr, not \"tiff\"\n"},
      {"check examples/paper.txt examples/paper.txt",
       "faceanim check: error: unexpected argument \"examples/paper.txt\"\n"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    const CliRun r = faceanim(args);
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.out, "");
    const std::string command = message.substr(0, message.find(':'));
    EXPECT_EQ(r.err, message + "Run '" + command + " --help' for the options.\n");
  }
  // --help and --version still print to stdout and exit 0.
  EXPECT_EQ(faceanim("--version").code, 0);
  const CliRun help = faceanim("say --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_THAT(help.out, HasSubstr("--voice-file"));
}

TEST(CheckCommand, ValidFileExitsZero) {
  const CliRun r = faceanim("check examples/paper.txt");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "examples/paper.txt: ok: 30 letters, 3 pauses, 4 expression changes, 0 warnings\n");
  EXPECT_EQ(r.err, "");
}

TEST(CheckCommand, BadFileExitsOneWithEveryMessage) {
  const fs::path p = writeFile("bad.txt", "\\b{SMLE 2} merhaba\nnasılsın \\b{EYEBROW 9}\ng\xfcn\n");
  const CliRun r = faceanim("check " + p.string());
  EXPECT_EQ(r.code, 1);
  const std::string f = p.string();
  EXPECT_EQ(r.err,
            f + ":1:4: error: unknown expression \"SMLE\" (did you mean \"SMILE\"?)\n"
                "  \\b{SMLE 2} merhaba\n"
                "     ^~~~\n" +
            f + ":2:21: error: level 9 is out of range: EYEBROW has degrees 1 to 5\n"
                "  nasılsın \\b{EYEBROW 9}\n"
                "                      ^\n" +
            f + ":3:2: error: invalid UTF-8 at byte offset 45 (0xFC); save the file as UTF-8\n"
                "  g\uFFFDn\n"
                "   ^\n" +
            f + ": 3 errors, 0 warnings\n");
}

TEST(CheckCommand, WarningsAloneExitZero) {
  const CliRun r = faceanim("check " + writeFile("warn.txt", "taxi \\e{FEAR 1}").string());
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.err, HasSubstr(":1:3: warning: 'x' is not a Turkish letter; it is read as 'ks'"));
  EXPECT_THAT(r.err, HasSubstr(":1:6: warning: FEAR is not active here"));
  EXPECT_THAT(r.out, HasSubstr(": ok: 5 letters, 0 pauses, 0 expression changes, 2 warnings"));
}

TEST(CheckCommand, RepeatedWarningsAreCappedAndLongLinesCut) {
  // 16 KiB of q on one line once wrote 404 MB to stderr (every warning echoed the line).
  const CliRun r = faceanim("check " + writeFile("q.txt", std::string(16384, 'q')).string());
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.out, HasSubstr(": ok: 16384 letters, 0 pauses, 0 expression changes, 16384 warnings"));
  EXPECT_THAT(r.err, HasSubstr("q.txt: note: \u2026 and 16,364 more warnings like this\n"));
  EXPECT_LT(r.err.size(), 8192u);
}

TEST(CheckCommand, BidiAndControlCharactersAreEscaped) {
  const CliRun r = faceanim("check " + writeFile("bidi.txt", "abc \u202E} \x1b[31m").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err.find("\u202E"), std::string::npos);
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos);
  // The caret under the '}' counts the escape's 8 columns.
  EXPECT_THAT(r.err, HasSubstr("\n  abc <U+202E>} <U+001B>[31m\n" + std::string(14, ' ') + "^\n"));
}

TEST(CheckCommand, MissingFileExitsTwo) {
  const CliRun r = faceanim("check /nonexistent/input.txt");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "faceanim: error: cannot read /nonexistent/input.txt: no such file\n");
}

TEST(CheckCommand, BinaryAndEmptyFiles) {
  const CliRun bin = faceanim("check " + writeFile("x.bin", std::string("ab\0cd", 5)).string());
  EXPECT_EQ(bin.code, 1);
  EXPECT_THAT(bin.err, HasSubstr("error: this is a binary file, not text (a NUL byte at byte offset 2)"));
  const CliRun empty = faceanim("check " + writeFile("empty.txt", "").string());
  EXPECT_EQ(empty.code, 1);
  EXPECT_THAT(empty.err, HasSubstr("empty.txt:1:1: error: file is empty: there is nothing to say"));
}

TEST(CheckCommand, ExpressionDatabaseOverrideAndItsErrors) {
  const fs::path db = writeFile("expr.toml",
                                "version = 1\n[WINK]\ndescription = \"w\"\ndegrees = 2\n"
                                "[WINK.min]\n[WINK.max]\norbicularis_oculi_l = 0.8\n");
  const CliRun ok = faceanim("check --expressions " + db.string() + " " +
                          writeFile("wink.txt", "\\b{wink 2}selam").string());
  EXPECT_EQ(ok.code, 0) << ok.err;
  const CliRun unknown = faceanim("check --expressions " + db.string() + " examples/paper.txt");
  EXPECT_EQ(unknown.code, 1);
  EXPECT_THAT(unknown.err, HasSubstr("examples/paper.txt:1:4: error: unknown expression \"SMILE\"; the expressions are WINK"));
  const fs::path bad = writeFile("bad.toml", "version = 1\n[WINK]\ndegres = 2\n");
  const CliRun r = faceanim("check --expressions " + bad.string() + " examples/paper.txt");
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr(bad.string() + ":3:1: error: unknown key \"degres\" in [WINK] (did you mean \"degrees\"?)"));
}

}  // namespace
