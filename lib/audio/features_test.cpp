#include "audio/features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

namespace faceanim::audio {
namespace {

TEST(Fft, MatchesTheDefinitionOfTheDft) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::size_t n = 64;
  std::vector<std::complex<double>> x(n);
  for (auto& v : x) v = {u(rng), u(rng)};
  std::vector<std::complex<double>> X = x;
  fft(X);
  for (std::size_t k = 0; k < n; ++k) {
    std::complex<double> sum;
    for (std::size_t t = 0; t < n; ++t)
      sum += x[t] * std::polar(1.0, -2.0 * std::numbers::pi * static_cast<double>(k * t) /
                                        static_cast<double>(n));
    EXPECT_NEAR(std::abs(X[k] - sum), 0.0, 1e-9) << "bin " << k;
  }
}

TEST(Fft, ACosineFallsOnItsTwoBins) {
  const std::size_t n = 256, k0 = 10;
  std::vector<std::complex<double>> x(n);
  for (std::size_t t = 0; t < n; ++t)
    x[t] = std::cos(2.0 * std::numbers::pi * static_cast<double>(k0 * t) / static_cast<double>(n));
  fft(x);
  for (std::size_t k = 0; k < n; ++k) {
    const double expected = (k == k0 || k == n - k0) ? n / 2.0 : 0.0;
    EXPECT_NEAR(std::abs(x[k]), expected, 1e-9) << "bin " << k;
  }
}

TEST(Mel, HtkScaleAndItsInverse) {
  EXPECT_NEAR(hzToMel(700.0), 2595.0 * std::log10(2.0), 1e-9);
  EXPECT_NEAR(hzToMel(1000.0), 1000.0, 0.05);  // the scale's anchor: 1000 Hz is about 1000 mel
  for (double hz : {0.0, 100.0, 440.0, 3000.0, 8000.0}) EXPECT_NEAR(melToHz(hzToMel(hz)), hz, 1e-6);
}

TEST(MelFilterbank, NeighboursSumToOneBetweenTheOuterCentres) {
  const std::size_t fftSize = 1024;
  const double rate = 22050.0, lo = 100.0, hi = 7000.0;
  const int bands = 26;
  const auto filters = melFilterbank(fftSize, rate, bands, lo, hi);
  ASSERT_EQ(filters.size(), static_cast<std::size_t>(bands));
  const double firstCentre = melToHz(hzToMel(lo) + (hzToMel(hi) - hzToMel(lo)) / (bands + 1));
  const double lastCentre =
      melToHz(hzToMel(lo) + (hzToMel(hi) - hzToMel(lo)) * bands / (bands + 1));
  int checked = 0;
  for (std::size_t k = 0; k <= fftSize / 2; ++k) {
    const double hz = static_cast<double>(k) * rate / fftSize;
    double sum = 0.0;
    for (const auto& f : filters) {
      EXPECT_GE(f[k], 0.0);
      EXPECT_LE(f[k], 1.0);
      sum += f[k];
    }
    if (hz <= lo || hz >= hi) {
      EXPECT_EQ(sum, 0.0) << hz << " Hz";
    } else if (hz >= firstCentre && hz <= lastCentre) {
      EXPECT_NEAR(sum, 1.0, 1e-9) << hz << " Hz";
      ++checked;
    }
  }
  EXPECT_GT(checked, 250);
  // Centres rise in Hz, so the bands widen: the last covers more bins than the first.
  auto width = [](const std::vector<double>& f) {
    return std::count_if(f.begin(), f.end(), [](double w) { return w > 0; });
  };
  EXPECT_GT(width(filters.back()), 4 * width(filters.front()));
}

TEST(Dct2, OrthonormalAndAConstantIsC0Only) {
  const std::vector<double> flat(20, 3.0);
  const std::vector<double> c = dct2(flat, 20);
  EXPECT_NEAR(c[0], 3.0 * std::sqrt(20.0), 1e-9);
  for (std::size_t k = 1; k < c.size(); ++k) EXPECT_NEAR(c[k], 0.0, 1e-9);
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  std::vector<double> x(26);
  for (double& v : x) v = g(rng);
  const std::vector<double> X = dct2(x, x.size());
  double ex = 0.0, eX = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    ex += x[i] * x[i];
    eX += X[i] * X[i];
  }
  EXPECT_NEAR(ex, eX, 1e-9);  // Parseval: orthonormal
}

