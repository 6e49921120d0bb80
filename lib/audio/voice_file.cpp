#include "audio/voice_file.h"

#include <fmt/format.h>
#include <sndfile.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "audio/dtw.h"
#include "core/error.h"
#include "core/utf8.h"

namespace faceanim::audio {

namespace {
/// The warps of the recording's filterbank tried (VTLN): a grid, then halfway to the best
/// one's neighbours.
constexpr double kMinWarp = 0.8, kMaxWarp = 1.4, kWarpStep = 0.1;
}  // namespace

Recording readRecording(const std::filesystem::path& path) {
  const auto fail = [&](const std::string& reason) {
    return core::IoError(fmt::format("cannot read the recording {}: {}", path.string(), reason),
                         path, reason);
  };
  SF_INFO info{};
  SNDFILE* f = sf_open(path.c_str(), SFM_READ, &info);
  if (f == nullptr) throw fail(sf_strerror(nullptr));
  struct Close {
    SNDFILE* f;
    ~Close() { sf_close(f); }
  } close{f};
  if (info.channels <= 0 || info.samplerate <= 0 || info.frames <= 0)
    throw fail("it holds no samples");
  Recording r;
  r.sampleRate = info.samplerate;
  r.channels = info.channels;
  r.samples.resize(static_cast<std::size_t>(info.frames) * static_cast<std::size_t>(info.channels));
  const sf_count_t got = sf_readf_float(f, r.samples.data(), info.frames);
  if (got <= 0) throw fail(sf_strerror(f));
  r.samples.resize(static_cast<std::size_t>(got) * static_cast<std::size_t>(info.channels));
  return r;
}

RecordingAlignment alignRecording(const std::vector<float>& reference, double referenceRate,
                                  const std::vector<anim::SoundSpan>& referenceLetters,
                                  const std::vector<SpokenText::Word>& words,
                                  const std::vector<float>& recording, double recordingRate) {
  FeatureOptions fo;
  // Both signals through the same band: below the lower of the two Nyquist frequencies,
  // with room for the widest warp.
  fo.maxHz = std::min(fo.maxHz, 0.45 * std::min(referenceRate, recordingRate) / kMaxWarp);
  const Features a = mfcc(reference, referenceRate, fo);
  // The recording's filterbank warped to the reference voice's (VTLN): the warp whose
  // path has the least mean distance.
  WarpPath path;
  double bestMean = std::numeric_limits<double>::infinity(), bestWarp = 1.0;
  const auto tryWarp = [&](double warp) {
    FeatureOptions wo = fo;
    wo.warp = warp;
    WarpPath p = dtw(a, mfcc(recording, recordingRate, wo));
    double total = 0.0;
    for (const WarpStep& s : p) total += double{s.cost};
    const double mean = p.empty() ? 0.0 : total / static_cast<double>(p.size());
    if (mean < bestMean) {
      bestMean = mean;
      bestWarp = warp;
      path = std::move(p);
    }
  };
  for (double warp = kMinWarp; warp < kMaxWarp + 1e-9; warp += kWarpStep) tryWarp(warp);
  const double grid = bestWarp;
  if (grid - 0.5 * kWarpStep > kMinWarp - 1e-9) tryWarp(grid - 0.5 * kWarpStep);
  if (grid + 0.5 * kWarpStep < kMaxWarp + 1e-9) tryWarp(grid + 0.5 * kWarpStep);
  RecordingAlignment out;
  out.meanDistance = bestMean;
  out.warp = bestWarp;
  const WarpMap map(path, fo.hopSec);

  out.letters.reserve(referenceLetters.size());
  for (const anim::SoundSpan& s : referenceLetters)
    out.letters.push_back({map(s.startSec), map(s.endSec)});

  // Per word, the mean distance of the steps whose reference frame lies in the word.
  std::vector<double> sum(words.size(), 0.0), count(words.size(), 0.0);
  std::vector<float> within;  // every step within a word
  std::vector<int> wordOfFrame(a.frames, -1);
  for (std::size_t w = 0; w < words.size(); ++w) {
    const SpokenText::Word& wd = words[w];
    if (wd.letterCount == 0) continue;
    const double start = referenceLetters[wd.firstLetter].startSec;
    const double end = referenceLetters[wd.firstLetter + wd.letterCount - 1].endSec;
    const auto first = static_cast<long long>(std::ceil(start / fo.hopSec));
    const auto last = static_cast<long long>(std::floor(end / fo.hopSec));
    for (long long i = std::max(0LL, first); i <= last && i < static_cast<long long>(a.frames); ++i)
      wordOfFrame[static_cast<std::size_t>(i)] = static_cast<int>(w);
  }
  for (const WarpStep& s : path) {
    const int w = wordOfFrame[s.a];
    if (w < 0) continue;
    sum[static_cast<std::size_t>(w)] += double{s.cost};
    count[static_cast<std::size_t>(w)] += 1.0;
    within.push_back(s.cost);
  }
  double median = 0.0;
  if (!within.empty()) {
    std::nth_element(within.begin(),
                     within.begin() + static_cast<std::ptrdiff_t>(within.size() / 2), within.end());
    median = within[within.size() / 2];
  }
  out.wordCost.resize(words.size(), 0.0);
  out.wordDistance.resize(words.size(), 0.0);
  for (std::size_t w = 0; w < words.size(); ++w) {
    out.wordDistance[w] = count[w] > 0 ? sum[w] / count[w] : 0.0;
    out.wordCost[w] = median > 0 ? out.wordDistance[w] / median : 0.0;
  }
  return out;
}

std::optional<std::size_t> worstWord(const RecordingAlignment& alignment) {
  // Another text throughout: the word farthest from the recording.
  const std::vector<double>& list =
      alignment.meanDistance >= kMismatchDistance ? alignment.wordDistance : alignment.wordCost;
  const auto it = std::max_element(list.begin(), list.end());
  if (it == list.end()) return std::nullopt;
  if (alignment.meanDistance < kMismatchDistance && *it < kMismatchCost) return std::nullopt;
  return static_cast<std::size_t>(it - list.begin());
}

Speech speechFromRecording(const text::Script& script, const anim::TimingModel& timing,
                           const std::filesystem::path& path, core::Diagnostics& warnings) {
  const Recording rec = readRecording(path);  // before espeak-ng: a bad file fails fast
  Speech reference = synthesize(script, timing);
  warnUnmatched(reference, warnings);
  const SpokenText text = spokenText(script);
  std::vector<float> ref(reference.samples.size());
  for (std::size_t i = 0; i < ref.size(); ++i)
    ref[i] = static_cast<float>(reference.samples[i]) / 32768.0f;
  const RecordingAlignment aligned =
      alignRecording(ref, reference.sampleRate, reference.letters, text.words,
                     mixToMono(rec.samples, rec.channels), rec.sampleRate);
  if (const std::optional<std::size_t> w = worstWord(aligned)) {
    const SpokenText::Word& wd = text.words[*w];
    std::string word;
    for (std::size_t i = 0; i < wd.letterCount; ++i)
      core::appendUtf8(word, text.letters[wd.firstLetter + i]);
    warnings.warning(
        wd.loc,
        aligned.meanDistance >= kMismatchDistance
            ? fmt::format(
                  "the recording {} does not seem to say this text (mean distance {:.1f} from "
                  "espeak-ng's rendition; a reading of the text is below {}): \"{}\" fits worst; "
                  "the mouth will not follow it",
                  path.string(), aligned.meanDistance, kMismatchDistance, word)
            : fmt::format(
                  "the recording {} does not seem to say \"{}\" here (it fits {:.1f} times worse "
                  "than the text's typical word); the mouth may be off around it",
                  path.string(), word, aligned.wordCost[*w]));
  }
  Speech s;
  s.sampleRate = rec.sampleRate;
  s.channels = rec.channels;
  s.samples.resize(rec.samples.size());
  for (std::size_t i = 0; i < rec.samples.size(); ++i)
    s.samples[i] =
        static_cast<std::int16_t>(std::lround(std::clamp(rec.samples[i], -1.0f, 1.0f) * 32767.0f));
  s.letters = aligned.letters;
  s.voice = path.filename().string();
  s.engine =
      fmt::format("a recording aligned with {}, voice {}", reference.engine, reference.voice);
  return s;
}

}  // namespace faceanim::audio
