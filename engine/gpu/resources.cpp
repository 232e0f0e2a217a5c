#include "engine/gpu/resources.h"

#include <cstring>
#include <string>

#include "engine/gpu/context.h"
#include "engine/gpu/error.h"
#include "engine/gpu/fault_injection.h"

namespace relume::gpu {

std::optional<uint32_t> find_memory_type(const VkPhysicalDeviceMemoryProperties& memory, uint32_t type_bits,
                                         VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred) {
  std::optional<uint32_t> fallback;
  for (uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
    if (!(type_bits & (1u << i))) continue;
    VkMemoryPropertyFlags flags = memory.memoryTypes[i].propertyFlags;
    if ((flags & required) != required) continue;
    if ((flags & preferred) == preferred) return i;
    if (!fallback) fallback = i;
  }
  return fallback;
}

namespace {

struct MemoryFlags {
  VkMemoryPropertyFlags required;
  VkMemoryPropertyFlags preferred;
};

MemoryFlags flags_for(MemoryUse use) {
  switch (use) {
    case MemoryUse::upload: return {VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT, 0};
    case MemoryUse::readback: return {VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT, VK_MEMORY_PROPERTY_HOST_CACHED_BIT};
    case MemoryUse::gpu_only:
    default: return {0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT};
  }
}

UniqueMemory allocate(const Device& device, const VkMemoryRequirements& requirements, MemoryUse use, const char* name) {
  MemoryFlags flags = flags_for(use);
  std::optional<uint32_t> type =
      find_memory_type(device.info().memory, requirements.memoryTypeBits, flags.required, flags.preferred);
  if (!type)
    throw VulkanError(VK_ERROR_OUT_OF_DEVICE_MEMORY,
                      std::string("finding a memory type for ") + name + " (no type has the required properties)");
  VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  info.allocationSize = requirements.size;
  info.memoryTypeIndex = *type;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkResult result = injected_fault(FaultSite::device_memory);
  if (result == VK_SUCCESS) result = vkAllocateMemory(device.get(), &info, nullptr, &memory);
  check(result, std::string("allocating ") + std::to_string(requirements.size) + " bytes for " + name);
  return UniqueMemory(device.get(), memory);
}

}  // namespace

Buffer create_buffer(const Device& device, const BufferDesc& desc) {
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = desc.size;
  info.usage = desc.usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer raw = VK_NULL_HANDLE;
  check(vkCreateBuffer(device.get(), &info, nullptr, &raw), std::string("creating ") + desc.debug_name);

  Buffer buffer;
  buffer.buffer = UniqueBuffer(device.get(), raw);
  buffer.size = desc.size;
  VkMemoryRequirements requirements;
  vkGetBufferMemoryRequirements(device.get(), raw, &requirements);
  buffer.memory = allocate(device, requirements, desc.memory, desc.debug_name);
  check(vkBindBufferMemory(device.get(), raw, buffer.memory.get(), 0),
        std::string("binding memory to ") + desc.debug_name);
  if (desc.memory != MemoryUse::gpu_only)
    check(vkMapMemory(device.get(), buffer.memory.get(), 0, VK_WHOLE_SIZE, 0, &buffer.mapped),
          std::string("mapping ") + desc.debug_name);
  return buffer;
}

void invalidate_for_read(const Device& device, const Buffer& buffer) {
  VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE};
  range.memory = buffer.memory.get();
  range.size = VK_WHOLE_SIZE;
  check(vkInvalidateMappedMemoryRanges(device.get(), 1, &range), "invalidating readback memory");
}

bool is_depth_format(VkFormat format) {
  switch (format) {
    case VK_FORMAT_D16_UNORM:
    case VK_FORMAT_D32_SFLOAT:
    case VK_FORMAT_D24_UNORM_S8_UINT:
    case VK_FORMAT_D32_SFLOAT_S8_UINT:
    case VK_FORMAT_X8_D24_UNORM_PACK32: return true;
    default: return false;
  }
}

