// Deferred destruction across frames in flight (Granite's per-frame deletion queues): an object that a
// recorded frame may still read is retired instead of destroyed, and lives until the GPU is done.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace relume::gpu {

// What is retired while frame slot s is recorded is destroyed when slot s is recorded again: by then
// the slot's fence has been waited on, and a fence signal covers every earlier submission on the
// queue, so no frame that could use the object is still running. The rest goes with the list (its
// owner must outlive the frames in flight, as for any Vulkan object it owns).
class RetireList {
 public:
  explicit RetireList(uint32_t frames_in_flight) : slots_(frames_in_flight ? frames_in_flight : 1) {}

  // Call when recording of `slot` begins, after its fence was waited on: destroys what was retired
  // the last time this slot was recorded.
  void begin_frame(uint32_t slot) {
    if (slot >= slots_.size())
      throw std::invalid_argument("retire list: frame slot " + std::to_string(slot) + " >= frames in flight");
    current_ = slot;
    slots_[current_].clear();
  }

  // Keeps `object` (an owner: a handle, a gpu::Image, a unique_ptr...) alive until the current slot
  // is recorded again.
  template <class T>
  void retire(T object) {
    slots_[current_].push_back(std::make_shared<T>(std::move(object)));
  }

 private:
  // shared_ptr<void> keeps the deleter of the real type: one list for objects of any type.
  std::vector<std::vector<std::shared_ptr<void>>> slots_;
  uint32_t current_ = 0;
};

}  // namespace relume::gpu
