#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace faceanim::output {

/// Writes 16-bit PCM as a WAV file with libsndfile (`channels` interleaved, mono by
/// default), `leadInSec` of silence first (so the sound starts where the frames' lead-in
/// ends). With `lengthSamples` > 0 (per channel) the file is exactly that long: silence fills it
/// up, or the samples past it are left out (the voice's own closing silence, after the frames have
/// ended). Written to
/// ".<name>.<pid>.tmp" beside `path` and renamed when complete; core::IoError on failure
/// (nothing is left).
void writeWav(const std::filesystem::path& path, const std::vector<std::int16_t>& samples,
              int sampleRate, double leadInSec = 0.0, std::size_t lengthSamples = 0,
              int channels = 1);

/// The samples of `frameCount` frames at `fps`: round(frameCount / fps · sampleRate), so
/// the audio lasts exactly as long as the frames (frame i shows from i/fps to (i+1)/fps).
std::size_t samplesForFrames(int frameCount, double fps, int sampleRate);

}  // namespace faceanim::output
