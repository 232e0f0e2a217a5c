#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "engine/gpu/context.h"
#include "engine/gpu/device_selection.h"

namespace relume::cli {

namespace {

std::string mib(VkDeviceSize bytes) { return std::to_string(bytes / (1024 * 1024)) + " MiB"; }

void print_limits(const gpu::DeviceInfo& info) {
  const VkPhysicalDeviceLimits& l = info.limits;
  std::printf("limits that matter to Relume:\n");
  std::printf("  maxImageDimension2D                   %u  (largest sprite page / frame)\n", l.maxImageDimension2D);
  std::printf("  maxPushConstantsSize                  %u  (per-object data; Relume uses at most 128)\n",
              l.maxPushConstantsSize);
  std::printf("  maxBoundDescriptorSets                %u\n", l.maxBoundDescriptorSets);
  std::printf("  maxPerStageDescriptorSampledImages    %u  (layer textures per sprite page)\n",
              l.maxPerStageDescriptorSampledImages);
  std::printf("  maxColorAttachments                   %u  (G-buffer layers)\n", l.maxColorAttachments);
  std::printf("  maxUniformBufferRange                 %u\n", l.maxUniformBufferRange);
  std::printf("  maxStorageBufferRange                 %u  (light lists)\n", l.maxStorageBufferRange);
  std::printf("  maxComputeWorkGroupInvocations        %u  (light binning)\n", l.maxComputeWorkGroupInvocations);
  std::printf("  maxComputeSharedMemorySize            %u\n", l.maxComputeSharedMemorySize);
  std::printf("  subgroupSize                          %u\n", info.subgroup_size);
  std::printf("memory heaps:\n");
  for (uint32_t h = 0; h < info.memory.memoryHeapCount; ++h)
    std::printf("  heap %u: %s%s\n", h, mib(info.memory.memoryHeaps[h].size).c_str(),
                info.memory.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT ? " (device local)" : "");
}

}  // namespace

int run_info(const GlobalOptions& global) {
  gpu::Instance instance({.validation = global.validation, .message_prefix = command_prefix()});
  uint32_t loader = 0;
  vkEnumerateInstanceVersion(&loader);
  std::printf("Vulkan loader %s, validation %s\n", gpu::format_api_version(loader).c_str(),
              instance.validation_enabled() ? "on" : "off");

  gpu::DeviceReport report = gpu::survey_devices(instance.get(), {.request = global.device});
  std::printf("devices found: %zu\n", report.candidates.size());
  for (const gpu::DeviceCandidate& c : report.candidates) {
    std::printf("  [%u] %s (%s, Vulkan %s)%s\n", c.index, c.name.c_str(), gpu::device_type_name(c.type),
                gpu::format_api_version(c.api_version).c_str(), c.problems.empty() ? "" : " unsuitable:");
    for (const std::string& p : c.problems) std::printf("        %s\n", p.c_str());
  }
  if (!report.choice.chosen) {
    std::fprintf(stderr, "%s: %s%s\n", command_prefix().c_str(), report.choice.request_unmatched ? "--device: " : "",
                 report.choice.reason.c_str());
    return report.choice.request_unmatched ? kUsage : kGpuError;
  }

  // Create the device too, so `info` proves the chosen device really works.
  gpu::Device device(instance, {.request = global.device});
  const gpu::DeviceInfo& info = device.info();
  std::printf("chosen: [%u] %s\n", report.candidates[*report.choice.chosen].index, info.name.c_str());
  std::printf("  why: %s\n", report.choice.reason.c_str());
  std::printf("  driver: %s (%s), Vulkan %s\n", info.driver_name.c_str(), info.driver_info.c_str(),
              gpu::format_api_version(info.api_version).c_str());
  print_limits(info);
  return instance.validation_counts().total() ? kGpuError : kOk;
}

int report_validation(const gpu::Instance& instance) {
  const gpu::ValidationCounts& counts = instance.validation_counts();
  if (counts.total() == 0) return kOk;
  std::fprintf(stderr, "%s: %u validation errors and %u warnings\n", command_prefix().c_str(), counts.errors.load(),
               counts.warnings.load());
  return kGpuError;
}

}  // namespace relume::cli
