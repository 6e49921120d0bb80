#include "output/cues.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <unistd.h>

#include "core/error.h"
#include "core/file_io.h"
#include "text/script.h"

namespace faceanim::output {
namespace {

namespace fs = std::filesystem;

anim::LetterDatabase bundledLetters() {
  return anim::LetterDatabase::load(anim::defaultLettersPath(), anim::standardRig());
}

anim::Timeline timelineOf(const std::string& text, const anim::LetterDatabase& letters) {
  core::Diagnostics diags;
  const text::Script script = text::parseScript("t.txt", text, text::ExpressionCatalogue{}, diags);
  EXPECT_FALSE(diags.hasErrors());
  return anim::buildTimeline(script, letters.timing());
}

/// Sorted, contiguous, from 0 to the rounded duration, a new shape at every cue.
void expectWellFormed(const std::vector<MouthCue>& cues, double durationSec) {
  ASSERT_FALSE(cues.empty());
  EXPECT_EQ(cues.front().startSec, 0.0);
  EXPECT_DOUBLE_EQ(cues.back().endSec, roundToCentiseconds(durationSec));
  for (std::size_t i = 0; i < cues.size(); ++i) {
    EXPECT_LT(cues[i].startSec, cues[i].endSec) << "cue " << i;
    EXPECT_NE(std::string("ABCDEFGHX").find(cues[i].value), std::string::npos) << cues[i].value;
    EXPECT_DOUBLE_EQ(cues[i].startSec, roundToCentiseconds(cues[i].startSec));
    if (i + 1 < cues.size()) {
      EXPECT_EQ(cues[i].endSec, cues[i + 1].startSec) << "cue " << i;
      EXPECT_NE(cues[i].value, cues[i + 1].value) << "cue " << i;
    }
  }
}

std::string valuesOf(const std::vector<MouthCue>& cues) {
  std::string s;
  for (const MouthCue& c : cues) s += c.value;
  return s;
}

TEST(RhubarbShape, MapsEveryShapeOfTheBundledDatabase) {
  const anim::LetterDatabase letters = bundledLetters();
  for (const anim::MouthShape& s : letters.shapes()) {
    EXPECT_TRUE(rhubarbShapeOf(s.name).has_value()) << s.name;
  }
  EXPECT_FALSE(rhubarbShapeOf("no such shape").has_value());
}

TEST(RhubarbShape, TheDocumentedTable) {
  const anim::LetterDatabase letters = bundledLetters();
  auto of = [&](char32_t c) {
    const anim::LetterEntry* e = letters.letter(c);
    return e && e->shape >= 0 ? rhubarbShapeOf(letters.shape(e->shape).name).value_or('?') : '?';
  };
  const std::pair<std::u32string, char> expected[] = {
      {U"mbp", 'A'}, {U"szkghy", 'B'}, {U"eıi", 'C'}, {U"a", 'D'}, {U"oö", 'E'},
      {U"uüşçcj", 'F'}, {U"fv", 'G'}, {U"tdnlr", 'H'},
  };
  for (const auto& [group, value] : expected) {
    for (char32_t c : group) EXPECT_EQ(of(c), value) << static_cast<int>(c);
  }
  EXPECT_EQ(rhubarbShapeOf(letters.shape(letters.restShape()).name), 'X');
  EXPECT_EQ(rhubarbShapeOf(letters.shape(letters.shortPauseShape()).name), 'X');
  EXPECT_EQ(rhubarbShapeOf(letters.shape(letters.longPauseShape()).name), 'X');
}

TEST(MouthCues, OneCuePerChangeWithXForRestAndPauses) {
  const anim::LetterDatabase letters = bundledLetters();
  const anim::Timeline tl = timelineOf("mama. ufuk", letters);
  const std::vector<MouthCue> cues = mouthCues(tl, letters);
  expectWellFormed(cues, tl.durationSec());
  // rest, m a m a, the long pause, u f u k, rest.
  EXPECT_EQ(valuesOf(cues), "XADADXFGFBX");
  // The first letter's cue starts at its keyframe (after the lead-in).
  EXPECT_DOUBLE_EQ(cues[1].startSec, roundToCentiseconds(tl.keyframes()[1].timeSec));
}

TEST(MouthCues, SoftGKeepsTheShapeBefore) {
  const anim::LetterDatabase letters = bundledLetters();
  const anim::Timeline tl = timelineOf("dağ", letters);
  const std::vector<MouthCue> cues = mouthCues(tl, letters);
  expectWellFormed(cues, tl.durationSec());
  EXPECT_EQ(valuesOf(cues), "XHDX");
}

TEST(MouthCues, WellFormedOverALongerText) {
  const anim::LetterDatabase letters = bundledLetters();
  const anim::Timeline tl = timelineOf("Merhaba, benim adım Ayşe; çok güzel bir gün! Sen nasılsın?", letters);
  expectWellFormed(mouthCues(tl, letters), tl.durationSec());
}

TEST(CueFiles, TsvLinesAndTheClosingX) {
  const std::vector<MouthCue> cues = {{0.0, 0.2, 'X'}, {0.2, 0.27, 'A'}, {0.27, 0.5, 'X'}};
  EXPECT_EQ(cuesTsv(cues), "0.00\tX\n0.20\tA\n0.27\tX\n0.50\tX\n");
}

TEST(CueFiles, JsonHasRhubarbsFields) {
  const std::vector<MouthCue> cues = {{0.0, 0.2, 'X'}, {0.2, 0.27, 'D'}, {0.27, 0.5, 'X'}};
  const std::string text = cuesJson(cues, 0.5, "out/speech.wav");
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["metadata"]["soundFile"], "out/speech.wav");
  EXPECT_DOUBLE_EQ(j["metadata"]["duration"].get<double>(), 0.5);
  ASSERT_EQ(j["mouthCues"].size(), 3u);
  EXPECT_DOUBLE_EQ(j["mouthCues"][1]["start"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(j["mouthCues"][1]["end"].get<double>(), 0.27);
  EXPECT_EQ(j["mouthCues"][1]["value"], "D");
  EXPECT_NE(text.find("{ \"start\": 0.20, \"end\": 0.27, \"value\": \"D\" }"), std::string::npos) << text;
}

TEST(CueFiles, DatIsMohoSwitchDataFramedAtTheFps) {
  // 25 fps: 0.20 s is frame 1 + 5, 0.27 s frame 1 + 6 (6.75 truncated), the end 0.50 s frame 13.
  const std::vector<MouthCue> cues = {{0.0, 0.2, 'X'}, {0.2, 0.27, 'A'}, {0.27, 0.5, 'D'}};
  EXPECT_EQ(cuesDat(cues, 25.0), "MohoSwitch1\n1 X\n6 A\n7 D\n13 X\n");
  // 10 fps: 0.20 s and 0.27 s both fall in frame 3; the first cue of the frame stays.
  EXPECT_EQ(cuesDat(cues, 10.0), "MohoSwitch1\n1 X\n3 A\n6 X\n");
}

TEST(CueFiles, DatFramesCountWholeCentiseconds) {
  EXPECT_EQ(datFrameOf(0.0, 25.0), 1);
  EXPECT_EQ(datFrameOf(0.29, 100.0), 30);  // not 29.999… → 29
  EXPECT_EQ(datFrameOf(0.04, 25.0), 2);
  EXPECT_EQ(datFrameOf(0.039, 25.0), 2);  // 0.04 s in centiseconds
  EXPECT_EQ(datFrameOf(1.0, 30.0), 31);
}

TEST(CueFiles, DatEndsOnAFrameOfItsOwn) {
  // The last cue starts in the end's frame: the closing X goes one frame later.
  const std::vector<MouthCue> cues = {{0.0, 0.41, 'X'}, {0.41, 0.43, 'C'}};
  EXPECT_EQ(cuesDat(cues, 25.0), "MohoSwitch1\n1 X\n11 C\n12 X\n");
}

TEST(CueFiles, DatOfAWholeTextIsSortedAndEndsWithX) {
  const anim::LetterDatabase letters = bundledLetters();
  const anim::Timeline tl = timelineOf("Merhaba, benim adım Ayşe.", letters);
  const std::string dat = cuesDat(mouthCues(tl, letters), 25.0);
  std::istringstream in(dat);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "MohoSwitch1");
  int previous = 0;
  std::string shape;
  int lines = 0;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    int frame = 0;
    ASSERT_TRUE(ls >> frame >> shape) << line;
    EXPECT_GT(frame, previous) << line;
    EXPECT_EQ(shape.size(), 1u);
    EXPECT_NE(std::string("ABCDEFGHX").find(shape[0]), std::string::npos) << line;
    previous = frame;
    ++lines;
  }
  EXPECT_GT(lines, 5);
  EXPECT_EQ(shape, "X");
  EXPECT_EQ(previous, datFrameOf(roundToCentiseconds(tl.durationSec()), 25.0));
}

TEST(CueFiles, FormatByExtensionWrittenAtomically) {
  EXPECT_EQ(cueFormatOf("a/cues.tsv"), CueFormat::kTsv);
  EXPECT_EQ(cueFormatOf("cues.JSON"), CueFormat::kJson);
  EXPECT_EQ(cueFormatOf("moho.Dat"), CueFormat::kDat);
  EXPECT_FALSE(cueFormatOf("cues.txt").has_value());
  EXPECT_FALSE(cueFormatOf("cues").has_value());
  const fs::path dir = fs::temp_directory_path() / ("faceanim_cues_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::vector<MouthCue> cues = {{0.0, 0.5, 'X'}};
  writeCues(dir / "c.tsv", cues, 0.5);
  EXPECT_EQ(core::readFile(dir / "c.tsv"), "0.00\tX\n0.50\tX\n");
  writeCues(dir / "c.json", cues, 0.5);
  EXPECT_EQ(nlohmann::json::parse(core::readFile(dir / "c.json"))["metadata"]["soundFile"], "");
  writeCues(dir / "c.dat", cues, 0.5, {}, 30.0);
  EXPECT_EQ(core::readFile(dir / "c.dat"), "MohoSwitch1\n1 X\n16 X\n");
  EXPECT_THROW(writeCues(dir / "c.txt", cues, 0.5), core::InputError);
  EXPECT_FALSE(fs::exists(dir / "c.txt"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()),
            3);  // no temporaries
  fs::remove_all(dir);
}

}  // namespace
}  // namespace faceanim::output
