// End-to-end tests of `faceanim say` and `faceanim sheet` on the paper's example, at
// 64x48 and 1 sample per pixel so that the sanitizer build stays fast.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "run.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using e2e::kBin;
using e2e::kSource;
using e2e::readBytes;
using RunResult = e2e::Run;
const std::string kSmall = " --size 64x48 --spp 1 --quiet";

/// Runs faceanim with `args` (a shell-quoted string).
RunResult faceanim(const std::string& args) {
  return e2e::faceanim(args, e2e::testDir("faceanim_say_run"));
}

nlohmann::json readJson(const fs::path& p) { return nlohmann::json::parse(readBytes(p)); }

std::vector<std::string> listDir(const fs::path& dir) {
  std::vector<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class Say : public ::testing::Test {
 protected:
  static fs::path tmp(const std::string& name) {
    return fs::temp_directory_path() / ("faceanim_e2e_" + std::to_string(::getpid()) + "_" + name);
  }
  /// One full run of the paper's example, shared by the tests that only read it.
  static const fs::path& full() {
    static const fs::path dir = [] {
      const fs::path d = tmp("full");
      fs::remove_all(d);
      const RunResult r = faceanim("say " + (kSource / "examples/paper.txt").string() + " -o " + d.string() + kSmall);
      EXPECT_EQ(r.code, 0) << r.err;
      return d;
    }();
    return dir;
  }
  static void TearDownTestSuite() { fs::remove_all(tmp("full")); }
  std::string paper() const { return (kSource / "examples/paper.txt").string(); }
};

TEST_F(Say, FrameCountMatchesDurationTimesFps) {
  const nlohmann::json t = readJson(full() / "timing.json");
  const int count = t["frame_count"];
  const double duration = t["duration_s"];
  EXPECT_EQ(t["version"], 2);
  EXPECT_EQ(t["fps"], 25.0);
  EXPECT_EQ(count, static_cast<int>(std::floor(duration * 25.0 + 1e-9)) + 1);
  EXPECT_GT(duration, 2.0);
  EXPECT_LT(duration, 8.0);
  ASSERT_EQ(t["frames"].size(), static_cast<size_t>(count));
  int frames = 0;
  for (const std::string& n : listDir(full())) frames += n.rfind("frame_", 0) == 0 && n.size() == 15;
  EXPECT_EQ(frames, count);
  // Nothing but frames and the sidecar: no temporaries, no run record.
  EXPECT_EQ(listDir(full()).size(), static_cast<size_t>(count) + 1);
  for (int i = 0; i < count; ++i) {
    const auto& f = t["frames"][static_cast<size_t>(i)];
    EXPECT_EQ(f["index"], i + 1);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", i + 1);
    EXPECT_EQ(f["file"], name);
    EXPECT_NEAR(f["time_s"].get<double>(), i / 25.0, 1e-6);
    for (const char* key : {"letter", "source", "keyframe", "expressions", "jaw_deg", "blink", "gaze", "head", "tongue"})
      EXPECT_TRUE(f.contains(key)) << key;
    for (const char* key : {"yaw_deg", "pitch_deg"}) EXPECT_TRUE(f["gaze"].contains(key)) << key;
    for (const char* key : {"yaw_deg", "pitch_deg", "roll_deg"}) EXPECT_TRUE(f["head"].contains(key)) << key;
    for (const char* key : {"tip", "back"}) EXPECT_TRUE(f["tongue"].contains(key)) << key;
  }
}

TEST_F(Say, ExpressionDegreesFollowTheTags) {
  const nlohmann::json t = readJson(full() / "timing.json");
  // The paper: SMILE 3 for line 1; SMILE 2 with EYEBROW 4 for line 2 ("yeni araban
  // nasıl?"); SMILE off at the end with EYEBROW still 4.
  bool sawLine1 = false;
  bool sawLine2 = false;
  for (const auto& f : t["frames"]) {
    const std::string src = f["source"];
    if (src.empty() || f["kind"] != "letter") continue;
    const auto& ex = f["expressions"];
    // Past the 0.3 s ramps: line 1 after its first letters, line 2 from "raban" on.
    const int column = std::stoi(src.substr(src.find(':') + 1));
    if (src.rfind("1:", 0) == 0 && f["time_s"].get<double>() >= 0.6) {
      sawLine1 = true;
      EXPECT_DOUBLE_EQ(ex.value("SMILE", 0.0), 3.0) << src;
      EXPECT_FALSE(ex.contains("EYEBROW")) << src;
    } else if (src.rfind("2:", 0) == 0 && column >= 21) {
      sawLine2 = true;
      EXPECT_NEAR(ex.value("SMILE", 0.0), 2.0, 1e-9) << src;
      EXPECT_NEAR(ex.value("EYEBROW", 0.0), 4.0, 1e-9) << src;
    }
  }
  EXPECT_TRUE(sawLine1);
  EXPECT_TRUE(sawLine2);
  const auto& last = t["frames"].back()["expressions"];
  EXPECT_FALSE(last.contains("SMILE"));
  EXPECT_DOUBLE_EQ(last.value("EYEBROW", 0.0), 4.0);
  // The first letter, m, is closed lips.
  bool sawM = false;
  for (const auto& f : t["frames"])
    if (f["letter"] == "m" && f["source"] == "1:13") {
      sawM = true;
      EXPECT_EQ(f["shape"], "closed");
    }
  EXPECT_TRUE(sawM);
}

TEST_F(Say, FrameRangeGivesTheSameBytesAsTheFullRun) {
  const fs::path d = tmp("range");
  fs::remove_all(d);
  const RunResult r = faceanim("say " + paper() + " -o " + d.string() + kSmall + " --frames 5-8 --threads 1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(listDir(d), (std::vector<std::string>{"frame_00005.png", "frame_00006.png", "frame_00007.png",
                                                  "frame_00008.png", "timing.json"}));
  for (int i = 5; i <= 8; ++i) {
    const std::string n = "frame_0000" + std::to_string(i) + ".png";
    EXPECT_TRUE(readBytes(d / n) == readBytes(full() / n)) << n << " differs from the full run's";
  }
  EXPECT_EQ(readJson(d / "timing.json")["frames"], readJson(full() / "timing.json")["frames"]);
  EXPECT_THAT(faceanim("say " + paper() + " -o " + tmp("badrange").string() + kSmall + " --frames 9-5").err,
              HasSubstr("--frames 9-5"));
  // The progress and final lines count the frames this run renders, not the text's.
  const RunResult loud = faceanim("say " + paper() + " -o " + d.string() + " --size 64x48 --spp 1 --frames 1-3 --overwrite");
  ASSERT_EQ(loud.code, 0) << loud.err;
  EXPECT_THAT(loud.err, HasSubstr("rendering 3 of 106 frames"));
  EXPECT_THAT(loud.err, HasSubstr("faceanim: 3 frames in "));
  EXPECT_THAT(loud.err, HasSubstr("timing.json and 3 frames (frame_%05d.png; the text has 106)"));
  fs::remove_all(d);
}

