// Tunables of the Vulkan backend, each with its reason (Filament's VulkanConstants.h).
#pragma once

#include <cstdint>

#include <vulkan/vulkan_core.h>

namespace relume::gpu {

// Dynamic rendering and synchronization2 are core in 1.3; every current desktop driver and lavapipe
// 22.3 have it, and it removes render-pass objects from the backend.
inline constexpr uint32_t kRequiredApiVersion = VK_API_VERSION_1_3;

// A fence wait longer than this is treated as a hung GPU: lavapipe renders a 4K frame in well under a
// second, so a minute means something is wrong. RELUME_GPU_TIMEOUT_S overrides it.
inline constexpr uint64_t kDefaultFenceTimeoutNs = 60ull * 1000 * 1000 * 1000;
inline constexpr double kMaxGpuTimeoutS = 365.0 * 24 * 3600;  // RELUME_GPU_TIMEOUT_S's upper bound

// Two frames in flight: the CPU records frame N+1 while the GPU renders frame N, no more latency.
inline constexpr uint32_t kFramesInFlight = 2;

inline constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

}  // namespace relume::gpu
