// "Give me a target, present it": rendering code records into a FrameTarget and does not know
// whether it is an offscreen image (headless, read back to the CPU) or a swapchain image (a window).
#pragma once

#include <functional>
#include <span>

#include <vulkan/vulkan_core.h>

#include "engine/gpu/resources.h"
#include "engine/image/cpu_image.h"

namespace relume::gpu {

class Device;

struct FrameTarget {
  VkImage color_image = VK_NULL_HANDLE;
  VkImageView color_view = VK_NULL_HANDLE;
  VkFormat color_format = VK_FORMAT_UNDEFINED;
  VkImageView depth_view = VK_NULL_HANDLE;  // null when the target has no depth
  VkFormat depth_format = VK_FORMAT_UNDEFINED;
  VkExtent2D extent{};
};

// Records commands that draw into the target; the target is in COLOR_ATTACHMENT_OPTIMAL (and depth in
// DEPTH_ATTACHMENT_OPTIMAL) on entry and must be left so.
using RecordFrame = std::function<void(VkCommandBuffer, const FrameTarget&)>;

struct ClearValue {
  float color[4] = {0, 0, 0, 0};
  float depth = 1.0f;
};
// One attachment of a dynamic-rendering scope.
VkRenderingAttachmentInfo attachment(VkImageView view, VkImageLayout layout, VkAttachmentLoadOp load,
                                     VkAttachmentStoreOp store, VkClearValue clear = {});
// Begins dynamic rendering over the whole extent, with viewport and scissor to match.
void begin_rendering(VkCommandBuffer cmd, VkExtent2D extent, std::span<const VkRenderingAttachmentInfo> colors,
                     const VkRenderingAttachmentInfo* depth);
// The same for a frame target, cleared: its colour, and its depth when it has one.
void begin_rendering(VkCommandBuffer cmd, const FrameTarget& target, const ClearValue& clear = {});
void end_rendering(VkCommandBuffer cmd);

struct OffscreenDesc {
  uint32_t width = 0;
  uint32_t height = 0;
  VkFormat color_format = VK_FORMAT_R8G8B8A8_SRGB;
  VkFormat depth_format = VK_FORMAT_UNDEFINED;  // e.g. VK_FORMAT_D32_SFLOAT
};

// The headless platform: colour (and optional depth) images rendered to and read back.
class OffscreenTarget {
 public:
  OffscreenTarget(const Device& device, const OffscreenDesc& desc);
  FrameTarget target() const;
  // Records, submits and waits (bounded): one offline frame.
  void render(const RecordFrame& record);
  // RGBA, 8 bits per channel for 8-bit formats; float for depth.
  CpuImage read_color() const;
  CpuImage read_depth() const;

 private:
  const Device& device_;
  Image color_;
  Image depth_;
  bool rendered_ = false;
};

// Converts read-back texels of `format` into a CPU image (BGRA is swizzled to RGBA).
CpuImage texels_to_image(VkFormat format, VkExtent2D extent, std::vector<std::byte> texels);

}  // namespace relume::gpu
