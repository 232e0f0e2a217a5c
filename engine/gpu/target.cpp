#include "engine/gpu/target.h"

#include <string>
#include <utility>

#include "engine/gpu/context.h"
#include "engine/gpu/error.h"

namespace relume::gpu {

void begin_rendering(VkCommandBuffer cmd, const FrameTarget& target, const ClearValue& clear) {
  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  color.imageView = target.color_view;
  color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  for (int i = 0; i < 4; ++i) color.clearValue.color.float32[i] = clear.color[i];
  VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  depth.imageView = target.depth_view;
  depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  depth.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  depth.clearValue.depthStencil = {clear.depth, 0};

  VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
  info.renderArea = {{0, 0}, target.extent};
  info.layerCount = 1;
  info.colorAttachmentCount = 1;
  info.pColorAttachments = &color;
  info.pDepthAttachment = target.depth_view ? &depth : nullptr;
  vkCmdBeginRendering(cmd, &info);

  VkViewport viewport{0, 0, float(target.extent.width), float(target.extent.height), 0.0f, 1.0f};
  VkRect2D scissor{{0, 0}, target.extent};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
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
        transition(cmd, color_.get(), color_.aspect,
                   {.from = VK_IMAGE_LAYOUT_UNDEFINED,
                    .to = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                    .src_stage = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                    .src_access = VK_ACCESS_2_NONE,
                    .dst_stage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                    .dst_access = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT});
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
