// Faults injected on purpose, to test that each one ends in a clear error and an orderly exit: the
// Nth device-memory allocation from process start fails with VK_ERROR_OUT_OF_DEVICE_MEMORY, the Nth
// queue submission reports VK_ERROR_DEVICE_LOST, or the Nth fence wait VK_TIMEOUT. Off unless
// RELUME_FAULT_INJECTION names one ("device-memory:N", "device-lost:N", "timeout:N"; docs/TESTING.md),
// so a product run never pays more than one relaxed load per call site.
#pragma once

#include <cstdint>

#include <vulkan/vulkan_core.h>

namespace relume::gpu {

enum class FaultSite : uint8_t { device_memory, submit, fence_wait };

// The result the call at `site` should see: VK_SUCCESS (make the real call) or the injected failure.
VkResult injected_fault(FaultSite site);

// The plan RELUME_FAULT_INJECTION states, checked strictly at device creation: anything else is a
// usage error naming the variable.
void check_fault_injection_setting();

}  // namespace relume::gpu