TEST_F(Say, RefusesAnEarlierRunUnlessOverwrite) {
  const fs::path d = tmp("refuse");
  fs::remove_all(d);
  ASSERT_EQ(faceanim("say " + paper() + " -o " + d.string() + kSmall + " --frames 1-3").code, 0);
  std::ofstream(d / "mine.txt") << "not faceanim's";
  const RunResult again = faceanim("say " + paper() + " -o " + d.string() + kSmall + " --frames 1-3");
  EXPECT_EQ(again.code, 1);
  EXPECT_THAT(again.err, HasSubstr("holds 3 frames of an earlier run"));
  EXPECT_THAT(again.err, HasSubstr("--overwrite"));
  const RunResult over = faceanim("say " + paper() + " -o " + d.string() + kSmall + " --frames 2-2 --overwrite");
  EXPECT_EQ(over.code, 0) << over.err;
  EXPECT_EQ(listDir(d), (std::vector<std::string>{"frame_00002.png", "mine.txt", "timing.json"}));
  fs::remove_all(d);
}

TEST_F(Say, ResumeCompletesAPartialRun) {
  const fs::path d = tmp("resume");
  fs::remove_all(d);
  fs::copy(full(), d);
  fs::remove(d / "frame_00003.png");
  fs::remove(d / "frame_00010.png");
  std::ofstream(d / "frame_00004.png.tmp") << "half a frame";
  const auto t4 = fs::last_write_time(d / "frame_00001.png");
  const RunResult r = faceanim("say " + paper() + " -o " + d.string() + kSmall + " --resume");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(listDir(d), listDir(full()));
  for (const std::string& n : listDir(full()))
    EXPECT_TRUE(readBytes(d / n) == readBytes(full() / n)) << n << " differs from the full run's";
  EXPECT_EQ(fs::last_write_time(d / "frame_00001.png"), t4);  // not rendered again
  // Other settings: refused, naming them.
  const RunResult other = faceanim("say " + paper() + " -o " + d.string() + " --size 32x24 --spp 1 --quiet --resume");
  EXPECT_EQ(other.code, 1);
  EXPECT_THAT(other.err, HasSubstr("width: was 64, now 32"));
  fs::remove_all(d);
}

