#include "cli/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace faceanim::cli {
namespace {

std::string clock(double sec) {
  const long s = std::lround(std::max(0.0, sec));
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

Progress::Mode Progress::detect(std::FILE* stream, bool quiet) {
  if (quiet) return Mode::kQuiet;
  return ::isatty(::fileno(stream)) ? Mode::kBar : Mode::kLines;
}

Progress::Progress(Mode mode, std::FILE* stream) : mode_(mode), stream_(stream) {}

Progress::~Progress() {
  if (barShown_) {
    std::fputs("\n", stream_);
    std::fflush(stream_);
  }
}

std::string Progress::barText(int done, int total, double elapsedSec, int width) {
  const double frac = total > 0 ? static_cast<double>(done) / total : 1.0;
  const int filled = static_cast<int>(std::floor(frac * width));
  std::string bar(static_cast<size_t>(filled), '#');
  bar.append(static_cast<size_t>(width - filled), '-');
  const double fps = elapsedSec > 0.0 ? done / elapsedSec : 0.0;
  std::string left = "--:--";
  if (done > 0 && fps > 0.0) left = clock((total - done) / fps);
  const int digits = static_cast<int>(std::to_string(total).size());
  return fmt::format("[{}] {:>{}}/{} frames  {:.1f} fps  {} left", bar, done, digits, total, fps, left);
}

void Progress::stage(std::string_view message) {
  if (mode_ == Mode::kQuiet) return;
  if (barShown_) {
    std::fputs("\r\033[K", stream_);
    barShown_ = false;
  }
  fmt::print(stream_, "faceanim: {}\n", message);
  std::fflush(stream_);
}

void Progress::begin(int total) {
  total_ = total;
  done_ = 0;
  start_ = std::chrono::steady_clock::now();
  lastDraw_ = start_;
  lastLinePercent_ = 0;
  draw(true);
}

void Progress::frameDone() {
  ++done_;
  draw(done_ == total_);
}

void Progress::end() {
  const double sec = secondsSince(start_);
  if (mode_ == Mode::kBar) {
    draw(true);
    std::fputs("\n", stream_);
    barShown_ = false;
    std::fflush(stream_);
  } else if (mode_ == Mode::kLines) {
    fmt::print(stream_, "faceanim: {} frames in {:.1f} s ({:.1f} fps)\n", done_, sec,
               sec > 0.0 ? done_ / sec : 0.0);
    std::fflush(stream_);
  }
}

void Progress::draw(bool force) {
  if (mode_ == Mode::kQuiet) return;
  const auto now = std::chrono::steady_clock::now();
  if (mode_ == Mode::kBar) {
    if (!force && now - lastDraw_ < std::chrono::milliseconds(100)) return;
    lastDraw_ = now;
    fmt::print(stream_, "\r{}\033[K", barText(done_, total_, secondsSince(start_)));
    barShown_ = true;
    std::fflush(stream_);
  } else if (total_ > 0) {
    // Line mode: a line at every quarter, no carriage returns in logs.
    const int percent = done_ * 100 / total_;
    if (percent >= lastLinePercent_ + 25 && done_ < total_) {
      lastLinePercent_ = percent / 25 * 25;
      fmt::print(stream_, "faceanim: {}/{} frames\n", done_, total_);
      std::fflush(stream_);
    }
  }
}

}  // namespace faceanim::cli
