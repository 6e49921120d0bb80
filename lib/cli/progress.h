#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <string_view>

namespace faceanim::cli {

/// Progress of a long run on stderr: a one-line bar redrawn in place when stderr is a
/// terminal (frames done, frames per second, time left), one line per stage otherwise
/// (so logs stay readable), nothing when quiet.
class Progress {
 public:
  enum class Mode { kQuiet, kLines, kBar };

  /// kBar when `stream` is a terminal, kLines otherwise, kQuiet when `quiet`.
  static Mode detect(std::FILE* stream, bool quiet);

  explicit Progress(Mode mode, std::FILE* stream = stderr);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// A stage line ("parsing examples/paper.txt", "rendering 97 frames", …). In bar mode
  /// it clears the bar first.
  void stage(std::string_view message);
  /// Starts counting `total` frames.
  void begin(int total);
  /// One more frame is complete.
  void frameDone();
  /// The last frame is done: the bar ends with its totals (or, in line mode, one
  /// summary line).
  void end();

  Mode mode() const { return mode_; }
  /// The bar text for `done` of `total` after `elapsedSec`, e.g.
  /// "[##########----------]  50/100 frames  12.5 fps  0:04 left" (for tests).
  static std::string barText(int done, int total, double elapsedSec, int width = 30);

 private:
  void draw(bool force);

  Mode mode_;
  std::FILE* stream_;
  int total_ = 0;
  int done_ = 0;
  bool barShown_ = false;
  std::chrono::steady_clock::time_point start_{};
  std::chrono::steady_clock::time_point lastDraw_{};
  int lastLinePercent_ = 0;
};

}  // namespace faceanim::cli
