#include "engine/gpu/device_selection.h"

#include <algorithm>
#include <cctype>
#include <charconv>

namespace relume::gpu {

int device_type_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
  }
}

const char* device_type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

std::string format_api_version(uint32_t version) {
  return std::to_string(VK_API_VERSION_MAJOR(version)) + "." + std::to_string(VK_API_VERSION_MINOR(version)) + "." +
         std::to_string(VK_API_VERSION_PATCH(version));
}

namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return out;
}

std::string describe(const DeviceCandidate& c) {
  return "[" + std::to_string(c.index) + "] '" + c.name + "' (" + device_type_name(c.type) + ")";
}

std::string problems_of(const DeviceCandidate& c) {
  std::string out;
  for (const std::string& p : c.problems) out += (out.empty() ? "" : "; ") + p;
  return out;
}

// Every unsuitable device and why, so a user can tell a missing driver from a missing feature.
std::string rejections(std::span<const DeviceCandidate> candidates) {
  std::string out;
  for (const DeviceCandidate& c : candidates)
    if (!c.problems.empty()) out += "\n  rejected " + describe(c) + ": " + problems_of(c);
  return out;
}

}  // namespace

DeviceChoice choose_device(std::span<const DeviceCandidate> candidates, std::string_view request) {
  DeviceChoice choice;
  if (candidates.empty()) {
    choice.reason = "no Vulkan devices found (is a driver installed? lavapipe is in mesa-vulkan-drivers)";
    return choice;
  }

  if (!request.empty()) {
    unsigned long index = 0;
    auto [end, ec] = std::from_chars(request.data(), request.data() + request.size(), index);
    bool by_index = ec == std::errc() && end == request.data() + request.size();
    std::string needle = lower(request);
    std::vector<size_t> matches;
    for (size_t i = 0; i < candidates.size(); ++i) {
      bool hit = by_index ? candidates[i].index == index : lower(candidates[i].name).find(needle) != std::string::npos;
      if (hit) matches.push_back(i);
    }
    if (matches.empty()) {
      choice.reason = "no device matches the request '" + std::string(request) + "'; devices:";
      for (const DeviceCandidate& c : candidates) choice.reason += "\n  " + describe(c);
      choice.request_unmatched = true;
      return choice;
    }
    for (size_t i : matches) {
      if (candidates[i].problems.empty()) {
        choice.chosen = i;
        choice.reason = "requested '" + std::string(request) + "'";
        return choice;
      }
    }
    choice.reason = "the requested device '" + std::string(request) + "' cannot be used:" + rejections(candidates);
    return choice;
  }

  for (size_t i = 0; i < candidates.size(); ++i) {
    if (!candidates[i].problems.empty()) continue;
    if (!choice.chosen || device_type_rank(candidates[i].type) < device_type_rank(candidates[*choice.chosen].type))
      choice.chosen = i;
  }
  if (!choice.chosen) {
    choice.reason = "no suitable Vulkan device:" + rejections(candidates);
    return choice;
  }
  choice.reason = std::string("best type available (") + device_type_name(candidates[*choice.chosen].type) +
                  "; preference: discrete > integrated > virtual > CPU)" + rejections(candidates);
  return choice;
}

}  // namespace relume::gpu
