#include "engine/platform/swapchain.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "engine/gpu/context.h"
#include "engine/gpu/error.h"
#include "engine/gpu/fault_injection.h"
#include "engine/platform/window.h"

namespace relume::platform {

using gpu::check;

VkSurfaceFormatKHR choose_surface_format(const std::vector<VkSurfaceFormatKHR>& formats, bool prefer_unorm) {
  std::vector<VkFormat> wanted;
  if (prefer_unorm) wanted = {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM};
  wanted.insert(wanted.end(), {VK_FORMAT_B8G8R8A8_SRGB, VK_FORMAT_R8G8B8A8_SRGB});
  for (VkFormat w : wanted)
    for (const VkSurfaceFormatKHR& f : formats)
      if (f.format == w && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) return f;
  return formats.front();
}

VkExtent2D choose_extent(const VkSurfaceCapabilitiesKHR& caps, VkExtent2D framebuffer) {
  if (caps.currentExtent.width != UINT32_MAX) return caps.currentExtent;
  return {std::clamp(framebuffer.width, caps.minImageExtent.width, caps.maxImageExtent.width),
          std::clamp(framebuffer.height, caps.minImageExtent.height, caps.maxImageExtent.height)};
}

namespace {
gpu::UniqueSemaphore make_semaphore(VkDevice device) {
  VkSemaphoreCreateInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  VkSemaphore semaphore = VK_NULL_HANDLE;
  check(vkCreateSemaphore(device, &info, nullptr, &semaphore), "creating a semaphore");
  return gpu::UniqueSemaphore(device, semaphore);
}
}  // namespace

Swapchain::Swapchain(const gpu::Device& device, VkSurfaceKHR surface, Window& window, const SwapchainDesc& desc)
    : device_(device), surface_(surface), window_(window), desc_(desc) {
  VkDevice vk = device.get();
  for (FrameSlot& slot : slots_) {
    VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    fence_info.flags = VK_FENCE_CREATE_SIGNALED_BIT;  // the first wait on each slot returns at once
    VkFence fence = VK_NULL_HANDLE;
    check(vkCreateFence(vk, &fence_info, nullptr, &fence), "creating a frame fence");
    slot.in_flight = gpu::UniqueFence(vk, fence);
    slot.image_acquired = make_semaphore(vk);
    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    pool_info.queueFamilyIndex = device.queue_family();
    VkCommandPool pool = VK_NULL_HANDLE;
    check(vkCreateCommandPool(vk, &pool_info, nullptr, &pool), "creating a frame command pool");
    slot.pool = gpu::UniqueCommandPool(vk, pool);
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = pool;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    check(vkAllocateCommandBuffers(vk, &alloc, &slot.cmd), "allocating a frame command buffer");
  }
  rebuild();
}

Swapchain::~Swapchain() {
  if (!gpu::gpu_abandoned()) vkDeviceWaitIdle(device_.get());  // after a timeout it would never return
}

bool Swapchain::rebuild() {
  VkExtent2D framebuffer = window_.framebuffer_extent();
  if (framebuffer.width == 0 || framebuffer.height == 0) return false;
  device_.wait_idle();  // old images and semaphores may still be in use by the last frames

  VkPhysicalDevice physical = device_.physical();
  VkSurfaceCapabilitiesKHR caps;
  check(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical, surface_, &caps), "querying surface capabilities");
  uint32_t count = 0;
  check(vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface_, &count, nullptr), "querying surface formats");
  std::vector<VkSurfaceFormatKHR> formats(count);
  check(vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface_, &count, formats.data()), "querying surface formats");
  if (formats.empty())
    throw gpu::VulkanError(VK_ERROR_FORMAT_NOT_SUPPORTED, "choosing a surface format (none offered)");
  check(vkGetPhysicalDeviceSurfacePresentModesKHR(physical, surface_, &count, nullptr), "querying present modes");
  std::vector<VkPresentModeKHR> modes(count);
  check(vkGetPhysicalDeviceSurfacePresentModesKHR(physical, surface_, &count, modes.data()), "querying present modes");

  VkExtent2D extent = choose_extent(caps, framebuffer);
  if (extent.width == 0 || extent.height == 0) return false;
  VkSurfaceFormatKHR format = choose_surface_format(formats, desc_.prefer_unorm);
  VkPresentModeKHR mode = VK_PRESENT_MODE_FIFO_KHR;  // always available
  if (!desc_.vsync)
    for (VkPresentModeKHR m : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
      if (std::find(modes.begin(), modes.end(), m) != modes.end()) {
        mode = m;
        break;
      }
  uint32_t image_count = caps.minImageCount + 1;
  if (caps.maxImageCount) image_count = std::min(image_count, caps.maxImageCount);
  capture_supported_ = caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT;

  VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  info.surface = surface_;
  info.minImageCount = image_count;
  info.imageFormat = format.format;
  info.imageColorSpace = format.colorSpace;
  info.imageExtent = extent;
  info.imageArrayLayers = 1;
  info.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | (capture_supported_ ? VK_IMAGE_USAGE_TRANSFER_SRC_BIT : 0);
  info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.preTransform = caps.currentTransform;
  info.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  info.presentMode = mode;
  info.clipped = VK_TRUE;
  info.oldSwapchain = swapchain_.get();
  VkSwapchainKHR raw = VK_NULL_HANDLE;
  check(vkCreateSwapchainKHR(device_.get(), &info, nullptr, &raw),
        "creating a " + std::to_string(extent.width) + "x" + std::to_string(extent.height) + " swapchain");
  images_.clear();
  swapchain_ = gpu::UniqueSwapchain(device_.get(), raw);
  format_ = format.format;
  color_space_ = format.colorSpace;
  extent_ = extent;

  check(vkGetSwapchainImagesKHR(device_.get(), raw, &count, nullptr), "getting swapchain images");
  std::vector<VkImage> images(count);
  check(vkGetSwapchainImagesKHR(device_.get(), raw, &count, images.data()), "getting swapchain images");
  for (VkImage image : images) {
    SwapImage swap;
    swap.image = image;
    VkImageViewCreateInfo view_info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view_info.image = image;
    view_info.viewType = VK_IMAGE_VIEW_TYPE_2D;
    view_info.format = format_;
    view_info.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView view = VK_NULL_HANDLE;
    check(vkCreateImageView(device_.get(), &view_info, nullptr, &view), "creating a swapchain image view");
    swap.view = gpu::UniqueImageView(device_.get(), view);
    swap.render_done = make_semaphore(device_.get());
    images_.push_back(std::move(swap));
  }
  ++rebuild_count_;
  needs_rebuild_ = false;
  return true;
}

