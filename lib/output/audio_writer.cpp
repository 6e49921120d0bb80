#include "output/audio_writer.h"

#include <fmt/format.h>
#include <sndfile.h>

#include <cmath>

#include "core/error.h"
#include "core/file_io.h"

namespace faceanim::output {

void writeWav(const std::filesystem::path& path, const std::vector<std::int16_t>& samples,
              int sampleRate, double leadInSec, std::size_t lengthSamples, int channels) {
  const auto perFrame = static_cast<std::size_t>(channels);
  std::vector<std::int16_t> all(
      static_cast<std::size_t>(std::lround(leadInSec * sampleRate)) * perFrame, 0);
  all.insert(all.end(), samples.begin(), samples.end());
  if (lengthSamples > 0) all.resize(lengthSamples * perFrame, 0);
  // To ".speech.wav.PID-RANDOM.tmp" (core::temporaryPathFor), created and locked, then renamed.
  core::writeFileAtomically(path, [&](const std::filesystem::path& tmp) {
    SF_INFO info{};
    info.samplerate = sampleRate;
    info.channels = channels;
    info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
    SNDFILE* f = sf_open(tmp.c_str(), SFM_WRITE, &info);
    if (f == nullptr) {
      throw core::IoError(fmt::format("{}: cannot open for writing: {}", tmp.string(), sf_strerror(nullptr)));
    }
    const sf_count_t written = sf_write_short(f, all.data(), static_cast<sf_count_t>(all.size()));
    const std::string error = written == static_cast<sf_count_t>(all.size()) ? "" : sf_strerror(f);
    const int closed = sf_close(f);
    if (!error.empty() || closed != 0) {
      throw core::IoError(fmt::format("{}: cannot write the audio: {}", tmp.string(),
                                      error.empty() ? "closing failed" : error));
    }
  });
}

std::size_t samplesForFrames(int frameCount, double fps, int sampleRate) {
  return static_cast<std::size_t>(std::llround(frameCount / fps * sampleRate));
}

}  // namespace faceanim::output