TEST_F(Say, InterruptLeavesOnlyCompleteFramesAndResumeFinishes) {
  const fs::path d = tmp("interrupt");
  fs::remove_all(d);
  const std::string args = "say " + paper() + " -o " + d.string() + " --size 96x72 --spp 2 --quiet --threads 1";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec " + kBin + " " + args + " 2>/dev/null").c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait for the first frame, then stop the run.
  for (int i = 0; i < 6000 && !fs::exists(d / "frame_00002.png"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  const int code = WEXITSTATUS(status);
  if (code == 0) GTEST_SKIP() << "the run finished before the signal";
  EXPECT_EQ(code, 130);
  int frames = 0;
  for (const std::string& n : listDir(d)) {
    EXPECT_EQ(n.find(".tmp"), std::string::npos) << n;
    EXPECT_NE(n, "timing.json");
    frames += n.rfind("frame_", 0) == 0;
  }
  EXPECT_GE(frames, 1);
  const RunResult again = faceanim(args);
  EXPECT_EQ(again.code, 1);  // an earlier run is there
  const RunResult resumed = faceanim(args + " --resume");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  const nlohmann::json t = readJson(d / "timing.json");
  EXPECT_EQ(listDir(d).size(), t["frame_count"].get<size_t>() + 1);
  fs::remove_all(d);
}

TEST_F(Say, BadInputLeavesNothingBehind) {
  const fs::path d = tmp("bad");
  fs::remove_all(d);
  const fs::path input = tmp("bad.txt");
  std::ofstream(input) << "\\b{SMLE 3} merhaba\n";
  const RunResult r = faceanim("say " + input.string() + " -o " + d.string() + kSmall);
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr(":1:4: error:"));
  EXPECT_THAT(r.err, HasSubstr("SMILE"));
  EXPECT_FALSE(fs::exists(d));
  fs::remove(input);
}

/// The mouth of an OBJ written by `pose --export-obj`: the skin object's lips-material
/// vertices below the nose. Returns {width, central lip gap} in mm.
std::pair<float, float> objMouth(const fs::path& obj) {
  std::ifstream in(obj);
  std::vector<std::array<float, 3>> v;
  std::set<size_t> lips;
  std::string line, object, material;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "o") ls >> object;
    if (tag == "usemtl") ls >> material;
    if (tag == "v") {
      std::array<float, 3> p{};
      ls >> p[0] >> p[1] >> p[2];
      v.push_back(p);
    }
    if (tag == "f" && object == "skin" && material == "lips") {
      std::string corner;
      while (ls >> corner) lips.insert(std::stoul(corner.substr(0, corner.find('/'))) - 1);
    }
  }
  float xMin = 1e9f, xMax = -1e9f;
  std::vector<std::array<float, 3>> mid;
  for (size_t i : lips) {
    const auto& p = v[i];
    if (p[1] > -45.0f || std::abs(p[0]) > 35.0f) continue;
    xMin = std::min(xMin, p[0]);
    xMax = std::max(xMax, p[0]);
    if (std::abs(p[0]) < 2.0f) mid.push_back(p);
  }
  // The central gap: the largest vertical step between neighbouring midline lip points
  // that face forward (the inner lip surfaces sit further back).
  std::sort(mid.begin(), mid.end(), [](const auto& a, const auto& b) { return a[1] > b[1]; });
  float gap = 0.0f;
  for (size_t i = 1; i < mid.size(); ++i) gap = std::max(gap, mid[i - 1][1] - mid[i][1]);
  return {xMax - xMin, gap};
}

