#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "core/image.h"
#include "output/image_writer.h"

namespace faceanim::output {

/// Writes frames on a background thread so that PNG compression overlaps the tracing
/// of the next frame. The queue is bounded (submit blocks while `maxQueued` frames
/// wait). The first write error is kept and rethrown by the next submit(), by
/// finish(), or (if neither is called again) swallowed by the destructor, which always
/// joins the thread.
class FrameWriter {
 public:
  explicit FrameWriter(WriteOptions options, std::size_t maxQueued = 2);
  ~FrameWriter();
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  /// Queues `image` to be written to `path` (moved in; pass a copy to keep it).
  /// Rethrows an earlier write's error (core::IoError), after which nothing more is
  /// written.
  void submit(std::filesystem::path path, core::Image image);

  /// The image of a frame already written, to render the next frame into: its buffer
  /// (33 MB of floats at 1920×1080) is reused instead of allocated and zeroed anew for
  /// every frame. An empty Image while none is free (render() then sizes it).
  core::Image takeSpare();

  /// Waits until every queued frame is written; rethrows the first error.
  void finish();

  /// How many frames have been written so far.
  std::size_t written() const;

 private:
  struct Job {
    std::filesystem::path path;
    core::Image image;
  };
  void run();
  void rethrowLocked(std::unique_lock<std::mutex>& lock);

  WriteOptions options_;
  std::size_t maxQueued_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Job> queue_;
  std::vector<core::Image> spare_;  ///< written frames' images, for takeSpare()
  bool busy_ = false;
  bool stop_ = false;
  std::size_t written_ = 0;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace faceanim::output
