#include "engine/gpu/context.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "engine/gpu/constants.h"
#include "engine/gpu/error.h"
#include "engine/gpu/fault_injection.h"

namespace relume::gpu {

namespace {

bool env_flag(const char* name) {
  const char* value = std::getenv(name);
  return value && *value && std::string_view(value) != "0";
}

VKAPI_ATTR VkBool32 VKAPI_CALL on_validation_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                     VkDebugUtilsMessageTypeFlagsEXT,
                                                     const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  auto* counts = static_cast<ValidationCounts*>(user);
  bool error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  (error ? counts->errors : counts->warnings)++;
  std::fprintf(stderr, "%s: validation %s: %s\n", counts->message_prefix.c_str(), error ? "error" : "warning",
               data && data->pMessage ? data->pMessage : "(no message)");
  return VK_FALSE;  // never abort the call: the count fails the run instead
}

bool has_layer(const char* layer) {
  uint32_t count = 0;
  vkEnumerateInstanceLayerProperties(&count, nullptr);
  std::vector<VkLayerProperties> layers(count);
  vkEnumerateInstanceLayerProperties(&count, layers.data());
  for (const VkLayerProperties& l : layers)
    if (std::strcmp(l.layerName, layer) == 0) return true;
  return false;
}

bool has_instance_extension(const char* layer, const char* extension) {
  uint32_t count = 0;
  vkEnumerateInstanceExtensionProperties(layer, &count, nullptr);
  std::vector<VkExtensionProperties> extensions(count);
  vkEnumerateInstanceExtensionProperties(layer, &count, extensions.data());
  for (const VkExtensionProperties& e : extensions)
    if (std::strcmp(e.extensionName, extension) == 0) return true;
  return false;
}

}  // namespace

Instance::Instance(const InstanceDesc& desc) {
  bool validation = desc.validation || env_flag("RELUME_VALIDATION");
  std::vector<const char*> layers;
  std::vector<const char*> extensions = desc.extensions;
  if (validation) {
    if (!has_layer(kValidationLayer))
      throw VulkanError(VK_ERROR_LAYER_NOT_PRESENT, std::string("enabling ") + kValidationLayer +
                                                        " (asked for by --validation or RELUME_VALIDATION)");
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }

  uint32_t loader_version = VK_API_VERSION_1_0;
  vkEnumerateInstanceVersion(&loader_version);
  if (loader_version < kRequiredApiVersion)
    throw VulkanError(VK_ERROR_INCOMPATIBLE_DRIVER, "checking the Vulkan loader version (found " +
                                                        format_api_version(loader_version) + ", need 1.3)");

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = desc.app_name;
  app.pEngineName = "relume";
  app.apiVersion = kRequiredApiVersion;

  counts_->message_prefix = desc.message_prefix;
  VkDebugUtilsMessengerCreateInfoEXT messenger_info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messenger_info.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger_info.pfnUserCallback = on_validation_message;
  messenger_info.pUserData = counts_.get();

  // Synchronization validation catches missing barriers, which lavapipe would otherwise forgive.
  VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = enables;

  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;
  info.enabledLayerCount = uint32_t(layers.size());
  info.ppEnabledLayerNames = layers.data();
  if (validation) {
    info.pNext = &messenger_info;
    if (has_instance_extension(kValidationLayer, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME)) {
      extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
      messenger_info.pNext = &features;
    }
  }
  info.enabledExtensionCount = uint32_t(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  check(vkCreateInstance(&info, nullptr, &instance_), "creating the Vulkan instance");

  if (validation) {
    messenger_info.pNext = nullptr;
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    VkResult result =
        create ? create(instance_, &messenger_info, nullptr, &messenger_) : VK_ERROR_EXTENSION_NOT_PRESENT;
    if (result != VK_SUCCESS) {
      vkDestroyInstance(instance_, nullptr);
      throw VulkanError(result, "creating the validation messenger");
    }
  }
}

Instance::~Instance() {
  if (gpu_abandoned()) return;  // the driver may still run work of one of its devices (abandon.h)
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
}

DeviceInfo query_device_info(VkPhysicalDevice physical) {
  VkPhysicalDeviceVulkan12Properties props12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_PROPERTIES};
  VkPhysicalDeviceVulkan11Properties props11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_PROPERTIES};
  VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  VkPhysicalDeviceProperties base{};
  vkGetPhysicalDeviceProperties(physical, &base);
  // The 1.1/1.2 property structs may only be chained on devices that report 1.2 or newer.
  if (base.apiVersion >= VK_API_VERSION_1_2) {
    props.pNext = &props11;
    props11.pNext = &props12;
  }
  vkGetPhysicalDeviceProperties2(physical, &props);

  DeviceInfo info;
  info.name = props.properties.deviceName;
  info.type = props.properties.deviceType;
  info.api_version = props.properties.apiVersion;
  info.limits = props.properties.limits;
  if (base.apiVersion >= VK_API_VERSION_1_2) {
    info.driver_name = props12.driverName;
    info.driver_info = props12.driverInfo;
    info.subgroup_size = props11.subgroupSize;
  }
  vkGetPhysicalDeviceMemoryProperties(physical, &info.memory);
  return info;
}