TEST_F(Say, PoseLetterExportsTheLetterShape) {
  std::map<std::string, std::pair<float, float>> mouth;
  for (const char* letter : {"a", "u", "m", "İ"}) {
    const fs::path obj = tmp(std::string("pose_") + (letter[0] == 'a' ? "a" : letter[0] == 'u' ? "u" : letter[0] == 'm' ? "m" : "i") + ".obj");
    const RunResult r = faceanim(std::string("pose --letter ") + letter + " --export-obj " + obj.string());
    ASSERT_EQ(r.code, 0) << r.err;
    mouth[letter] = objMouth(obj);
    fs::remove(obj);
    fs::remove(fs::path(obj).replace_extension(".mtl"));
  }
  EXPECT_LT(mouth["u"].first, mouth["a"].first - 3.0f);   // round is narrower
  EXPECT_GT(mouth["İ"].first, mouth["u"].first + 3.0f);   // İ is read as i: spread
  EXPECT_GT(mouth["a"].second, mouth["m"].second + 5.0f); // a opens, m stays closed
  const RunResult bad = faceanim("pose --letter ğ --export-obj " + tmp("g.obj").string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.err, HasSubstr("no mouth shape of its own"));
}

/// The mean of each object's vertices in an OBJ written by `pose --export-obj`, and the
/// lowest skin vertex (the bottom cut under the shoulders).
std::map<std::string, std::array<float, 3>> objCentres(const fs::path& obj) {
  std::ifstream in(obj);
  std::map<std::string, std::array<float, 4>> sum;
  std::string line, object;
  std::array<float, 4> lowest{0.0f, 1e9f, 0.0f, 1.0f};
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "o") ls >> object;
    if (tag == "v") {
      std::array<float, 3> p{};
      ls >> p[0] >> p[1] >> p[2];
      auto& s = sum[object];
      for (int k = 0; k < 3; ++k) s[k] += p[k];
      s[3] += 1.0f;
      if (object == "skin" && p[1] < lowest[1]) lowest = {p[0], p[1], p[2], 1.0f};
    }
  }
  sum["skin_lowest"] = lowest;
  std::map<std::string, std::array<float, 3>> out;
  for (const auto& [name, s] : sum) out[name] = {s[0] / s[3], s[1] / s[3], s[2] / s[3]};
  return out;
}

