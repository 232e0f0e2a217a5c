// The swapchain of a window and the frame loop around it: two frames in flight, each with its fence,
// command pool and acquire semaphore; one present semaphore per swapchain image.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <vulkan/vulkan_core.h>

#include "engine/gpu/constants.h"
#include "engine/gpu/handle.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/target.h"
#include "engine/image/cpu_image.h"

namespace relume::gpu {
class Device;
}

namespace relume::platform {

class Window;

struct SwapchainDesc {
  bool vsync = true;  // FIFO; otherwise MAILBOX or IMMEDIATE where the surface offers them
  // 8-bit UNORM before sRGB: for a renderer that writes display-encoded values itself (runtime::Renderer,
  // like the PNGs of `relume render`), so blending happens on the same values as headless.
  bool prefer_unorm = false;
};

enum class FrameResult {
  presented,
  skipped,  // minimised or out of date: nothing was drawn, try again after events
};

class Swapchain {
 public:
  Swapchain(const gpu::Device& device, VkSurfaceKHR surface, Window& window, const SwapchainDesc& desc = {});
  ~Swapchain();
  Swapchain(const Swapchain&) = delete;
  Swapchain& operator=(const Swapchain&) = delete;

  FrameResult draw(const gpu::RecordFrame& record);
  // The next presented frame is also copied to the CPU (screenshots, tests); take it afterwards.
  void request_capture() { capture_requested_ = true; }
  std::optional<CpuImage> take_capture() { return std::exchange(capture_, std::nullopt); }

  VkFormat format() const { return format_; }
  VkExtent2D extent() const { return extent_; }
  uint32_t rebuild_count() const { return rebuild_count_; }
  uint64_t frames_presented() const { return frames_presented_; }
  // The frame-in-flight slot (< gpu::kFramesInFlight) that draw() records next, and is recording inside
  // its callback: what a renderer keeping per-slot buffers takes as its slot, since the slot's fence
  // has been waited on before the callback runs.
  uint32_t frame_slot() const { return slot_; }

 private:
  struct FrameSlot {
    gpu::UniqueFence in_flight;
    gpu::UniqueSemaphore image_acquired;
    gpu::UniqueCommandPool pool;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
  };
  struct SwapImage {
    VkImage image = VK_NULL_HANDLE;
    gpu::UniqueImageView view;
    gpu::UniqueSemaphore render_done;
  };

  // Returns false when the window has no area (minimised): no swapchain can exist then.
  bool rebuild();

  const gpu::Device& device_;
  VkSurfaceKHR surface_;
  Window& window_;
  SwapchainDesc desc_;
  gpu::UniqueSwapchain swapchain_;
  std::vector<SwapImage> images_;
  std::array<FrameSlot, gpu::kFramesInFlight> slots_;
  uint32_t slot_ = 0;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  VkColorSpaceKHR color_space_ = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
  VkExtent2D extent_{};
  bool capture_supported_ = false;
  bool capture_requested_ = false;
  bool needs_rebuild_ = true;
  std::optional<CpuImage> capture_;
  uint32_t rebuild_count_ = 0;
  uint64_t frames_presented_ = 0;
};

// The surface format preference: 8-bit sRGB (BGRA, then RGBA), with prefer_unorm 8-bit UNORM (BGRA,
// then RGBA) first, always in the sRGB colour space; else whatever comes first.
VkSurfaceFormatKHR choose_surface_format(const std::vector<VkSurfaceFormatKHR>& formats, bool prefer_unorm = false);
// Extent for a surface: its current extent when fixed, else the framebuffer size clamped to its limits.
VkExtent2D choose_extent(const VkSurfaceCapabilitiesKHR& caps, VkExtent2D framebuffer);

}  // namespace relume::platform
