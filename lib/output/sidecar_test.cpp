// The streamed timing sidecar: byte for byte the document toJson builds, written in
// memory that does not grow with the number of frames (a counted heap).

#include "output/sidecar.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/file_io.h"
#include "tests/fixtures/counting_allocator.h"

namespace faceanim::output {
namespace {

namespace fs = std::filesystem;

/// A frame with every field set, varied by `i` (signs, rounding, letters, expressions).
anim::SpeechFrame sampleFrame(int i) {
  static const char* const kLetters[] = {"", "m", "ğ", "ş", ",", "a\"b", "İ"};
  anim::SpeechFrame f;
  f.timeSec = i / 25.0;
  f.letter = kLetters[i % 7];
  f.kind = i % 7 == 0 ? "rest" : i % 7 == 4 ? "short_pause" : "letter";
  f.shape = i % 3 == 0 ? "closed" : "a";
  f.source = i % 7 == 0 ? "" : std::to_string(1 + i / 40) + ":" + std::to_string(1 + i % 40);
  f.keyframe = i % 5 == 0;
  f.fraction = std::fmod(i * 0.123456789, 1.0);
  if (i % 4 != 0) f.expressions.emplace_back("SMILE", 1.0 + i % 3 * 0.3333333);
  if (i % 6 == 1) f.expressions.emplace_back("ANGER", 0.5);
  f.state.jawDeg = static_cast<float>(std::sin(i * 0.7) * 12.0);
  f.state.gazeDeg = {static_cast<float>(std::sin(i * 0.3) * 5.0), -0.0004f};
  f.state.headDeg = {static_cast<float>(i % 9) * -0.25f, 1.0e-5f, 3.14159f};
  f.state.tongue = {static_cast<float>(i % 2), 0.5f};
  f.blink = static_cast<float>(i % 11) / 10.0f;
  return f;
}

anim::SpeechTrack sampleTrack(int count) {
  anim::SpeechTrack track;
  track.fps = 25.0;
  track.durationSec = count / 25.0 + 0.0123456789;
  for (int i = 0; i < count; ++i) track.frames.push_back(sampleFrame(i));
  return track;
}

Sidecar sampleSidecar(bool audio) {
  Sidecar s;
  s.settings = {
      {"input", "metin.txt"}, {"width", 64},    {"spp", 1},   {"fps", 25.0},
      {"alpha", false},       {"audio", false}, {"seed", 1u}, {"voice", "tr (eSpeak NG 1.51)"}};
  if (audio)
    s.audio = {{"file", "speech.wav"}, {"voice", "tr"},   {"engine", "eSpeak NG"},
               {"sample_rate", 22050}, {"offset_s", 0.2}, {"duration_s", 4.24}};
  s.format = ImageFormat::kExr;
  return s;
}

std::string streamed(const anim::SpeechTrack& track, const Sidecar& s) {
  std::string out;
  streamSidecar(
      static_cast<int>(track.frames.size()), track.fps, track.durationSec,
      [&](int i) { return track.frames[static_cast<size_t>(i)]; }, s,
      [&](std::string_view b) { out += b; });
  return out;
}

TEST(StreamedSidecar, IsTheDocumentsDumpByteForByte) {
  for (const int count : {0, 1, 2, 57, 6000})  // 6000 frames: several 1 MiB pieces
    for (const bool audio : {false, true}) {
      const anim::SpeechTrack track = sampleTrack(count);
      const Sidecar s = sampleSidecar(audio);
      EXPECT_EQ(streamed(track, s), toJson(track, s).dump(1, '\t') + '\n') << count << " frames";
    }
}

TEST(StreamedSidecar, WritesTheSameFileAsTheDocument) {
  const fs::path dir =
      fs::temp_directory_path() / ("faceanim_sidecar_" + std::to_string(::getpid()) + "_file");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const anim::SpeechTrack track = sampleTrack(300);
  const Sidecar s = sampleSidecar(true);
  writeSidecar(dir / "timing.json", track, s);
  writeJsonAtomically(dir / "document.json", toJson(track, s));
  EXPECT_EQ(core::readFile(dir / "timing.json"), core::readFile(dir / "document.json"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()),
            2);  // no temporaries
  fs::remove_all(dir);
}

TEST(StreamJson, PlacesTheArrayAmongSortedKeysAndEscapesAsDumpDoes) {
  const nlohmann::json doc = {{"a", {1, 2, {{"x", nullptr}}}},
                              {"z\"q", "t\u00e9\tst\n"},
                              {"empty", nlohmann::json::object()},
                              {"list", nlohmann::json::array()},
                              {"n", -0.5}};
  for (const char* key : {"0first", "m", "zz", "list"})
    for (const int count : {0, 1, 3}) {
      std::string out;
      auto item = [](int i) { return nlohmann::json{{"i", i}, {"v", {i, "é"}}}; };
      streamJson(doc, key, count, item, [&](std::string_view b) { out += b; });
      nlohmann::json whole = doc;
      whole[key] = nlohmann::json::array();
      for (int i = 0; i < count; ++i) whole[key].push_back(item(i));
      EXPECT_EQ(out, whole.dump(1, '\t') + '\n') << key << " " << count;
    }
}

TEST(StreamedSidecar, HoldsNoMoreForManyFramesThanForFew) {
  // The frames are made as asked for (as say's SpeechFrames does), never all held.
  const Sidecar s = sampleSidecar(true);
  auto held = [&](int count) {
    std::size_t bytes = 0;
    const std::size_t peak = fixtures::extraPeakHeapBytes([&] {
      streamSidecar(count, 25.0, count / 25.0, sampleFrame, s,
                    [&](std::string_view b) { bytes += b.size(); });
    });
    return std::pair{bytes, peak};
  };
  const auto [fewBytes, few] = held(1000);
  const auto [manyBytes, many] = held(40000);
  EXPECT_GT(manyBytes, 39 * fewBytes);
  EXPECT_LE(many, few + 4096);  // the same 1 MiB piece and one frame, whatever the count
  EXPECT_LT(many, manyBytes / 8);
}

TEST(RunSettings, ReadsOnlyTheSettingsOfALongSidecar) {
  // --resume needs the settings of timing.json, not its frames: reading them must not
  // hold the document (a 1 MiB text's sidecar is hundreds of megabytes).
  const auto dir = std::filesystem::temp_directory_path() /
                   ("faceanim_run_settings_" + std::to_string(::getpid()) + "_long");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const Sidecar s = sampleSidecar(true);
  const auto path = dir / "timing.json";
  writeSidecar(path, 20000, 25.0, 800.0, sampleFrame, s);
  const auto fileBytes = std::filesystem::file_size(path);
  std::optional<nlohmann::json> settings;
  const std::size_t peak = fixtures::extraPeakHeapBytes([&] { settings = readRunSettings(path); });
  ASSERT_TRUE(settings);
  EXPECT_EQ(*settings, s.settings);
  EXPECT_GT(fileBytes, 4'000'000u);
  EXPECT_LT(peak, fileBytes / 50);  // the stream's buffers and one token, not the frames
  std::filesystem::remove_all(dir);
}

TEST(RunSettings, AnythingButARegularFileWithSettingsIsAbsent) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("faceanim_run_settings_" + std::to_string(::getpid()) + "_absent");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
    return dir / name;
  };
  const auto good =
      write("good.json", R"({"version": 2, "settings": {"spp": 4}, "frames": [1, 2]})");
  ASSERT_TRUE(readRunSettings(good));
  EXPECT_EQ(*readRunSettings(good), (nlohmann::json{{"spp", 4}}));
  EXPECT_FALSE(readRunSettings(dir / "missing.json"));
  EXPECT_FALSE(readRunSettings(write("cut.json", R"({"settings": {"spp": 4}, "frames": [1, )")));
  EXPECT_FALSE(readRunSettings(write("none.json", R"({"frames": []})")));
  EXPECT_FALSE(readRunSettings(write("number.json", R"({"settings": 4})")));
  EXPECT_FALSE(readRunSettings(write("array.json", R"([{"settings": {"spp": 4}}])")));
  std::filesystem::create_symlink(good, dir / "link.json");  // never followed
  EXPECT_FALSE(readRunSettings(dir / "link.json"));
  ASSERT_EQ(::mkfifo((dir / "fifo.json").c_str(), 0600), 0);  // never opened: no writer would come
  EXPECT_FALSE(readRunSettings(dir / "fifo.json"));
  EXPECT_FALSE(readRunSettings(dir));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace faceanim::output
