#include "engine/gpu/target.h"

#include <string>
#include <utility>

#include "engine/gpu/context.h"
#include "engine/gpu/error.h"

namespace relume::gpu {

VkRenderingAttachmentInfo attachment(VkImageView view, VkImageLayout layout, VkAttachmentLoadOp load,
                                     VkAttachmentStoreOp store, VkClearValue clear) {
  VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  a.imageView = view;
  a.imageLayout = layout;
  a.loadOp = load;
  a.storeOp = store;
  a.clearValue = clear;
  return a;
}

void begin_rendering(VkCommandBuffer cmd, VkExtent2D extent, std::span<const VkRenderingAttachmentInfo> colors,
                     const VkRenderingAttachmentInfo* depth) {
  const VkRect2D area{{0, 0}, extent};
  VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
  rendering.renderArea = area;
  rendering.layerCount = 1;
  rendering.colorAttachmentCount = uint32_t(colors.size());
  rendering.pColorAttachments = colors.data();
  rendering.pDepthAttachment = depth;
  vkCmdBeginRendering(cmd, &rendering);
  const VkViewport viewport{0.0f, 0.0f, float(extent.width), float(extent.height), 0.0f, 1.0f};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &area);
}

void begin_rendering(VkCommandBuffer cmd, const FrameTarget& target, const ClearValue& clear) {
  VkClearValue color_clear{};
  for (int i = 0; i < 4; ++i) color_clear.color.float32[i] = clear.color[i];
  VkClearValue depth_clear{};
  depth_clear.depthStencil = {clear.depth, 0};
  const VkRenderingAttachmentInfo color =
      attachment(target.color_view, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_ATTACHMENT_LOAD_OP_CLEAR,
                 VK_ATTACHMENT_STORE_OP_STORE, color_clear);
  const VkRenderingAttachmentInfo depth =
      attachment(target.depth_view, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_ATTACHMENT_LOAD_OP_CLEAR,
                 VK_ATTACHMENT_STORE_OP_STORE, depth_clear);
  begin_rendering(cmd, target.extent, {&color, 1}, target.depth_view ? &depth : nullptr);
}

void end_rendering(VkCommandBuffer cmd) { vkCmdEndRendering(cmd); }

OffscreenTarget::OffscreenTarget(const Device& device, const OffscreenDesc& desc) : device_(device) {
  color_ = create_image(device, {.width = desc.width,
                                 .height = desc.height,
                                 .format = desc.color_format,
                                 .usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                                          VK_IMAGE_USAGE_SAMPLED_BIT,
                                 .debug_name = "offscreen colour target"});
  if (desc.depth_format != VK_FORMAT_UNDEFINED)
    depth_ =
        create_image(device, {.width = desc.width,
                              .height = desc.height,
                              .format = desc.depth_format,
                              .usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                              .debug_name = "offscreen depth target"});
}

FrameTarget OffscreenTarget::target() const {
  return {color_.get(), color_.view.get(), color_.format, depth_.view.get(), depth_.format, color_.extent};
}

void OffscreenTarget::render(const RecordFrame& record) {
  FrameTarget frame = target();
  device_.submit_once(
      [&](VkCommandBuffer cmd) {
        // Previous contents are discarded: every frame starts with a clear.
        transition(cmd, color_.get(), color_.aspect, kFreshColorAttachment);
        if (depth_.get()) transition(cmd, depth_.get(), depth_.aspect, kFreshDepthAttachment);
        record(cmd, frame);
      },
      "rendering an offscreen frame");
  rendered_ = true;
}

CpuImage texels_to_image(VkFormat format, VkExtent2D extent, std::vector<std::byte> texels) {
  CpuImage image;
  image.width = extent.width;
  image.height = extent.height;
  switch (format) {
    case VK_FORMAT_B8G8R8A8_UNORM:
    case VK_FORMAT_B8G8R8A8_SRGB:
      for (size_t i = 0; i + 3 < texels.size(); i += 4) std::swap(texels[i], texels[i + 2]);
      [[fallthrough]];
    case VK_FORMAT_R8G8B8A8_UNORM:
    case VK_FORMAT_R8G8B8A8_SRGB:
      image.channels = 4;
      image.type = PixelType::u8;
      break;
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_D32_SFLOAT:
      image.channels = 1;
      image.type = PixelType::f32;
      break;
    case VK_FORMAT_R32G32B32A32_SFLOAT:  // what tests render into to see NaN and infinity (UNORM hides them)
      image.channels = 4;
      image.type = PixelType::f32;
      break;
    default:
      throw VulkanError(VK_ERROR_FORMAT_NOT_SUPPORTED,
                        "converting read-back texels of format " + std::to_string(int(format)) + " to an image");
  }
  image.pixels = std::move(texels);
  return image;
}

namespace {
CpuImage read_target(const Device& device, const Image& image, VkImageLayout layout, bool rendered, const char* what) {
  if (!image.get() || !rendered)
    throw VulkanError(VK_ERROR_UNKNOWN, std::string("reading the offscreen ") + what + ": nothing was rendered to it");
  std::vector<std::byte> texels(size_t(image.extent.width) * image.extent.height * format_texel_size(image.format));
  read_image(device, image, layout, texels);
  return texels_to_image(image.format, image.extent, std::move(texels));
}
}  // namespace

CpuImage OffscreenTarget::read_color() const {
  return read_target(device_, color_, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, rendered_, "colour");
}

CpuImage OffscreenTarget::read_depth() const {
  return read_target(device_, depth_, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, rendered_, "depth");
}

}  // namespace relume::gpu