bool is_srgb_format(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R8_SRGB:
    case VK_FORMAT_R8G8_SRGB:
    case VK_FORMAT_R8G8B8_SRGB:
    case VK_FORMAT_B8G8R8_SRGB:
    case VK_FORMAT_R8G8B8A8_SRGB:
    case VK_FORMAT_B8G8R8A8_SRGB:
    case VK_FORMAT_A8B8G8R8_SRGB_PACK32: return true;
    default: return false;
  }
}

uint32_t format_texel_size(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R8_UNORM:
    case VK_FORMAT_R8_SRGB: return 1;
    case VK_FORMAT_R8G8_UNORM:
    case VK_FORMAT_R16_UNORM:
    case VK_FORMAT_R16_SFLOAT:
    case VK_FORMAT_D16_UNORM: return 2;
    case VK_FORMAT_R8G8B8A8_UNORM:
    case VK_FORMAT_R8G8B8A8_SRGB:
    case VK_FORMAT_B8G8R8A8_UNORM:
    case VK_FORMAT_B8G8R8A8_SRGB:
    case VK_FORMAT_A2B10G10R10_UNORM_PACK32:
    case VK_FORMAT_R16G16_UNORM:
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_D32_SFLOAT: return 4;
    case VK_FORMAT_R16G16B16A16_UNORM:
    case VK_FORMAT_R16G16B16A16_SNORM:
    case VK_FORMAT_R16G16B16A16_SFLOAT: return 8;
    case VK_FORMAT_R32G32B32A32_SFLOAT: return 16;
    default: return 0;
  }
}

Image create_image(const Device& device, const ImageDesc& desc) {
  if (desc.width == 0 || desc.height == 0 || desc.width > device.info().limits.maxImageDimension2D ||
      desc.height > device.info().limits.maxImageDimension2D)
    throw VulkanError(VK_ERROR_FORMAT_NOT_SUPPORTED,
                      std::string("creating ") + desc.debug_name + " of " + std::to_string(desc.width) + "x" +
                          std::to_string(desc.height) + " (the device allows 1.." +
                          std::to_string(device.info().limits.maxImageDimension2D) + ")");
  VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = desc.format;
  info.extent = {desc.width, desc.height, 1};
  info.mipLevels = 1;
  info.arrayLayers = 1;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = desc.usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImage raw = VK_NULL_HANDLE;
  check(vkCreateImage(device.get(), &info, nullptr, &raw), std::string("creating ") + desc.debug_name);

  Image image;
  image.image = UniqueImage(device.get(), raw);
  image.format = desc.format;
  image.extent = {desc.width, desc.height};
  image.aspect = is_depth_format(desc.format) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
  VkMemoryRequirements requirements;
  vkGetImageMemoryRequirements(device.get(), raw, &requirements);
  image.memory = allocate(device, requirements, MemoryUse::gpu_only, desc.debug_name);
  check(vkBindImageMemory(device.get(), raw, image.memory.get(), 0),
        std::string("binding memory to ") + desc.debug_name);

  VkImageViewCreateInfo view_info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  view_info.image = raw;
  view_info.viewType = VK_IMAGE_VIEW_TYPE_2D;
  view_info.format = desc.format;
  view_info.subresourceRange = {image.aspect, 0, 1, 0, 1};
  VkImageView view = VK_NULL_HANDLE;
  check(vkCreateImageView(device.get(), &view_info, nullptr, &view),
        std::string("creating the view of ") + desc.debug_name);
  image.view = UniqueImageView(device.get(), view);
  return image;
}

