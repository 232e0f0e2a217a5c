// Vulkan errors as exceptions that carry the VkResult's name and what was being done.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include <vulkan/vulkan_core.h>

#include "relume/error.h"
#include "engine/gpu/abandon.h"

namespace relume::gpu {

const char* vk_result_name(VkResult result);

class VulkanError : public Error {
 public:
  VulkanError(VkResult result, std::string_view doing);
  VkResult result() const { return result_; }

 private:
  VkResult result_;
};

// For calls that must succeed: anything but VK_SUCCESS throws, naming `doing`
// ("creating the logical device", "waiting for the one-shot fence"). A timeout or a lost device also
// abandons the GPU (abandon.h): nothing it may still run is freed afterwards.
inline void check(VkResult result, std::string_view doing) {
  if (result == VK_SUCCESS) return;
  if (result == VK_TIMEOUT || result == VK_ERROR_DEVICE_LOST) abandon_gpu();
  throw VulkanError(result, doing);
}

// For swapchain calls: suboptimal and out-of-date are not errors, they ask for a new swapchain.
// Returns true when the swapchain must be recreated.
inline bool check_swapchain(VkResult result, std::string_view doing) {
  if (result == VK_SUBOPTIMAL_KHR || result == VK_ERROR_OUT_OF_DATE_KHR) return true;
  check(result, doing);
  return false;
}

}  // namespace relume::gpu
