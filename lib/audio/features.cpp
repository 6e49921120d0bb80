#include "audio/features.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace faceanim::audio {

void fft(std::vector<std::complex<double>>& x) {
  const std::size_t n = x.size();
  assert((n & (n - 1)) == 0 && "fft: the size must be a power of two");
  // Bit-reversed order, then log2(n) rounds of butterflies.
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(x[i], x[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = -2.0 * std::numbers::pi / static_cast<double>(len);
    const std::complex<double> step(std::cos(angle), std::sin(angle));
    for (std::size_t start = 0; start < n; start += len) {
      std::complex<double> w(1.0, 0.0);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> a = x[start + k];
        const std::complex<double> b = x[start + k + len / 2] * w;
        x[start + k] = a + b;
        x[start + k + len / 2] = a - b;
        w *= step;
      }
    }
  }
}

double hzToMel(double hz) {
  return 2595.0 * std::log10(1.0 + hz / 700.0);
}
double melToHz(double mel) {
  return 700.0 * (std::pow(10.0, mel / 2595.0) - 1.0);
}

std::vector<std::vector<double>> melFilterbank(std::size_t fftSize, double sampleRate, int bands,
                                               double minHz, double maxHz) {
  const std::size_t bins = fftSize / 2 + 1;
  // bands + 2 edges evenly spaced in mel: band b rises from edge b to b + 1, falls to b + 2.
  std::vector<double> edgeHz(static_cast<std::size_t>(bands) + 2);
  const double lo = hzToMel(minHz), hi = hzToMel(maxHz);
  for (std::size_t e = 0; e < edgeHz.size(); ++e)
    edgeHz[e] = melToHz(lo + (hi - lo) * static_cast<double>(e) / static_cast<double>(bands + 1));
  std::vector<std::vector<double>> filters(static_cast<std::size_t>(bands),
                                           std::vector<double>(bins, 0.0));
  for (std::size_t b = 0; b < filters.size(); ++b) {
    const double left = edgeHz[b], centre = edgeHz[b + 1], right = edgeHz[b + 2];
    for (std::size_t k = 0; k < bins; ++k) {
      const double hz = static_cast<double>(k) * sampleRate / static_cast<double>(fftSize);
      if (hz > left && hz <= centre) {
        filters[b][k] = (hz - left) / (centre - left);
      } else if (hz > centre && hz < right) {
        filters[b][k] = (right - hz) / (right - centre);
      }
    }
  }
  return filters;
}

std::vector<double> dct2(const std::vector<double>& x, std::size_t count) {
  const double n = static_cast<double>(x.size());
  std::vector<double> c(count, 0.0);
  for (std::size_t k = 0; k < count; ++k) {
    double sum = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      sum += x[i] * std::cos(std::numbers::pi * static_cast<double>(k) *
                             (static_cast<double>(i) + 0.5) / n);
    c[k] = sum * std::sqrt((k == 0 ? 1.0 : 2.0) / n);
  }
  return c;
}

