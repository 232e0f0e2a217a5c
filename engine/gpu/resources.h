// Buffers and images with their memory, and the few ways data moves between them and the CPU.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include <vulkan/vulkan_core.h>

#include "engine/gpu/handle.h"

namespace relume::gpu {

class Device;

// The first memory type allowed by `type_bits` that has all `required` flags, preferring one that
// also has the `preferred` flags. Plain data in and out, so the policy is testable without a GPU.
std::optional<uint32_t> find_memory_type(const VkPhysicalDeviceMemoryProperties& memory, uint32_t type_bits,
                                         VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred = 0);

enum class MemoryUse {
  gpu_only,  // device-local, written by transfers or rendering
  upload,    // host-visible and coherent, written by the CPU (staging, per-frame data)
  readback,  // host-visible, preferably cached, read by the CPU
};

struct BufferDesc {
  VkDeviceSize size = 0;
  VkBufferUsageFlags usage = 0;
  MemoryUse memory = MemoryUse::gpu_only;
  const char* debug_name = "buffer";
};

struct Buffer {
  UniqueBuffer buffer;
  UniqueMemory memory;
  VkDeviceSize size = 0;
  void* mapped = nullptr;  // persistently mapped for upload/readback buffers
  VkBuffer get() const { return buffer.get(); }
};

Buffer create_buffer(const Device& device, const BufferDesc& desc);
// Invalidates non-coherent readback memory so CPU reads see what the GPU wrote.
void invalidate_for_read(const Device& device, const Buffer& buffer);

struct ImageDesc {
  uint32_t width = 0;
  uint32_t height = 0;
  VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
  VkImageUsageFlags usage = 0;
  const char* debug_name = "image";
};

struct Image {
  UniqueImage image;
  UniqueMemory memory;
  UniqueImageView view;
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkExtent2D extent{};
  VkImageAspectFlags aspect = 0;
  VkImage get() const { return image.get(); }
};

Image create_image(const Device& device, const ImageDesc& desc);

bool is_depth_format(VkFormat format);
// The 8-bit sRGB formats: the hardware encodes what is written, so shaders must not encode again.
bool is_srgb_format(VkFormat format);
// Bytes per texel of the uncompressed formats the backend reads back or uploads; 0 for others.
uint32_t format_texel_size(VkFormat format);

// One image layout change with synchronization2 stages and accesses spelled out at the call site.
struct ImageTransition {
  VkImageLayout from = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImageLayout to = VK_IMAGE_LAYOUT_UNDEFINED;
  VkPipelineStageFlags2 src_stage = VK_PIPELINE_STAGE_2_NONE;
  VkAccessFlags2 src_access = VK_ACCESS_2_NONE;
  VkPipelineStageFlags2 dst_stage = VK_PIPELINE_STAGE_2_NONE;
  VkAccessFlags2 dst_access = VK_ACCESS_2_NONE;
};
void transition(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, const ImageTransition& t);

// The transitions several passes share, spelled once.
// A copy into the image is done; fragment shaders sample it from now on.
inline constexpr ImageTransition kCopiedToShaderRead{.from = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                                     .to = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                                                     .src_stage = VK_PIPELINE_STAGE_2_COPY_BIT,
                                                     .src_access = VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                                     .dst_stage = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                                                     .dst_access = VK_ACCESS_2_SHADER_SAMPLED_READ_BIT};
// A colour attachment whose old contents are discarded, after whatever last used it (an earlier pass,
// or the acquire semaphore's wait at COLOR_ATTACHMENT_OUTPUT).
inline constexpr ImageTransition kFreshColorAttachment{
    .from = VK_IMAGE_LAYOUT_UNDEFINED,
    .to = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
    .src_stage = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
    .src_access = VK_ACCESS_2_NONE,
    .dst_stage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
    .dst_access = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT};
// A depth attachment whose old contents are discarded, after the depth tests of whatever last used it.
inline constexpr VkPipelineStageFlags2 kDepthTestStages =
    VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
inline constexpr VkAccessFlags2 kDepthAttachmentAccess =
    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT;
inline constexpr ImageTransition kFreshDepthAttachment{.from = VK_IMAGE_LAYOUT_UNDEFINED,
                                                       .to = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                                                       .src_stage = kDepthTestStages,
                                                       .src_access = kDepthAttachmentAccess,
                                                       .dst_stage = kDepthTestStages,
                                                       .dst_access = kDepthAttachmentAccess};

// Copies `texels` (tightly packed rows) into the image through a staging buffer and leaves the image
// in SHADER_READ_ONLY_OPTIMAL for fragment shaders.
void upload_image(const Device& device, const Image& image, std::span<const std::byte> texels);

// Copies an image in `layout` into tightly packed rows on the CPU (the image is left in `layout`).
void read_image(const Device& device, const Image& image, VkImageLayout layout, std::span<std::byte> out);
// The same through a caller-owned readback buffer (MemoryUse::readback, TRANSFER_DST, at least the
// image's size), so a loop that reads many images does not allocate one buffer per read.
void read_image(const Device& device, const Image& image, VkImageLayout layout, std::span<std::byte> out,
                const Buffer& readback);

}  // namespace relume::gpu
