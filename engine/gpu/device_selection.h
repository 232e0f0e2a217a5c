// Choosing a physical device: plain data in, a choice and its reasons out (vk-bootstrap style),
// so the policy is testable without a GPU.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <vulkan/vulkan_core.h>

namespace relume::gpu {

struct DeviceCandidate {
  uint32_t index = 0;  // position in vkEnumeratePhysicalDevices
  std::string name;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  uint32_t api_version = 0;
  std::vector<std::string> problems;  // why it cannot be used; empty when suitable
};

struct DeviceChoice {
  std::optional<size_t> chosen;    // index into the candidate span
  std::string reason;              // why that one was chosen, or why none could be
  bool request_unmatched = false;  // --device named no device at all: the user's mistake, not the driver's
};

// Lower is better: discrete > integrated > virtual > CPU > other.
int device_type_rank(VkPhysicalDeviceType type);
const char* device_type_name(VkPhysicalDeviceType type);

// `request` is empty (choose the best), a decimal index, or a case-insensitive part of the name.
DeviceChoice choose_device(std::span<const DeviceCandidate> candidates, std::string_view request);

std::string format_api_version(uint32_t version);

}  // namespace relume::gpu
