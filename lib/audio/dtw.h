#pragma once

#include <cstddef>
#include <vector>

#include "audio/features.h"

// Dynamic time warping of two feature sequences (docs/audio.md, "A recorded voice"), in
// memory linear in their length: a multi-resolution search (FastDTW, Salvador & Chan
// 2007) that aligns halved sequences first and refines within a band around their path.

namespace faceanim::audio {

/// One step of a warp path: frame `a` of the first sequence with frame `b` of the second,
/// and the local distance of the two frames.
struct WarpStep {
  std::size_t a = 0;
  std::size_t b = 0;
  float cost = 0.0f;
};

/// A path from (0, 0) to (n − 1, m − 1), each step moving one frame on either sequence or
/// on both (a and b never decrease).
using WarpPath = std::vector<WarpStep>;

/// The columns [lo, hi] (inclusive) of every row the search may visit.
struct RowRange {
  std::size_t lo = 0;
  std::size_t hi = 0;
};

/// Euclidean distance of frame i of `x` and frame j of `y` (same dims).
float frameDistance(const Features& x, std::size_t i, const Features& y, std::size_t j);

/// The warp path of least total cost within `window` (one range per frame of `x`, lo and
/// hi non-decreasing, row 0 holding column 0 and the last row column m − 1), with the
/// symmetric step weights: a diagonal step costs 2·d, a step along one sequence d
/// (Sakoe & Chiba 1978, the symmetric form, eq. 19). Memory: the window's cells.
WarpPath dtwInWindow(const Features& x, const Features& y, const std::vector<RowRange>& window);

/// The full window: every column in every row (quadratic memory; for short sequences).
std::vector<RowRange> fullWindow(std::size_t n, std::size_t m);

/// The warp path by multi-resolution search: sequences longer than a few times `radius`
/// are halved (neighbouring frames averaged), aligned, and the coarse path, projected to
/// this resolution and widened by `radius` frames, is the window here. Memory and time
/// O((n + m) · radius). Empty when either sequence is empty.
WarpPath dtw(const Features& x, const Features& y, std::size_t radius = 16);

/// Maps times on the first sequence's clock to the second's through a warp path: frame i
/// (centred at i · hopSec) goes to the mean of the b frames its steps pair it with, and
/// times between frames are interpolated linearly, so the map is monotone and continuous.
class WarpMap {
 public:
  WarpMap(const WarpPath& path, double hopSec);
  /// The time on the second clock for `timeSec` on the first (clamped to the path's ends).
  double operator()(double timeSec) const;

 private:
  std::vector<double> positions_;  ///< per frame of the first sequence, in frames of the second
  double hopSec_;
};

}  // namespace faceanim::audio
