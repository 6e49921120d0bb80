// The streamed timing sidecar: byte for byte the document toJson builds, written in
// memory that does not grow with the number of frames (a counted heap).

#include "output/sidecar.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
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

}  // namespace
}  // namespace faceanim::output