/// A vowel-like test signal: a 120 Hz pulse train through two resonances, with a gap.
std::vector<float> voiceLike(double rate, double seconds, double level = 0.3) {
  std::vector<float> s(static_cast<std::size_t>(seconds * rate));
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double t = static_cast<double>(i) / rate;
    if (t > 0.4 && t < 0.6) continue;  // a pause
    const double f1 = t < 0.4 ? 700.0 : 300.0, f2 = t < 0.4 ? 1200.0 : 2300.0;
    double v = 0.0;
    for (int h = 1; h * 120.0 < 5000.0; ++h) {
      const double f = h * 120.0;
      const double gain =
          1.0 / (1.0 + std::pow((f - f1) / 150.0, 2)) + 0.5 / (1.0 + std::pow((f - f2) / 200.0, 2));
      v += gain * std::sin(2.0 * std::numbers::pi * f * t);
    }
    s[i] = static_cast<float>(level * v / 4.0);
  }
  return s;
}

TEST(Mfcc, OneFramePerHopNormalisedPerUtterance) {
  const double rate = 16000.0;
  const std::vector<float> s = voiceLike(rate, 1.0);
  const Features f = mfcc(s, rate);
  EXPECT_EQ(f.frames, static_cast<std::size_t>((s.size() - 1) / 160) + 1);
  EXPECT_EQ(f.dims, 26u);
  for (std::size_t k = 0; k < f.dims; ++k) {
    double sum = 0.0, sq = 0.0;
    for (std::size_t t = 0; t < f.frames; ++t) sum += double{f.row(t)[k]};
    for (std::size_t t = 0; t < f.frames; ++t) sq += double{f.row(t)[k]} * double{f.row(t)[k]};
    EXPECT_NEAR(sum / static_cast<double>(f.frames), 0.0, 1e-4) << k;
    EXPECT_NEAR(sq / static_cast<double>(f.frames), 1.0, 1e-3) << k;
  }
}

double meanDistance(const Features& a, const Features& b) {
  double d = 0.0;
  const std::size_t n = std::min(a.frames, b.frames);
  for (std::size_t t = 0; t < n; ++t) {
    double s = 0.0;
    for (std::size_t k = 0; k < a.dims; ++k)
      s += double{a.row(t)[k] - b.row(t)[k]} * double{a.row(t)[k] - b.row(t)[k]};
    d += std::sqrt(s);
  }
  return d / static_cast<double>(n);
}

TEST(Mfcc, TheLevelAndTheSampleRateDropOut) {
  FeatureOptions o;
  const Features base = mfcc(voiceLike(16000.0, 1.0), 16000.0, o);
  const Features quiet = mfcc(voiceLike(16000.0, 1.0, 0.03), 16000.0, o);
  const Features fast = mfcc(voiceLike(44100.0, 1.0), 44100.0, o);
  EXPECT_EQ(fast.frames, base.frames);
  const double sameLevel = meanDistance(base, quiet);
  const double sameRate = meanDistance(base, fast);
  // Against the scale of the features: a frame of the first vowel against the second.
  const double vowels = meanDistance(base, [&] {
    Features shifted = base;
    for (std::size_t t = 0; t < base.frames; ++t)
      std::copy(base.row((t + 70) % base.frames), base.row((t + 70) % base.frames) + base.dims,
                shifted.row(t));
    return shifted;
  }());
  EXPECT_LT(sameLevel, 0.1 * vowels) << sameLevel << " vs " << vowels;
  EXPECT_LT(sameRate, 0.25 * vowels) << sameRate << " vs " << vowels;
}

TEST(MixToMono, MeansOfTheChannels) {
  EXPECT_EQ(mixToMono({0.5f, -0.5f, 1.0f, 0.0f}, 2), (std::vector<float>{0.0f, 0.5f}));
  EXPECT_EQ(mixToMono({0.25f, 0.5f}, 1), (std::vector<float>{0.25f, 0.5f}));
}

}  // namespace
}  // namespace faceanim::audio