namespace {

struct Probe {
  DeviceCandidate candidate;
  uint32_t queue_family = 0;
};

Probe probe_device(VkPhysicalDevice physical, uint32_t index, VkSurfaceKHR surface) {
  DeviceInfo info = query_device_info(physical);
  Probe probe;
  probe.candidate.index = index;
  probe.candidate.name = info.name;
  probe.candidate.type = info.type;
  probe.candidate.api_version = info.api_version;
  std::vector<std::string>& problems = probe.candidate.problems;

  if (info.api_version < kRequiredApiVersion) {
    problems.push_back("supports Vulkan " + format_api_version(info.api_version) + ", Relume needs 1.3");
    return probe;
  }

  VkPhysicalDeviceVulkan13Features features13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &features13};
  vkGetPhysicalDeviceFeatures2(physical, &features);
  if (!features13.dynamicRendering) problems.push_back("no dynamicRendering");
  if (!features13.synchronization2) problems.push_back("no synchronization2");

  uint32_t family_count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &family_count, nullptr);
  std::vector<VkQueueFamilyProperties> families(family_count);
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &family_count, families.data());
  bool found = false;
  for (uint32_t f = 0; f < family_count && !found; ++f) {
    if (!(families[f].queueFlags & VK_QUEUE_GRAPHICS_BIT)) continue;
    if (surface) {
      VkBool32 present = VK_FALSE;
      vkGetPhysicalDeviceSurfaceSupportKHR(physical, f, surface, &present);
      if (!present) continue;
    }
    probe.queue_family = f;
    found = true;
  }
  if (!found) problems.push_back(surface ? "no graphics queue that can present to the window" : "no graphics queue");

  if (surface) {
    uint32_t count = 0;
    vkEnumerateDeviceExtensionProperties(physical, nullptr, &count, nullptr);
    std::vector<VkExtensionProperties> extensions(count);
    vkEnumerateDeviceExtensionProperties(physical, nullptr, &count, extensions.data());
    bool swapchain = false;
    for (const VkExtensionProperties& e : extensions)
      swapchain |= std::strcmp(e.extensionName, VK_KHR_SWAPCHAIN_EXTENSION_NAME) == 0;
    if (!swapchain) problems.push_back("no VK_KHR_swapchain");
  }
  return probe;
}

std::vector<VkPhysicalDevice> physical_devices(VkInstance instance) {
  uint32_t count = 0;
  check(vkEnumeratePhysicalDevices(instance, &count, nullptr), "enumerating physical devices");
  std::vector<VkPhysicalDevice> devices(count);
  check(vkEnumeratePhysicalDevices(instance, &count, devices.data()), "enumerating physical devices");
  devices.resize(count);
  return devices;
}

std::string requested_device(const DeviceDesc& desc) {
  if (!desc.request.empty()) return desc.request;
  const char* env = std::getenv("RELUME_DEVICE");
  return env ? env : "";
}

}  // namespace

DeviceReport survey_devices(VkInstance instance, const DeviceDesc& desc) {
  DeviceReport report;
  std::vector<VkPhysicalDevice> devices = physical_devices(instance);
  for (uint32_t i = 0; i < devices.size(); ++i)
    report.candidates.push_back(probe_device(devices[i], i, desc.present_surface).candidate);
  report.choice = choose_device(report.candidates, requested_device(desc));
  return report;
}

// The timeout is read first, so a bad RELUME_GPU_TIMEOUT_S is refused before any device exists.
Device::Device(const Instance& instance, const DeviceDesc& desc)
    : fence_timeout_ns_(gpu_timeout_ns(std::getenv("RELUME_GPU_TIMEOUT_S"))) {
  check_fault_injection_setting();
  std::vector<VkPhysicalDevice> devices = physical_devices(instance.get());
  std::vector<uint32_t> families;
  for (uint32_t i = 0; i < devices.size(); ++i) {
    Probe probe = probe_device(devices[i], i, desc.present_surface);
    report_.candidates.push_back(std::move(probe.candidate));
    families.push_back(probe.queue_family);
  }
  report_.choice = choose_device(report_.candidates, requested_device(desc));
  if (report_.choice.request_unmatched) throw Error(ErrorKind::usage, "--device: " + report_.choice.reason);
  if (!report_.choice.chosen)
    throw VulkanError(VK_ERROR_INITIALIZATION_FAILED, "choosing a Vulkan device: " + report_.choice.reason);

  size_t chosen = *report_.choice.chosen;
  physical_ = devices[chosen];
  queue_family_ = families[chosen];
  info_ = query_device_info(physical_);

  float priority = 1.0f;
  VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue_info.queueFamilyIndex = queue_family_;
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;

  VkPhysicalDeviceVulkan13Features features13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  features13.dynamicRendering = VK_TRUE;
  features13.synchronization2 = VK_TRUE;
  VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &features13};

  std::vector<const char*> extensions;
  if (desc.present_surface) extensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);

  VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features};
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queue_info;
  info.enabledExtensionCount = uint32_t(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  check(vkCreateDevice(physical_, &info, nullptr, &device_), "creating the logical device on '" + info_.name + "'");
  vkGetDeviceQueue(device_, queue_family_, 0, &queue_);
  finish_setup();
}

