// Host-memory policy for the device a program runs on.
#pragma once

namespace relume::gpu {
class Device;
}

namespace relume::platform {

// On a CPU device (lavapipe) keep freed heap memory instead of returning it to the kernel after every
// frame: llvmpipe allocates and frees its per-frame scene memory in 64 KiB blocks, and glibc's default
// 128 KiB trim threshold makes every frame fault them in again (docs/PERFORMANCE.md: 3-10x per object).
// A no-op on real GPUs. Process-wide: call once, after choosing the device.
void tune_allocator_for(const gpu::Device& device);

}  // namespace relume::platform
