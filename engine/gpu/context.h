// The Vulkan instance and device: one owner each, shared by offline (prerender) and runtime rendering.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan_core.h>

#include "engine/gpu/device_selection.h"
#include "engine/gpu/handle.h"

namespace relume::gpu {

// Zero means default; environment variables fill what the caller leaves empty.
struct InstanceDesc {
  const char* app_name = "relume";
  bool validation = false;                // also on when RELUME_VALIDATION=1
  std::vector<const char*> extensions;    // window-system extensions from GLFW, for example
  std::string message_prefix = "relume";  // starts each validation message ("relume render")
};

struct ValidationCounts {
  std::atomic<uint32_t> errors{0};
  std::atomic<uint32_t> warnings{0};
  std::string message_prefix = "relume";
  uint32_t total() const { return errors + warnings; }
};

class Instance {
 public:
  explicit Instance(const InstanceDesc& desc);
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  VkInstance get() const { return instance_; }
  bool validation_enabled() const { return messenger_ != VK_NULL_HANDLE; }
  // Warnings and errors reported by the validation layers so far (both fail the test suite).
  const ValidationCounts& validation_counts() const { return *counts_; }

 private:
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  std::unique_ptr<ValidationCounts> counts_ = std::make_unique<ValidationCounts>();
};

struct DeviceDesc {
  std::string request;                            // index or name part; empty = RELUME_DEVICE or the best
  VkSurfaceKHR present_surface = VK_NULL_HANDLE;  // when set, the queue must present to it
};

// What `relume info` prints and what a benchmark records beside its numbers.
struct DeviceReport {
  std::vector<DeviceCandidate> candidates;
  DeviceChoice choice;
};

struct DeviceInfo {
  std::string name;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  uint32_t api_version = 0;
  std::string driver_name;
  std::string driver_info;
  VkPhysicalDeviceLimits limits{};
  uint32_t subgroup_size = 0;
  VkPhysicalDeviceMemoryProperties memory{};
};

// A device someone else created (a game embedding Relume): used, never destroyed or waited on as a whole.
// It must be Vulkan 1.3 with dynamicRendering and synchronization2 enabled.
struct ExternalDevice {
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  uint32_t queue_family = 0;
};

// The fence timeout RELUME_GPU_TIMEOUT_S asks for (seconds; null: the default 60 s), in nanoseconds.
// Anything but a number in (0, kMaxGpuTimeoutS] is refused as a usage error naming the variable.
uint64_t gpu_timeout_ns(const char* seconds);

class Device {
 public:
  Device(const Instance& instance, const DeviceDesc& desc);
  // Borrows the device; checks what can be checked (API version, the queue family's graphics support).
  explicit Device(const ExternalDevice& external);
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  VkDevice get() const { return device_; }
  VkPhysicalDevice physical() const { return physical_; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return queue_family_; }
  const DeviceInfo& info() const { return info_; }
  const DeviceReport& report() const { return report_; }
  uint64_t fence_timeout_ns() const { return fence_timeout_ns_; }

  // Waits for a fence at most fence_timeout_ns(); a timeout or lost device throws, never hangs.
  void wait(VkFence fence, const char* doing) const;
  // Records commands, submits them and waits: for uploads, readbacks and offline rendering.
  void submit_once(const std::function<void(VkCommandBuffer)>& record, const char* doing) const;
  void wait_idle() const;

 private:
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  DeviceInfo info_;
  DeviceReport report_;
  uint64_t fence_timeout_ns_ = 0;
  bool owns_device_ = true;
  UniqueCommandPool one_shot_pool_;

  void finish_setup();  // the fence timeout and the one-shot pool, for either constructor
};

// Enumerates devices and explains which are usable, without creating one (for `relume info`).
DeviceReport survey_devices(VkInstance instance, const DeviceDesc& desc);
DeviceInfo query_device_info(VkPhysicalDevice physical);

}  // namespace relume::gpu