Device::Device(const ExternalDevice& external)
    : fence_timeout_ns_(gpu_timeout_ns(std::getenv("RELUME_GPU_TIMEOUT_S"))), owns_device_(false) {
  check_fault_injection_setting();
  if (!external.physical || !external.device || !external.queue)
    throw Error(ErrorKind::usage, "embedding Relume: the physical device, device and queue must all be given");
  physical_ = external.physical;
  device_ = external.device;
  queue_ = external.queue;
  queue_family_ = external.queue_family;
  info_ = query_device_info(physical_);
  if (info_.api_version < VK_API_VERSION_1_3)
    throw Error(ErrorKind::usage, "embedding Relume: '" + info_.name + "' supports Vulkan " +
                                      std::to_string(VK_API_VERSION_MAJOR(info_.api_version)) + "." +
                                      std::to_string(VK_API_VERSION_MINOR(info_.api_version)) +
                                      ", Relume needs 1.3 (dynamic rendering, synchronization2)");
  uint32_t family_count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &family_count, nullptr);
  std::vector<VkQueueFamilyProperties> families(family_count);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &family_count, families.data());
  if (queue_family_ >= family_count || !(families[queue_family_].queueFlags & VK_QUEUE_GRAPHICS_BIT))
    throw Error(ErrorKind::usage, "embedding Relume: queue family " + std::to_string(queue_family_) + " of '" +
                                      info_.name + "' is not a graphics queue family");
  report_.choice.reason = "the embedding application's device";
  finish_setup();
}

void Device::finish_setup() {

  VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool_info.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  pool_info.queueFamilyIndex = queue_family_;
  VkCommandPool pool = VK_NULL_HANDLE;
  check(vkCreateCommandPool(device_, &pool_info, nullptr, &pool), "creating the one-shot command pool");
  one_shot_pool_ = UniqueCommandPool(device_, pool);
}

uint64_t gpu_timeout_ns(const char* seconds) {
  if (!seconds) return kDefaultFenceTimeoutNs;
  char* end = nullptr;
  errno = 0;
  const double s = std::strtod(seconds, &end);
  // Whole text a number, finite, > 0 and at most a year (more would overflow nanoseconds in 64 bits).
  if (end == seconds || *end != '\0' || errno == ERANGE || !(s > 0.0) || !(s <= kMaxGpuTimeoutS))
    throw Error(ErrorKind::usage, std::string("RELUME_GPU_TIMEOUT_S=\"") + seconds +
                                      "\": expected seconds, a number > 0 and at most " +
                                      std::to_string(uint64_t(kMaxGpuTimeoutS)));
  return std::max<uint64_t>(1, uint64_t(s * 1e9));
}

Device::~Device() {
  if (!device_) return;
  if (gpu_abandoned()) return;  // the GPU may still run what it was given: leave it all to the exit
  if (!owns_device_) {
    one_shot_pool_.reset();  // every one-shot submit waited for its fence
    return;
  }
  vkDeviceWaitIdle(device_);  // a lost device returns at once; nothing to report from a destructor
  one_shot_pool_.reset();
  vkDestroyDevice(device_, nullptr);
}

void Device::wait(VkFence fence, const char* doing) const {
  VkResult result = injected_fault(FaultSite::fence_wait);
  if (result == VK_SUCCESS) result = vkWaitForFences(device_, 1, &fence, VK_TRUE, fence_timeout_ns_);
  check(result, doing);
}

void Device::wait_idle() const { check(vkDeviceWaitIdle(device_), "waiting for the device to go idle"); }

void Device::submit_once(const std::function<void(VkCommandBuffer)>& record, const char* doing) const {
  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = one_shot_pool_.get();
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  check(vkAllocateCommandBuffers(device_, &alloc, &cmd), doing);
  struct FreeOnExit {
    VkDevice device;
    VkCommandPool pool;
    VkCommandBuffer cmd;
    ~FreeOnExit() {
      if (!gpu_abandoned()) vkFreeCommandBuffers(device, pool, 1, &cmd);
    }
  } free_on_exit{device_, one_shot_pool_.get(), cmd};

  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(cmd, &begin), doing);
  record(cmd);
  check(vkEndCommandBuffer(cmd), doing);

  VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence raw_fence = VK_NULL_HANDLE;
  check(vkCreateFence(device_, &fence_info, nullptr, &raw_fence), doing);
  UniqueFence fence(device_, raw_fence);

  VkCommandBufferSubmitInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  cmd_info.commandBuffer = cmd;
  VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  submit.commandBufferInfoCount = 1;
  submit.pCommandBufferInfos = &cmd_info;
  VkResult result = injected_fault(FaultSite::submit);
  if (result == VK_SUCCESS) result = vkQueueSubmit2(queue_, 1, &submit, fence.get());
  check(result, doing);
  wait(fence.get(), doing);
}

}  // namespace relume::gpu