void transition(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, const ImageTransition& t) {
  VkImageMemoryBarrier2 barrier{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  barrier.srcStageMask = t.src_stage;
  barrier.srcAccessMask = t.src_access;
  barrier.dstStageMask = t.dst_stage;
  barrier.dstAccessMask = t.dst_access;
  barrier.oldLayout = t.from;
  barrier.newLayout = t.to;
  barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.image = image;
  barrier.subresourceRange = {aspect, 0, 1, 0, 1};
  VkDependencyInfo dependency{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dependency.imageMemoryBarrierCount = 1;
  dependency.pImageMemoryBarriers = &barrier;
  vkCmdPipelineBarrier2(cmd, &dependency);
}

namespace {
VkDeviceSize image_bytes(const Image& image) {
  uint32_t texel = format_texel_size(image.format);
  if (texel == 0) throw VulkanError(VK_ERROR_FORMAT_NOT_SUPPORTED, "copying an image of an unsupported format");
  return VkDeviceSize(image.extent.width) * image.extent.height * texel;
}

VkBufferImageCopy whole_image_copy(const Image& image) {
  VkBufferImageCopy region{};
  region.imageSubresource = {image.aspect, 0, 0, 1};
  region.imageExtent = {image.extent.width, image.extent.height, 1};
  return region;
}
}  // namespace

void upload_image(const Device& device, const Image& image, std::span<const std::byte> texels) {
  VkDeviceSize size = image_bytes(image);
  if (texels.size() != size)
    throw VulkanError(VK_ERROR_UNKNOWN, "uploading an image: got " + std::to_string(texels.size()) +
                                            " bytes, the image holds " + std::to_string(size));
  Buffer staging = create_buffer(device, {.size = size,
                                          .usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                          .memory = MemoryUse::upload,
                                          .debug_name = "staging buffer"});
  std::memcpy(staging.mapped, texels.data(), size);
  device.submit_once(
      [&](VkCommandBuffer cmd) {
        transition(cmd, image.get(), image.aspect,
                   {.from = VK_IMAGE_LAYOUT_UNDEFINED,
                    .to = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                    .dst_stage = VK_PIPELINE_STAGE_2_COPY_BIT,
                    .dst_access = VK_ACCESS_2_TRANSFER_WRITE_BIT});
        VkBufferImageCopy region = whole_image_copy(image);
        vkCmdCopyBufferToImage(cmd, staging.get(), image.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
        transition(cmd, image.get(), image.aspect, kCopiedToShaderRead);
      },
      "uploading an image");
}

void read_image(const Device& device, const Image& image, VkImageLayout layout, std::span<std::byte> out) {
  Buffer readback = create_buffer(device, {.size = image_bytes(image),
                                           .usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                           .memory = MemoryUse::readback,
                                           .debug_name = "readback buffer"});
  read_image(device, image, layout, out, readback);
}

void read_image(const Device& device, const Image& image, VkImageLayout layout, std::span<std::byte> out,
                const Buffer& readback) {
  VkDeviceSize size = image_bytes(image);
  if (out.size() != size)
    throw VulkanError(VK_ERROR_UNKNOWN, "reading an image back: the destination holds " + std::to_string(out.size()) +
                                            " bytes, the image " + std::to_string(size));
  if (readback.size < size || !readback.mapped)
    throw VulkanError(VK_ERROR_UNKNOWN, "reading an image back: the readback buffer is too small or not mapped");
  device.submit_once(
      [&](VkCommandBuffer cmd) {
        // Whatever wrote the image (rendering, a copy), its writes are made visible to the copy.
        transition(cmd, image.get(), image.aspect,
                   {.from = layout,
                    .to = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                    .src_stage = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                    .src_access = VK_ACCESS_2_MEMORY_WRITE_BIT,
                    .dst_stage = VK_PIPELINE_STAGE_2_COPY_BIT,
                    .dst_access = VK_ACCESS_2_TRANSFER_READ_BIT});
        VkBufferImageCopy region = whole_image_copy(image);
        vkCmdCopyImageToBuffer(cmd, image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.get(), 1, &region);
        transition(cmd, image.get(), image.aspect,
                   {.from = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                    .to = layout,
                    .src_stage = VK_PIPELINE_STAGE_2_COPY_BIT,
                    .src_access = VK_ACCESS_2_NONE,
                    .dst_stage = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                    .dst_access = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT});
        // Make the copy's writes visible to the host read after the fence.
        VkMemoryBarrier2 host{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
        host.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
        host.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
        host.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
        host.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
        VkDependencyInfo dependency{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
        dependency.memoryBarrierCount = 1;
        dependency.pMemoryBarriers = &host;
        vkCmdPipelineBarrier2(cmd, &dependency);
      },
      "reading an image back");
  invalidate_for_read(device, readback);
  std::memcpy(out.data(), readback.mapped, size);
}

}  // namespace relume::gpu