TEST_F(Say, PoseHeadTurnsTheHeadAndKeepsTheShoulders) {
  std::map<std::string, std::map<std::string, std::array<float, 3>>> c;
  int run = 0;
  for (const char* head : {"0,0,0", "10,0,0", "0,-8,0"}) {
    const fs::path obj = tmp("head_" + std::to_string(run++) + ".obj");
    const RunResult r = faceanim(std::string("pose --head ") + head + " --export-obj " + obj.string());
    ASSERT_EQ(r.code, 0) << r.err;
    c[head] = objCentres(obj);
    fs::remove(obj);
    fs::remove(fs::path(obj).replace_extension(".mtl"));
  }
  // A turn to the viewer's right carries the teeth and eyes right (they sit ~80 mm in
  // front of the neck's pivot); a nod takes them down; the bottom cut stays.
  for (const char* part : {"upper_teeth", "lower_teeth", "eye_r", "eye_l"}) {
    EXPECT_GT(c["10,0,0"][part][0], c["0,0,0"][part][0] + 8.0f) << part;
    EXPECT_LT(c["0,-8,0"][part][1], c["0,0,0"][part][1] - 5.0f) << part;
  }
  for (const char* head : {"10,0,0", "0,-8,0"})
    for (int k = 0; k < 3; ++k) EXPECT_EQ(c[head]["skin_lowest"][k], c["0,0,0"]["skin_lowest"][k]) << head;
  const RunResult two = faceanim("pose --head 8,-6 --export-obj " + tmp("h.obj").string());
  EXPECT_EQ(two.code, 1);
  EXPECT_THAT(two.err, HasSubstr("--head: error: expected YAW,PITCH,ROLL in degrees, got '8,-6'"));
  const RunResult far = faceanim("pose --head 25,0,0 --export-obj " + tmp("h.obj").string());
  EXPECT_EQ(far.code, 1);
  EXPECT_THAT(far.err, HasSubstr("--head: error: 25,0,0 is outside ±20 degrees"));
}

TEST_F(Say, SheetShowsEveryShape) {
  const fs::path out = tmp("sheet.png");
  const RunResult r = faceanim("sheet -o " + out.string() + " --size 48x36 --spp 1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(fs::file_size(out), 1000u);
  // 19 shapes; 8 expressions at 3 degrees, and SMILE, ANGER, SURPRISE on a, o and b.
  EXPECT_THAT(r.err, HasSubstr("19 letter shapes, 33 expression tiles"));
  fs::remove(out);
}

}  // namespace

TEST_F(Say, AudioIsSaidByEspeakAndTimesTheMouth) {
  const fs::path a = tmp("audio_a"), b = tmp("audio_b");
  fs::remove_all(a);
  fs::remove_all(b);
  ASSERT_EQ(faceanim("say " + paper() + " -o " + a.string() + kSmall + " --audio --frames 1-2").code, 0);
  ASSERT_EQ(faceanim("say " + paper() + " -o " + b.string() + kSmall + " --audio --frames 1-2").code, 0);
  // The same text gives the same audio in every run, and the sidecar describes it.
  const std::string wav = readBytes(a / "speech.wav");
  ASSERT_GT(wav.size(), 44u + 22050u);  // a header and more than half a second of speech
  EXPECT_EQ(wav.substr(0, 4), "RIFF");
  EXPECT_EQ(wav.substr(8, 4), "WAVE");
  EXPECT_TRUE(wav == readBytes(b / "speech.wav"));
  const nlohmann::json t = readJson(a / "timing.json");
  const nlohmann::json& audio = t["audio"];
  EXPECT_EQ(audio["file"], "speech.wav");
  EXPECT_EQ(audio["voice"], "tr");
  const int rate = audio["sample_rate"];
  const double seconds = audio["duration_s"];
  EXPECT_NEAR(seconds, static_cast<double>(wav.size() - 44) / 2.0 / rate, 0.01);
  EXPECT_NEAR(audio["offset_s"].get<double>(), 0.2, 1e-9);
  // The audio lasts exactly as long as the frames (frame_count / fps, the speech padded
  // with silence), and the voice (not the timing model) placed the letters: the
  // timelines differ, and the mouth speaks while the voice does.
  EXPECT_NEAR(seconds, t["frame_count"].get<double>() / t["fps"].get<double>(), 1e-9);
  EXPECT_GE(seconds, t["duration_s"].get<double>());
  EXPECT_NE(t["frames"], readJson(full() / "timing.json")["frames"]);
  double firstLetter = -1.0, lastLetter = 0.0;
  for (const auto& f : t["frames"]) {
    if (f["kind"] != "letter") continue;
    if (firstLetter < 0.0) firstLetter = f["time_s"];
    lastLetter = f["time_s"];
  }
  EXPECT_GE(firstLetter, 0.0);
  EXPECT_LT(firstLetter, 0.3);
  EXPECT_GT(lastLetter, 0.7 * seconds);
  EXPECT_LT(lastLetter, seconds);
  // Without --audio the same folder is a different run: --resume refuses, --overwrite
  // also removes the audio.
  EXPECT_THAT(faceanim("say " + paper() + " -o " + a.string() + kSmall + " --resume").err, HasSubstr("audio"));
  ASSERT_EQ(faceanim("say " + paper() + " -o " + a.string() + kSmall + " --overwrite --frames 1-1").code, 0);
  EXPECT_FALSE(fs::exists(a / "speech.wav"));
  EXPECT_FALSE(readJson(a / "timing.json").contains("audio"));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_F(Say, AnUnknownVoiceIsABadInput) {
  const fs::path d = tmp("voice");
  fs::remove_all(d);
  const RunResult r = faceanim("say " + paper() + " -o " + d.string() + kSmall + " --audio --voice nope");
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("no voice \"nope\""));
  EXPECT_FALSE(fs::exists(d));
  EXPECT_EQ(faceanim("say " + paper() + " -o " + d.string() + kSmall + " --voice tr+f3").code, 1);
}

