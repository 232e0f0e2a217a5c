// Frames written to PNG on a thread of their own, so the next frame renders while the last one is
// compressed (PNG writing took 41% of `relume render`'s time on one thread). At most `max_pending`
// frames wait, so memory stays bounded; a failed write stops the sequence with its error.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "engine/image/cpu_image.h"

namespace relume::cli {

class FrameWriter {
 public:
  explicit FrameWriter(ImageWriteOptions options, size_t max_pending = 2);
  ~FrameWriter();  // waits for the frames still queued; errors then are dropped (call finish() to see them)
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  // Queues a frame; blocks while max_pending wait. Rethrows an earlier write's error.
  void push(std::filesystem::path file, CpuImage image);
  // The files written since the last call, in order.
  std::vector<std::filesystem::path> take_written();
  // Waits until every queued frame is written; rethrows the first error.
  void finish();

 private:
  void run();

  ImageWriteOptions options_;
  size_t max_pending_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::pair<std::filesystem::path, CpuImage>> queue_;
  std::vector<std::filesystem::path> written_;
  std::exception_ptr error_;
  bool busy_ = false, stopping_ = false;
  std::thread thread_;  // last: started once everything above exists
};

}  // namespace relume::cli
