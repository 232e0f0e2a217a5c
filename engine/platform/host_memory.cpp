#include "engine/platform/host_memory.h"

#include <malloc.h>

#include "engine/gpu/context.h"

namespace relume::platform {

void tune_allocator_for(const gpu::Device& device) {
  if (device.info().type == VK_PHYSICAL_DEVICE_TYPE_CPU) mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

}  // namespace relume::platform
