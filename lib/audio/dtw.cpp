#include "audio/dtw.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace faceanim::audio {

float frameDistance(const Features& x, std::size_t i, const Features& y, std::size_t j) {
  const float* p = x.row(i);
  const float* q = y.row(j);
  float sum = 0.0f;
  for (std::size_t k = 0; k < x.dims; ++k) sum += (p[k] - q[k]) * (p[k] - q[k]);
  return std::sqrt(sum);
}

std::vector<RowRange> fullWindow(std::size_t n, std::size_t m) {
  return std::vector<RowRange>(n, RowRange{0, m == 0 ? 0 : m - 1});
}

WarpPath dtwInWindow(const Features& x, const Features& y, const std::vector<RowRange>& window) {
  const std::size_t n = x.frames, m = y.frames;
  if (n == 0 || m == 0) return {};
  assert(window.size() == n && window.front().lo == 0 && window.back().hi == m - 1);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Accumulated cost of every cell of the window, row by row.
  std::vector<std::size_t> offset(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) offset[i + 1] = offset[i] + (window[i].hi - window[i].lo + 1);
  std::vector<double> acc(offset[n], kInf);
  const auto cell = [&](std::size_t i, std::size_t j) -> double {
    if (j < window[i].lo || j > window[i].hi) return kInf;
    return acc[offset[i] + (j - window[i].lo)];
  };
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = window[i].lo; j <= window[i].hi; ++j) {
      const double d = frameDistance(x, i, y, j);
      double best = kInf;
      if (i == 0 && j == 0) {
        best = d;
      } else {
        if (i > 0 && j > 0) best = std::min(best, cell(i - 1, j - 1) + 2.0 * d);
        if (i > 0) best = std::min(best, cell(i - 1, j) + d);
        if (j > 0 && j > window[i].lo)
          best = std::min(best, acc[offset[i] + (j - 1 - window[i].lo)] + d);
      }
      acc[offset[i] + (j - window[i].lo)] = best;
    }
  }
  // Back from the end, each step to the predecessor that gave the cell its cost.
  WarpPath path;
  std::size_t i = n - 1, j = m - 1;
  while (true) {
    path.push_back({i, j, frameDistance(x, i, y, j)});
    if (i == 0 && j == 0) break;
    const double d = path.back().cost;
    const double diag = i > 0 && j > 0 ? cell(i - 1, j - 1) : kInf;
    const double up = i > 0 ? cell(i - 1, j) : kInf;
    const double left = j > 0 ? cell(i, j - 1) : kInf;
    // The predecessor whose cost plus this step's is this cell's (the diagonal first).
    const double viaDiag = diag + 2.0 * d, viaUp = up + d, viaLeft = left + d;
    const double best = std::min({viaDiag, viaUp, viaLeft});
    if (best == kInf) break;  // a window that does not connect: cannot happen with valid input
    if (viaDiag == best) {
      --i;
      --j;
    } else if (viaUp == best) {
      --i;
    } else {
      --j;
    }
  }
  std::reverse(path.begin(), path.end());
  return path;
}

namespace {

/// Every two neighbouring frames averaged (the last alone when the count is odd).
Features halve(const Features& f) {
  Features h;
  h.dims = f.dims;
  h.frames = (f.frames + 1) / 2;
  h.values.assign(h.frames * h.dims, 0.0f);
  for (std::size_t i = 0; i < h.frames; ++i) {
    const std::size_t a = 2 * i, b = std::min(2 * i + 1, f.frames - 1);
    for (std::size_t k = 0; k < f.dims; ++k) h.row(i)[k] = 0.5f * (f.row(a)[k] + f.row(b)[k]);
  }
  return h;
}

}  // namespace

WarpPath dtw(const Features& x, const Features& y, std::size_t radius) {
  const std::size_t n = x.frames, m = y.frames;
  if (n == 0 || m == 0) return {};
  const std::size_t minSize = std::max<std::size_t>(4 * radius, 32);
  if (n <= minSize || m <= minSize) return dtwInWindow(x, y, fullWindow(n, m));
  const WarpPath coarse = dtw(halve(x), halve(y), radius);
  // The coarse path's cells, each covering 2×2 cells here, then widened by `radius`.
  std::vector<RowRange> window(n, RowRange{m, 0});
  for (const WarpStep& s : coarse) {
    for (std::size_t di = 0; di < 2; ++di) {
      const std::size_t i = std::min(2 * s.a + di, n - 1);
      window[i].lo = std::min(window[i].lo, std::min(2 * s.b, m - 1));
      window[i].hi = std::max(window[i].hi, std::min(2 * s.b + 1, m - 1));
    }
  }
  std::vector<RowRange> wide(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t first = i >= radius ? i - radius : 0, last = std::min(n - 1, i + radius);
    std::size_t lo = m, hi = 0;
    for (std::size_t r = first; r <= last; ++r) {
      lo = std::min(lo, window[r].lo);
      hi = std::max(hi, window[r].hi);
    }
    wide[i] = {lo >= radius ? lo - radius : 0, std::min(m - 1, hi + radius)};
  }
  // Monotone edges (only ever widened), with the path's two ends inside.
  for (std::size_t i = n - 1; i-- > 0;) wide[i].lo = std::min(wide[i].lo, wide[i + 1].lo);
  for (std::size_t i = 1; i < n; ++i) wide[i].hi = std::max(wide[i].hi, wide[i - 1].hi);
  wide.front().lo = 0;
  wide.back().hi = m - 1;
  return dtwInWindow(x, y, wide);
}

WarpMap::WarpMap(const WarpPath& path, double hopSec) : hopSec_(hopSec) {
  if (path.empty()) return;
  const std::size_t n = path.back().a + 1;
  std::vector<double> sum(n, 0.0);
  std::vector<double> count(n, 0.0);
  for (const WarpStep& s : path) {
    sum[s.a] += static_cast<double>(s.b);
    count[s.a] += 1.0;
  }
  positions_.resize(n);
  for (std::size_t i = 0; i < n; ++i) positions_[i] = sum[i] / count[i];  // every row has a step
}

double WarpMap::operator()(double timeSec) const {
  if (positions_.empty()) return timeSec;
  const double x = std::clamp(timeSec / hopSec_, 0.0, static_cast<double>(positions_.size() - 1));
  const auto i = static_cast<std::size_t>(std::floor(x));
  if (i + 1 >= positions_.size()) return positions_.back() * hopSec_;
  const double f = x - static_cast<double>(i);
  return ((1.0 - f) * positions_[i] + f * positions_[i + 1]) * hopSec_;
}

}  // namespace faceanim::audio
