#pragma once

#include <complex>
#include <cstddef>
#include <vector>

// Frame features of speech for aligning two renditions of one text (docs/audio.md,
// "A recorded voice"): MFCCs on a 10 ms hop, normalised per utterance.

namespace faceanim::audio {

/// In-place radix-2 FFT (iterative Cooley–Tukey, decimation in time) of `x`, whose size
/// must be a power of two: X[k] = Σ_n x[n] e^{-2πi kn/N}.
void fft(std::vector<std::complex<double>>& x);

/// Mel scale (O'Shaughnessy 1987, as in HTK): mel = 2595 log10(1 + f / 700).
double hzToMel(double hz);
double melToHz(double mel);

/// A triangular mel filterbank over the bins 0..fftSize/2 of an fftSize-point spectrum
/// at `sampleRate`: `bands` filters whose centres are evenly spaced in mel between
/// `minHz` and `maxHz`, each rising from the centre before it to 1 at its own and falling
/// to 0 at the next (peak-normalised: the filters of neighbouring bands sum to 1 between
/// the first and the last centre). filters[b][k] is band b's weight of bin k.
std::vector<std::vector<double>> melFilterbank(std::size_t fftSize, double sampleRate, int bands,
                                               double minHz, double maxHz);

/// The orthonormal DCT-II of `x`, its first `count` coefficients:
/// c_k = s_k Σ_n x_n cos(π k (n + ½) / N), s_0 = √(1/N), s_k = √(2/N).
std::vector<double> dct2(const std::vector<double>& x, std::size_t count);

/// Feature settings. The same settings give comparable features at any sample rate: the
/// window and hop are in seconds and the filterbank in Hz.
struct FeatureOptions {
  double hopSec = 0.010;     ///< frame k is centred at k · hopSec
  double windowSec = 0.025;  ///< Hann window
  int melBands = 26;
  double minHz = 100.0;
  double maxHz = 7000.0;          ///< lowered to the Nyquist frequency of a slower rate
  std::size_t coefficients = 13;  ///< c0 … c12
  bool deltas = true;             ///< append the first differences (±2 frames)
  /// Vocal tract length normalisation: the filterbank's frequencies times this (a longer
  /// tract, lower formants: below 1), so one speaker's formants fall in another's bands.
  double warp = 1.0;
};

/// Frames × dimensions, row-major.
struct Features {
  std::size_t frames = 0;
  std::size_t dims = 0;
  std::vector<float> values;
  const float* row(std::size_t i) const { return values.data() + i * dims; }
  float* row(std::size_t i) { return values.data() + i * dims; }
};

/// MFCCs of mono `samples` at `sampleRate` (pre-emphasis 0.97, Hann window, power
/// spectrum, log mel energies, DCT-II), one frame per hop from t = 0 to the end (the
/// signal is taken as silent beyond its ends), with deltas if asked, then every dimension
/// normalised to mean 0 and variance 1 over the utterance (cepstral mean and variance
/// normalisation: the voice, the microphone and the level drop out).
Features mfcc(const std::vector<float>& samples, double sampleRate,
              const FeatureOptions& options = {});

/// Mixes interleaved frames of `channels` channels to mono (their mean).
std::vector<float> mixToMono(const std::vector<float>& interleaved, int channels);

}  // namespace faceanim::audio