TEST_F(Say, RateSpeaksFasterAndIsARunSetting) {
  const fs::path d = tmp("rate");
  fs::remove_all(d);
  ASSERT_EQ(faceanim("say " + paper() + " -o " + d.string() + kSmall + " --rate 2 --frames 1-1").code, 0);
  const nlohmann::json fast = readJson(d / "timing.json");
  const double full = readJson(Say::full() / "timing.json")["duration_s"];
  // The speech takes half as long; the lead-in and the tail (0.6 s) do not change.
  EXPECT_NEAR(fast["duration_s"].get<double>() - 0.6, 0.5 * (full - 0.6), 0.05);
  EXPECT_EQ(fast["settings"]["rate"], 2.0);
  EXPECT_THAT(faceanim("say " + paper() + " -o " + d.string() + kSmall + " --resume").err, HasSubstr("rate"));
  const RunResult bad = faceanim("say " + paper() + " -o " + tmp("badrate").string() + kSmall + " --rate 20");
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.err, HasSubstr("--rate must be a number from 0.1 to 10, not \"20\""));
  EXPECT_FALSE(fs::exists(tmp("badrate")));
  fs::remove_all(d);
}

TEST_F(Say, PreviewIsOneSampleWithoutOcclusionAndARunSetting) {
  const fs::path d = tmp("preview");
  fs::remove_all(d);
  const std::string small = " --size 64x48 --quiet --frames 1-1";
  const RunResult r = faceanim("say " + paper() + " -o " + d.string() + small + " --preview");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json preview = readJson(d / "timing.json");
  EXPECT_EQ(preview["settings"]["preview"], true);
  EXPECT_EQ(preview["settings"]["spp"], 1);
  // One sample as the full run has, but no ambient occlusion: other pixels.
  EXPECT_FALSE(readBytes(d / "frame_00001.png") == readBytes(Say::full() / "frame_00001.png"));
  // A full-quality run does not resume a preview, and says why.
  const RunResult resumed = faceanim("say " + paper() + " -o " + d.string() + small + " --spp 1 --resume");
  EXPECT_EQ(resumed.code, 1);
  EXPECT_THAT(resumed.err, HasSubstr("preview"));
  // An explicit --spp wins over the preview's one sample.
  fs::remove_all(d);
  ASSERT_EQ(faceanim("say " + paper() + " -o " + d.string() + small + " --preview --spp 2").code, 0);
  EXPECT_EQ(readJson(d / "timing.json")["settings"]["spp"], 2);
  fs::remove_all(d);
}

