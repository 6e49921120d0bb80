// End-to-end tests of `plan --cues` and `say --cues`: Rhubarb Lip Sync's TSV and JSON
// mouth cues (docs/cues.md), checked as a consumer of Rhubarb's output reads them.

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
#include <vector>

#include "run.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using e2e::kBin;
using e2e::kSource;
using CliRun = e2e::Run;
const auto& slurp = e2e::readBytes;

fs::path tmp(const std::string& name) {
  return e2e::testDir("faceanim_cues_e2e") / name;
}

/// Runs faceanim with `args` (already shell-quoted) from the source root.
CliRun faceanim(const std::string& args) {
  return e2e::faceanim(args, e2e::testDir("faceanim_cues_e2e"));
}

/// Checks Rhubarb's JSON: its fields, cues sorted and contiguous from 0 to the duration,
/// shapes A-H and X, X first and last; returns the cues' values.
std::string checkJson(const nlohmann::json& j, double durationSec) {
  EXPECT_TRUE(j["metadata"].contains("soundFile"));
  EXPECT_NEAR(j["metadata"]["duration"].get<double>(), durationSec, 0.005 + 1e-9);
  const nlohmann::json& cues = j["mouthCues"];
  std::string values;
  double at = 0.0;
  for (const nlohmann::json& c : cues) {
    EXPECT_EQ(c.size(), 3u);
    EXPECT_DOUBLE_EQ(c["start"].get<double>(), at);
    EXPECT_LT(c["start"].get<double>(), c["end"].get<double>());
    at = c["end"].get<double>();
    values += c["value"].get<std::string>();
  }
  EXPECT_DOUBLE_EQ(at, j["metadata"]["duration"].get<double>());
  EXPECT_EQ(values.find_first_not_of("ABCDEFGHX"), std::string::npos) << values;
  EXPECT_EQ(values.front(), 'X');
  EXPECT_EQ(values.back(), 'X');
  return values;
}

TEST(PlanCues, JsonAndTsvOfThePaperExample) {
  const fs::path json = tmp("paper.json");
  const fs::path tsv = tmp("paper.tsv");
  const fs::path plan = tmp("plan.json");
  ASSERT_EQ(faceanim("plan examples/paper.txt --cues " + json.string()).code, 0);
  ASSERT_EQ(faceanim("plan examples/paper.txt --cues " + tsv.string()).code, 0);
  ASSERT_EQ(std::system(("cd '" + kSource.string() + "' && " + kBin + " plan examples/paper.txt --json >" +
                         plan.string()).c_str()),
            0);
  const double duration = nlohmann::json::parse(slurp(plan))["duration_s"];
  const nlohmann::json j = nlohmann::json::parse(slurp(json));
  const std::string values = checkJson(j, duration);
  EXPECT_GT(values.size(), 10u);
  EXPECT_EQ(j["metadata"]["soundFile"], "");  // plan makes no audio
  // The TSV: the same cue starts, then the end with X.
  std::istringstream lines(slurp(tsv));
  std::string line;
  std::size_t n = 0;
  while (std::getline(lines, line)) {
    const std::size_t tab = line.find('\t');
    ASSERT_NE(tab, std::string::npos) << line;
    EXPECT_EQ(line.size(), tab + 2) << line;
    const double t = std::stod(line.substr(0, tab));
    if (n < j["mouthCues"].size()) {
      EXPECT_DOUBLE_EQ(t, j["mouthCues"][n]["start"].get<double>());
      EXPECT_EQ(line.substr(tab + 1), j["mouthCues"][n]["value"].get<std::string>());
    } else {
      EXPECT_DOUBLE_EQ(t, j["metadata"]["duration"].get<double>());
      EXPECT_EQ(line.substr(tab + 1), "X");
    }
    ++n;
  }
  EXPECT_EQ(n, j["mouthCues"].size() + 1);
}

TEST(PlanCues, AnotherExtensionIsAUsageError) {
  const fs::path bad = tmp("cues.txt");
  const CliRun r = faceanim("plan examples/paper.txt --cues " + bad.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr(".tsv, .json or .dat"));
  EXPECT_FALSE(fs::exists(bad));
}

TEST(PlanCues, DatNumbersTheFramesAtTheFps) {
  const fs::path dat = tmp("plan_cues.dat");
  const fs::path json = tmp("plan_cues_for_dat.json");
  ASSERT_EQ(faceanim("plan examples/paper.txt --fps 30 --cues " + dat.string()).code, 0);
  ASSERT_EQ(faceanim("plan examples/paper.txt --fps 30 --cues " + json.string()).code, 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(json));
  std::istringstream in(slurp(dat));
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "MohoSwitch1");
  // Every JSON cue whose frame is new appears at 1 + floor(30 · start), in order.
  std::vector<std::string> expected;
  int last = 0;
  for (const auto& c : j["mouthCues"]) {
    const int frame = 1 + static_cast<int>(std::floor(30.0 * std::round(c["start"].get<double>() * 100.0) / 100.0 + 1e-9));
    if (frame == last) continue;
    expected.push_back(std::to_string(frame) + " " + c["value"].get<std::string>());
    last = frame;
  }
  std::vector<std::string> got;
  while (std::getline(in, line)) got.push_back(line);
  ASSERT_EQ(got.size(), expected.size() + 1);
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(got[i], expected[i]) << i;
  const int end = 1 + static_cast<int>(std::floor(30.0 * j["metadata"]["duration"].get<double>() + 1e-9));
  EXPECT_EQ(got.back(), std::to_string(end == last ? end + 1 : end) + " X");
}

TEST(SayCues, CoverTheWholeTextWithFrames) {
  const fs::path dir = tmp("say");
  const fs::path json = tmp("say_cues.json");
  const fs::path plan = tmp("say_plan.json");
  fs::remove_all(dir);
  ASSERT_EQ(faceanim("say examples/paper.txt -o " + dir.string() +
                     " --size 32x24 --spp 1 --frames 1-2 --quiet --cues " + json.string())
                .code,
            0);
  const nlohmann::json timing = nlohmann::json::parse(slurp(dir / "timing.json"));
  const nlohmann::json j = nlohmann::json::parse(slurp(json));
  checkJson(j, timing["duration_s"].get<double>());
  // The same cues as plan's for the same text.
  ASSERT_EQ(faceanim("plan examples/paper.txt --cues " + plan.string()).code, 0);
  EXPECT_EQ(j, nlohmann::json::parse(slurp(plan)));
  // A bad extension stops say before it renders anything.
  const fs::path dir2 = tmp("say2");
  fs::remove_all(dir2);
  const CliRun r = faceanim("say examples/paper.txt -o " + dir2.string() + " --quiet --cues " + tmp("c.xml").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_FALSE(fs::exists(dir2 / "timing.json"));
  fs::remove_all(fs::temp_directory_path() / ("faceanim_cues_e2e_" + std::to_string(::getpid())));
}

}  // namespace
