#include "cli/frame_writer.h"

namespace relume::cli {

FrameWriter::FrameWriter(ImageWriteOptions options, size_t max_pending)
    : options_(options), max_pending_(max_pending ? max_pending : 1), thread_([this] { run(); }) {}

FrameWriter::~FrameWriter() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void FrameWriter::push(std::filesystem::path file, CpuImage image) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return error_ || queue_.size() < max_pending_; });
  if (error_) std::rethrow_exception(error_);
  queue_.emplace_back(std::move(file), std::move(image));
  changed_.notify_all();
}

std::vector<std::filesystem::path> FrameWriter::take_written() {
  std::lock_guard lock(mutex_);
  return std::exchange(written_, {});
}

void FrameWriter::finish() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return error_ || (queue_.empty() && !busy_); });
  if (error_) std::rethrow_exception(error_);
}

void FrameWriter::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping, nothing left
    auto [file, image] = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    std::exception_ptr failed;
    try {
      write_image_file(file, image, options_);
    } catch (...) {
      failed = std::current_exception();
    }
    lock.lock();
    busy_ = false;
    if (failed) {
      if (!error_) error_ = failed;
      queue_.clear();  // a sequence stops at its first failed frame
    } else {
      written_.push_back(std::move(file));
    }
    changed_.notify_all();
  }
}

}  // namespace relume::cli
