#include "output/frame_writer.h"

#include <utility>

namespace faceanim::output {

FrameWriter::FrameWriter(WriteOptions options, std::size_t maxQueued)
    : options_(options), maxQueued_(maxQueued == 0 ? 1 : maxQueued), thread_([this] { run(); }) {}

FrameWriter::~FrameWriter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void FrameWriter::rethrowLocked(std::unique_lock<std::mutex>& lock) {
  if (error_) {
    std::exception_ptr e = error_;
    lock.unlock();
    std::rethrow_exception(e);
  }
}

void FrameWriter::submit(std::filesystem::path path, core::Image image) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return error_ || queue_.size() < maxQueued_; });
  rethrowLocked(lock);
  queue_.push_back({std::move(path), std::move(image)});
  lock.unlock();
  changed_.notify_all();
}

void FrameWriter::finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return error_ || (queue_.empty() && !busy_); });
  rethrowLocked(lock);
}

core::Image FrameWriter::takeSpare() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (spare_.empty()) return {};
  core::Image image = std::move(spare_.back());
  spare_.pop_back();
  return image;
}

std::size_t FrameWriter::written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

void FrameWriter::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return stop_ || !queue_.empty(); });
    if (queue_.empty() || error_) {
      if (stop_) return;
      queue_.clear();
      changed_.notify_all();
      continue;
    }
    Job job = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    changed_.notify_all();
    std::exception_ptr failure;
    try {
      writeImage(job.path, job.image, options_);
    } catch (...) {
      failure = std::current_exception();
    }
    lock.lock();
    busy_ = false;
    if (failure) {
      if (!error_) error_ = failure;
      queue_.clear();
    } else {
      ++written_;
      // Never more images than the queue can hold plus the one being rendered.
      if (spare_.size() < maxQueued_ + 1) spare_.push_back(std::move(job.image));
    }
    changed_.notify_all();
  }
}

}  // namespace faceanim::output