FrameResult Swapchain::draw(const gpu::RecordFrame& record) {
  if (window_.take_resized()) needs_rebuild_ = true;
  if (needs_rebuild_ && !rebuild()) return FrameResult::skipped;

  FrameSlot& slot = slots_[slot_];
  device_.wait(slot.in_flight.get(), "waiting for a frame in flight");

  uint32_t index = 0;
  VkResult acquired = vkAcquireNextImageKHR(device_.get(), swapchain_.get(), device_.fence_timeout_ns(),
                                            slot.image_acquired.get(), VK_NULL_HANDLE, &index);
  if (acquired == VK_ERROR_OUT_OF_DATE_KHR) {
    needs_rebuild_ = true;
    return FrameResult::skipped;
  }
  if (acquired == VK_SUBOPTIMAL_KHR)
    needs_rebuild_ = true;  // still usable: draw it, rebuild after
  else
    check(acquired, "acquiring a swapchain image");
  // Reset only once an image is ours: an early return above must leave the fence signalled.
  VkFence fence = slot.in_flight.get();
  check(vkResetFences(device_.get(), 1, &fence), "resetting a frame fence");

  SwapImage& image = images_[index];
  check(vkResetCommandPool(device_.get(), slot.pool.get(), 0), "resetting a frame command pool");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(slot.cmd, &begin), "beginning a frame command buffer");

  gpu::transition(slot.cmd, image.image, VK_IMAGE_ASPECT_COLOR_BIT, gpu::kFreshColorAttachment);
  gpu::FrameTarget target{image.image, image.view.get(), format_, VK_NULL_HANDLE, VK_FORMAT_UNDEFINED, extent_};
  record(slot.cmd, target);

  bool capture = capture_requested_ && capture_supported_;
  std::optional<gpu::Buffer> readback;
  VkImageLayout before_present = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  if (capture) {
    VkDeviceSize size = VkDeviceSize(extent_.width) * extent_.height * gpu::format_texel_size(format_);
    readback = gpu::create_buffer(device_, {.size = size,
                                            .usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                            .memory = gpu::MemoryUse::readback,
                                            .debug_name = "screenshot buffer"});
    gpu::transition(slot.cmd, image.image, VK_IMAGE_ASPECT_COLOR_BIT,
                    {.from = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                     .to = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                     .src_stage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     .src_access = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                     .dst_stage = VK_PIPELINE_STAGE_2_COPY_BIT,
                     .dst_access = VK_ACCESS_2_TRANSFER_READ_BIT});
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {extent_.width, extent_.height, 1};
    vkCmdCopyImageToBuffer(slot.cmd, image.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback->get(), 1, &region);
    before_present = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  }
  // Presentation is ordered by the render-done semaphore, so no destination stage is needed here.
  gpu::transition(
      slot.cmd, image.image, VK_IMAGE_ASPECT_COLOR_BIT,
      {.from = before_present,
       .to = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
       .src_stage = capture ? VK_PIPELINE_STAGE_2_COPY_BIT : VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
       .src_access = capture ? VK_ACCESS_2_NONE : VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
       .dst_stage = VK_PIPELINE_STAGE_2_NONE,
       .dst_access = VK_ACCESS_2_NONE});
  check(vkEndCommandBuffer(slot.cmd), "ending a frame command buffer");

  VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  wait.semaphore = slot.image_acquired.get();
  wait.stageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
  VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  signal.semaphore = image.render_done.get();
  signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  VkCommandBufferSubmitInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  cmd_info.commandBuffer = slot.cmd;
  VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  submit.waitSemaphoreInfoCount = 1;
  submit.pWaitSemaphoreInfos = &wait;
  submit.commandBufferInfoCount = 1;
  submit.pCommandBufferInfos = &cmd_info;
  submit.signalSemaphoreInfoCount = 1;
  submit.pSignalSemaphoreInfos = &signal;
  VkResult submitted = gpu::injected_fault(gpu::FaultSite::submit);
  if (submitted == VK_SUCCESS) submitted = vkQueueSubmit2(device_.queue(), 1, &submit, slot.in_flight.get());
  check(submitted, "submitting a frame");

  VkPresentInfoKHR present{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  present.waitSemaphoreCount = 1;
  VkSemaphore render_done = image.render_done.get();
  present.pWaitSemaphores = &render_done;
  present.swapchainCount = 1;
  VkSwapchainKHR swapchain = swapchain_.get();
  present.pSwapchains = &swapchain;
  present.pImageIndices = &index;
  if (gpu::check_swapchain(vkQueuePresentKHR(device_.queue(), &present), "presenting a frame")) needs_rebuild_ = true;
  ++frames_presented_;

  if (capture) {
    device_.wait(slot.in_flight.get(), "waiting for a screenshot");
    gpu::invalidate_for_read(device_, *readback);
    std::vector<std::byte> texels(readback->size);
    std::memcpy(texels.data(), readback->mapped, texels.size());
    capture_ = gpu::texels_to_image(format_, extent_, std::move(texels));
    capture_requested_ = false;
  }
  slot_ = (slot_ + 1) % gpu::kFramesInFlight;
  return FrameResult::presented;
}

}  // namespace relume::platform
