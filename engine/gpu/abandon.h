// After a wait for the GPU has timed out or found the device lost, the GPU may still be running (or
// never finish) what was submitted: freeing those objects crashes inside the driver, and waiting for the
// device to go idle never returns. From then on every Relume owner leaves its Vulkan objects to the
// process's exit and waits for idle are skipped; the error that was thrown reports what happened.
#pragma once

#include <atomic>

namespace relume::gpu {

inline std::atomic<bool>& gpu_abandoned_flag() {
  static std::atomic<bool> abandoned{false};
  return abandoned;
}
inline bool gpu_abandoned() { return gpu_abandoned_flag().load(std::memory_order_acquire); }
inline void abandon_gpu() { gpu_abandoned_flag().store(true, std::memory_order_release); }

}  // namespace relume::gpu