Features mfcc(const std::vector<float>& samples, double sampleRate, const FeatureOptions& options) {
  const auto window = static_cast<std::size_t>(std::lround(options.windowSec * sampleRate));
  const double hop = options.hopSec * sampleRate;
  std::size_t fftSize = 1;
  while (fftSize < window) fftSize <<= 1;
  const double maxHz = std::min(options.maxHz * options.warp, 0.5 * sampleRate);
  const std::vector<std::vector<double>> filters =
      melFilterbank(fftSize, sampleRate, options.melBands, options.minHz * options.warp, maxHz);
  std::vector<double> hann(window);
  for (std::size_t i = 0; i < window; ++i)
    hann[i] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(i) /
                                   static_cast<double>(window));

  const std::size_t frames =
      samples.empty()
          ? 0
          : static_cast<std::size_t>(std::floor(static_cast<double>(samples.size() - 1) / hop)) + 1;
  const std::size_t nc = options.coefficients;
  Features f;
  f.frames = frames;
  f.dims = options.deltas ? 2 * nc : nc;
  f.values.assign(frames * f.dims, 0.0f);
  // A sample with pre-emphasis (y[n] = x[n] − 0.97 x[n − 1]); silence outside the signal.
  const auto at = [&](long long n) -> double {
    if (n < 0 || n >= static_cast<long long>(samples.size())) return 0.0;
    const double here = samples[static_cast<std::size_t>(n)];
    const double before = n > 0 ? double{samples[static_cast<std::size_t>(n - 1)]} : 0.0;
    return here - 0.97 * before;
  };
  std::vector<std::complex<double>> buf(fftSize);
  std::vector<double> logMel(filters.size());
  for (std::size_t t = 0; t < frames; ++t) {
    const long long first =
        std::llround(static_cast<double>(t) * hop) - static_cast<long long>(window / 2);
    std::fill(buf.begin(), buf.end(), std::complex<double>());
    for (std::size_t i = 0; i < window; ++i)
      buf[i] = at(first + static_cast<long long>(i)) * hann[i];
    fft(buf);
    for (std::size_t b = 0; b < filters.size(); ++b) {
      double e = 0.0;
      for (std::size_t k = 0; k < filters[b].size(); ++k)
        if (filters[b][k] > 0.0) e += filters[b][k] * std::norm(buf[k]);
      logMel[b] = std::log(e + 1e-10);  // a floor so digital silence stays finite
    }
    const std::vector<double> c = dct2(logMel, nc);
    for (std::size_t k = 0; k < nc; ++k) f.row(t)[k] = static_cast<float>(c[k]);
  }
  const auto value = [&f](std::size_t t, std::size_t k) { return double{f.row(t)[k]}; };
  if (options.deltas) {
    // d_t = Σ_{n=1..2} n (c_{t+n} − c_{t−n}) / (2 Σ n²), the ends repeated (HTK's deltas).
    for (std::size_t t = 0; t < frames; ++t) {
      for (std::size_t k = 0; k < nc; ++k) {
        double d = 0.0;
        for (long long n = 1; n <= 2; ++n) {
          const auto clampIdx = [&](long long i) {
            return static_cast<std::size_t>(std::clamp(i, 0LL, static_cast<long long>(frames) - 1));
          };
          d += static_cast<double>(n) * (value(clampIdx(static_cast<long long>(t) + n), k) -
                                         value(clampIdx(static_cast<long long>(t) - n), k));
        }
        f.row(t)[nc + k] = static_cast<float>(d / 10.0);
      }
    }
  }
  // Per-utterance mean and variance normalisation of every dimension.
  for (std::size_t k = 0; k < f.dims && frames > 0; ++k) {
    double sum = 0.0, sq = 0.0;
    for (std::size_t t = 0; t < frames; ++t) sum += value(t, k);
    const double mean = sum / static_cast<double>(frames);
    for (std::size_t t = 0; t < frames; ++t) sq += (value(t, k) - mean) * (value(t, k) - mean);
    const double sd = std::sqrt(sq / static_cast<double>(frames));
    for (std::size_t t = 0; t < frames; ++t)
      f.row(t)[k] = static_cast<float>(sd > 1e-9 ? (value(t, k) - mean) / sd : 0.0);
  }
  return f;
}

std::vector<float> mixToMono(const std::vector<float>& interleaved, int channels) {
  if (channels <= 1) return interleaved;
  const auto c = static_cast<std::size_t>(channels);
  std::vector<float> mono(interleaved.size() / c);
  for (std::size_t i = 0; i < mono.size(); ++i) {
    double sum = 0.0;
    for (std::size_t ch = 0; ch < c; ++ch) sum += double{interleaved[i * c + ch]};
    mono[i] = static_cast<float>(sum / static_cast<double>(channels));
  }
  return mono;
}

}  // namespace faceanim::audio