namespace {

/// The blinks of a sidecar: how many start (blink rises from 0) and the blink of every frame.
struct Blinks {
  int count = 0;
  std::vector<double> values;
};

Blinks blinksOf(const nlohmann::json& timing) {
  Blinks b;
  double prev = 0.0;
  for (const auto& f : timing["frames"]) {
    const double v = f["blink"];
    b.count += prev == 0.0 && v > 0.0;
    b.values.push_back(v);
    prev = v;
  }
  return b;
}

TEST_F(Say, TheFaceBlinksLooksAboutAndMovesItsHeadBySeed) {
  // One rendered frame each: the sidecar holds every frame's motion.
  const std::string minute = (kSource / "tests/e2e/data/one_minute.txt").string();
  const fs::path a = tmp("seed1"), b = tmp("seed1again"), c = tmp("seed2"), still = tmp("still");
  for (const fs::path& d : {a, b, c, still}) fs::remove_all(d);
  ASSERT_EQ(faceanim("say " + minute + " -o " + a.string() + kSmall + " --frames 1-1").code, 0);
  ASSERT_EQ(faceanim("say " + minute + " -o " + b.string() + kSmall + " --frames 1-1 --seed 1").code, 0);
  ASSERT_EQ(faceanim("say " + minute + " -o " + c.string() + kSmall + " --frames 1-1 --seed 2").code, 0);
  ASSERT_EQ(faceanim("say " + minute + " -o " + still.string() + kSmall + " --frames 1-1 --still").code, 0);
  // The default seed is 1: the same bytes.
  EXPECT_EQ(readBytes(a / "timing.json"), readBytes(b / "timing.json"));
  EXPECT_EQ(readBytes(a / "frame_00001.png"), readBytes(b / "frame_00001.png"));
  const nlohmann::json ta = readJson(a / "timing.json");
  const nlohmann::json tc = readJson(c / "timing.json");
  const nlohmann::json ts = readJson(still / "timing.json");
  EXPECT_EQ(ta["settings"]["seed"], 1);
  EXPECT_EQ(ta["settings"]["still"], false);
  EXPECT_EQ(tc["settings"]["seed"], 2);
  EXPECT_EQ(ts["settings"]["still"], true);
  // About a minute at 15-35 blinks a minute; another seed blinks elsewhere.
  const double minutes = ta["duration_s"].get<double>() / 60.0;
  const Blinks ba = blinksOf(ta), bc = blinksOf(tc);
  EXPECT_GE(ba.count / minutes, 15.0);
  EXPECT_LE(ba.count / minutes, 35.0);
  EXPECT_GE(bc.count / minutes, 15.0);
  EXPECT_LE(bc.count / minutes, 35.0);
  EXPECT_NE(ba.values, bc.values);
  double maxBlink = 0.0, maxHead = 0.0, maxGaze = 0.0;
  for (const auto& f : ta["frames"]) {
    maxBlink = std::max(maxBlink, f["blink"].get<double>());
    for (const char* k : {"yaw_deg", "pitch_deg", "roll_deg"}) maxHead = std::max(maxHead, std::abs(f["head"][k].get<double>()));
    for (const char* k : {"yaw_deg", "pitch_deg"}) maxGaze = std::max(maxGaze, std::abs(f["gaze"][k].get<double>()));
  }
  EXPECT_EQ(maxBlink, 1.0);
  EXPECT_GT(maxHead, 0.5);
  EXPECT_LE(maxHead, 6.0);
  EXPECT_GT(maxGaze, 3.0);
  // --still: the text's motion only; the mouth is the same.
  ASSERT_EQ(ts["frames"].size(), ta["frames"].size());
  for (size_t i = 0; i < ts["frames"].size(); ++i) {
    const auto& f = ts["frames"][i];
    ASSERT_EQ(f["blink"], 0.0);
    ASSERT_EQ(f["gaze"], (nlohmann::json{{"yaw_deg", 0.0}, {"pitch_deg", 0.0}}));
    ASSERT_EQ(f["head"], (nlohmann::json{{"yaw_deg", 0.0}, {"pitch_deg", 0.0}, {"roll_deg", 0.0}}));
    ASSERT_EQ(f["jaw_deg"], ta["frames"][i]["jaw_deg"]);
  }
  // The seed is a run setting: --resume with another one is refused.
  EXPECT_THAT(faceanim("say " + minute + " -o " + a.string() + kSmall + " --frames 2-2 --resume --seed 3").err,
              HasSubstr("seed"));
  for (const fs::path& d : {a, b, c, still}) fs::remove_all(d);
}

/// The largest change of the jaw's velocity between consecutive frames, as a share of
/// its peak velocity: max |v[i+1] − v[i]| / max |v[i]|, v[i] = jaw[i+1] − jaw[i].
double jawVelocityJump(const nlohmann::json& timing) {
  std::vector<double> jaw;
  for (const auto& f : timing["frames"]) jaw.push_back(f["jaw_deg"].get<double>());
  double peak = 0.0, jump = 0.0;
  for (std::size_t i = 0; i + 1 < jaw.size(); ++i) peak = std::max(peak, std::abs(jaw[i + 1] - jaw[i]));
  for (std::size_t i = 0; i + 2 < jaw.size(); ++i)
    jump = std::max(jump, std::abs((jaw[i + 2] - jaw[i + 1]) - (jaw[i + 1] - jaw[i])));
  return peak > 0.0 ? jump / peak : 0.0;
}

TEST_F(Say, TheSmoothDefaultHasNoVelocityJumpAndCosineStaysSelectable) {
  // Sampled at 240 fps (one frame rendered, every frame's jaw_deg in timing.json) the
  // default's jaw velocity changes between two samples by at most 20 % of its peak; the
  // paper's cosine scheme jumps from rest to full speed (docs/anim.md gives both).
  for (const char* example : {"paper", "paragraph"}) {
    const std::string input = (kSource / "examples" / (std::string(example) + ".txt")).string();
    std::map<std::string, double> jump;
    for (const char* scheme : {"", "cosine"}) {
      const fs::path d = tmp(std::string("interpolation_") + example + scheme);
      fs::remove_all(d);
      const std::string option = *scheme ? std::string(" --interpolation ") + scheme : std::string();
      const RunResult r = faceanim("say " + input + " -o " + d.string() + kSmall + " --fps 240 --frames 1-1" + option);
      ASSERT_EQ(r.code, 0) << r.err;
      const nlohmann::json timing = readJson(d / "timing.json");
      ASSERT_EQ(timing["frames"].size(), timing["frame_count"].get<std::size_t>());  // every frame, not just the rendered one
      EXPECT_EQ(listDir(d).size(), 2u);  // frame_00001.png and timing.json
      const std::string name = *scheme ? scheme : "smooth";
      EXPECT_EQ(timing["settings"]["interpolation"], name);
      jump[name] = jawVelocityJump(timing);
      RecordProperty(std::string("jaw_velocity_jump_") + example + "_" + name, std::to_string(jump[name]));
      fs::remove_all(d);
    }
    EXPECT_LE(jump["smooth"], 0.2) << example;
    EXPECT_GT(jump["cosine"], 0.9) << example;
  }
  const RunResult bad = faceanim("say " + paper() + " -o " + tmp("badscheme").string() + kSmall + " --interpolation linear");
  EXPECT_NE(bad.code, 0);
  EXPECT_THAT(bad.err, HasSubstr("--interpolation"));
  EXPECT_FALSE(fs::exists(tmp("badscheme")));
}

}  // namespace
