#include "audio/dtw.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <vector>

namespace faceanim::audio {
namespace {

Features oneDim(const std::vector<float>& v) {
  Features f;
  f.frames = v.size();
  f.dims = 1;
  f.values = v;
  return f;
}

std::vector<std::pair<std::size_t, std::size_t>> cells(const WarpPath& p) {
  std::vector<std::pair<std::size_t, std::size_t>> c;
  for (const WarpStep& s : p) c.emplace_back(s.a, s.b);
  return c;
}

using Cells = std::vector<std::pair<std::size_t, std::size_t>>;

TEST(Dtw, IdenticalSequencesGoDiagonally) {
  const Features x = oneDim({0, 1, 2, 3, 2});
  EXPECT_EQ(cells(dtw(x, x)), (Cells{{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}}));
}

TEST(Dtw, HeldFramesPairWithOneFrame) {
  // y holds 1 for three frames and 3 for two: those pair with x's one 1 and one 3.
  const Features x = oneDim({0, 1, 2, 3});
  const Features y = oneDim({0, 1, 1, 1, 2, 3, 3});
  const WarpPath p = dtw(x, y);
  EXPECT_EQ(cells(p), (Cells{{0, 0}, {1, 1}, {1, 2}, {1, 3}, {2, 4}, {3, 5}, {3, 6}}));
  for (const WarpStep& s : p) EXPECT_EQ(s.cost, 0.0f);
}

TEST(Dtw, TheLeastCostPathByHand) {
  // x = 0 2, y = 0 1 2: (0,0) 0, then (1,1) costs |2−1| = 1 diagonally (2·1) or via
  // (0,1) |0−1| = 1 then (1,2) 0 diagonally: 0 + 1 + 0 = 1 < 0 + 2 + 0. So 0-0, 0-1, 1-2.
  const WarpPath p = dtw(oneDim({0, 2}), oneDim({0, 1, 2}));
  EXPECT_EQ(cells(p), (Cells{{0, 0}, {0, 1}, {1, 2}}));
  EXPECT_FLOAT_EQ(p[1].cost, 1.0f);
}

TEST(Dtw, PathsAreMonotoneAndConnected) {
  std::mt19937 rng(5);
  std::normal_distribution<float> g;
  std::vector<float> a(300), b(420);
  for (float& v : a) v = g(rng);
  for (float& v : b) v = g(rng);
  const WarpPath p = dtw(oneDim(a), oneDim(b));
  ASSERT_FALSE(p.empty());
  EXPECT_EQ(p.front().a, 0u);
  EXPECT_EQ(p.front().b, 0u);
  EXPECT_EQ(p.back().a, 299u);
  EXPECT_EQ(p.back().b, 419u);
  for (std::size_t i = 1; i < p.size(); ++i) {
    const std::size_t da = p[i].a - p[i - 1].a, db = p[i].b - p[i - 1].b;
    EXPECT_TRUE((da == 1 || da == 0) && (db == 1 || db == 0) && da + db > 0) << i;
  }
}

/// A smooth random signal and the same signal played back through a known warp.
struct Warped {
  std::vector<float> x, y;
  std::vector<double> truth;  ///< for each frame of x, its position in y
};

Warped warpedPair(std::size_t n) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  // A random walk, smoothed: neighbouring frames alike, as speech features are.
  std::vector<double> walk(n);
  double v = 0.0;
  for (double& w : walk) w = v = 0.9 * v + g(rng);
  const auto sampleAt = [&](double pos) {
    const double p = std::clamp(pos, 0.0, static_cast<double>(n - 1));
    const auto i = static_cast<std::size_t>(p);
    const double f = p - static_cast<double>(i);
    return i + 1 < n ? (1 - f) * walk[i] + f * walk[i + 1] : walk[n - 1];
  };
  Warped w;
  for (std::size_t i = 0; i < n; ++i) w.x.push_back(static_cast<float>(walk[i]));
  // y(t) = x(u(t)), u slower then faster (1.3× as long overall) and monotone.
  const std::size_t m = n * 13 / 10;
  std::vector<double> u(m);
  for (std::size_t j = 0; j < m; ++j) {
    const double t = static_cast<double>(j) / static_cast<double>(m - 1);
    u[j] = (t + 0.08 * std::sin(2.0 * std::numbers::pi * t)) * static_cast<double>(n - 1);
    w.y.push_back(static_cast<float>(sampleAt(u[j])));
  }
  for (std::size_t i = 0; i < n; ++i) {
    // Where u crosses i, interpolated between the two frames around it.
    const auto it = std::lower_bound(u.begin(), u.end(), static_cast<double>(i));
    const std::size_t j = std::min<std::size_t>(static_cast<std::size_t>(it - u.begin()), m - 1);
    const double f =
        j > 0 && u[j] > u[j - 1] ? (u[j] - static_cast<double>(i)) / (u[j] - u[j - 1]) : 0.0;
    w.truth.push_back(static_cast<double>(j) - std::clamp(f, 0.0, 1.0));
  }
  return w;
}

TEST(Dtw, MultiResolutionRecoversAKnownWarp) {
  const Warped w = warpedPair(2000);
  const WarpPath p = dtw(oneDim(w.x), oneDim(w.y), 16);
  const WarpMap map(p, 1.0);  // one "second" per frame
  double worst = 0.0;
  for (std::size_t i = 10; i + 10 < w.x.size(); ++i)
    worst = std::max(worst, std::abs(map(static_cast<double>(i)) - w.truth[i]));
  EXPECT_LT(worst, 3.0);  // frames
}

TEST(Dtw, MultiResolutionFindsTheFullSearchsPath) {
  // Short enough for the full search as a reference: the banded one finds the same cost.
  const Warped w = warpedPair(400);
  const Features x = oneDim(w.x), y = oneDim(w.y);
  const auto total = [](const WarpPath& p) {
    double c = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
      c += (i > 0 && p[i].a != p[i - 1].a && p[i].b != p[i - 1].b ? 2.0 : 1.0) * double{p[i].cost};
    return c;
  };
  const double full = total(dtwInWindow(x, y, fullWindow(x.frames, y.frames)));
  const double banded = total(dtw(x, y, 8));
  EXPECT_NEAR(banded, full, 1e-3 * full + 1e-6);
}

TEST(WarpMap, MeansOfRowsInterpolatedBetweenFrames) {
  // Frame 0 → b 0; frame 1 → b 2 and 3 (mean 2.5); frame 2 → b 5.
  const WarpPath p = {{0, 0, 0}, {0, 1, 0}, {1, 2, 0}, {1, 3, 0}, {2, 4, 0}, {2, 5, 0}};
  const WarpMap map(p, 0.01);
  EXPECT_NEAR(map(0.0), 0.005, 1e-12);    // frame 0: b 0 and 1
  EXPECT_NEAR(map(0.01), 0.025, 1e-12);   // frame 1: 2.5 frames
  EXPECT_NEAR(map(0.015), 0.035, 1e-12);  // halfway between 2.5 and 4.5
  EXPECT_NEAR(map(0.02), 0.045, 1e-12);
  EXPECT_NEAR(map(1.0), 0.045, 1e-12);  // clamped at the end
  double last = -1.0;
  for (double t = 0.0; t < 0.03; t += 0.001) {
    EXPECT_GE(map(t), last);
    last = map(t);
  }
}

}  // namespace
}  // namespace faceanim::audio
