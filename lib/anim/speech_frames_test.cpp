// SpeechFrames: the frames of buildSpeechTrack one at a time, in memory that grows with the
// text, not with the number of frames (counted with tests/fixtures/counting_allocator.h).

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "anim/speech_track.h"
#include "tests/fixtures/counting_allocator.h"

namespace faceanim::anim {
namespace {

struct Inputs {
  RigLimits rig = standardRig();
  LetterDatabase letters = LetterDatabase::load(defaultLettersPath(), rig);
  ExpressionDatabase expressions = ExpressionDatabase::load(ExpressionDatabase::defaultPath());
  text::Script script;
  explicit Inputs(const std::string& text) {
    core::Diagnostics diags;
    script = text::parseScript("t.txt", text, expressions.catalogue(), diags);
    std::ostringstream messages;
    diags.print(messages);
    EXPECT_FALSE(diags.hasErrors()) << messages.str();
  }
};

void expectSameFrame(const SpeechFrame& a, const SpeechFrame& b) {
  EXPECT_EQ(a.timeSec, b.timeSec);
  EXPECT_EQ(a.state.contractions, b.state.contractions);
  EXPECT_EQ(a.state.jawDeg, b.state.jawDeg);
  EXPECT_EQ(a.state.gazeDeg, b.state.gazeDeg);
  EXPECT_EQ(a.state.headDeg, b.state.headDeg);
  EXPECT_EQ(a.state.lids[0].upper, b.state.lids[0].upper);
  EXPECT_EQ(a.state.lids[1].lower, b.state.lids[1].lower);
  EXPECT_EQ(a.state.tongue.tip, b.state.tongue.tip);
  EXPECT_EQ(a.state.tongue.back, b.state.tongue.back);
  EXPECT_EQ(a.state.lipSeal, b.state.lipSeal);
  EXPECT_EQ(a.letter, b.letter);
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.shape, b.shape);
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.keyframe, b.keyframe);
  EXPECT_EQ(a.fraction, b.fraction);
  EXPECT_EQ(a.blink, b.blink);
  EXPECT_EQ(a.expressions, b.expressions);
}

TEST(SpeechFrames, AnyFrameInAnyOrderIsTheTracksFrame) {
  const Inputs in(
      "\\b{SMILE 3} merhaba, dağ mı? \\e{SMILE 1}\n\\b{EYEBROW 4} tatlı kuzu. \\e{SMILE -1}\n");
  for (const Interpolation interpolation : {Interpolation::kSmooth, Interpolation::kCosine}) {
    const LifeOptions life{true, 7};
    const SpeechTrack track = buildSpeechTrack(in.script, in.letters, in.expressions, in.rig, 25.0,
                                               1.0, {}, life, interpolation);
    const SpeechFrames frames(in.script, in.letters, in.expressions, in.rig, 25.0, 1.0, {}, life,
                              interpolation);
    ASSERT_EQ(static_cast<size_t>(frames.count()), track.frames.size());
    EXPECT_EQ(frames.durationSec(), track.durationSec);
    // Backwards, so no frame can lean on the one before it.
    for (int i = frames.count() - 1; i >= 0; --i)
      expectSameFrame(frames.frame(i), track.frames[static_cast<size_t>(i)]);
  }
}

TEST(SpeechFrames, MemoryDoesNotGrowWithTheNumberOfFrames) {
  const Inputs in("\\b{SMILE 3} merhaba, nasılsın? \\e{SMILE 1} bir gün geldi.\n");
  const LifeOptions life{true, 1};
  // The same text at 2 and at 240 frames per second: 120 times as many frames.
  auto held = [&](double fps) {
    int count = 0;
    const std::size_t bytes = fixtures::extraPeakHeapBytes([&] {
      const SpeechFrames frames(in.script, in.letters, in.expressions, in.rig, fps, 1.0, {}, life);
      count = frames.count();
      (void)frames.frame(count - 1);
    });
    return std::pair{count, bytes};
  };
  const auto [fewFrames, few] = held(2.0);
  const auto [manyFrames, many] = held(240.0);
  ASSERT_GT(manyFrames, 100 * fewFrames);
  EXPECT_LE(many, few + 4096) << "frames " << fewFrames << " → " << manyFrames;
  // The whole track in memory grows with them.
  const std::size_t track = fixtures::extraPeakHeapBytes([&] {
    (void)buildSpeechTrack(in.script, in.letters, in.expressions, in.rig, 240.0, 1.0, {}, life);
  });
  EXPECT_GT(track, 10 * many);
}

}  // namespace
}  // namespace faceanim::anim
