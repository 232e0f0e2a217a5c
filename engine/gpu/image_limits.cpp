#include "engine/gpu/image_limits.h"

#include <algorithm>
#include <cmath>

#include "engine/core/limits.h"
#include "engine/gpu/context.h"
#include "relume/error.h"

namespace relume::gpu {

namespace {
std::string mib(uint64_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MiB"; }
}  // namespace

ImageLimits image_limits(const DeviceInfo& device) {
  ImageLimits limits{.max_dimension = device.limits.maxImageDimension2D,
                     .dimension_source = device.name + "'s maxImageDimension2D",
                     .device_name = device.name};
  if (current_limits().image_side < limits.max_dimension) {
    limits.max_dimension = current_limits().image_side;
    limits.dimension_source = limit_hint("image_side", limits.max_dimension);
  }
  for (uint32_t i = 0; i < device.memory.memoryHeapCount; ++i)
    if (device.memory.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
      limits.heap_bytes = std::max<uint64_t>(limits.heap_bytes, device.memory.memoryHeaps[i].size);
  return limits;
}

void check_image_extent(const ImageLimits& limits, VkExtent2D extent, uint64_t bytes_per_pixel, const std::string& what,
                        const std::string& holds) {
  const std::string size = std::to_string(extent.width) + "x" + std::to_string(extent.height);
  if (extent.width > limits.max_dimension || extent.height > limits.max_dimension)
    throw Error(ErrorKind::input, what + ": " + size + " has a side above " + std::to_string(limits.max_dimension) +
                                      " px, " + limits.dimension_source);
  const uint64_t bytes = uint64_t(extent.width) * extent.height * bytes_per_pixel;
  if (bytes > limits.heap_bytes) {
    const VkExtent2D largest = largest_image_extent(limits, extent, bytes_per_pixel);
    throw Error(ErrorKind::input, what + ": a " + size + " frame needs " + mib(bytes) + " of images (" + holds +
                                      "), more than the " + mib(limits.heap_bytes) + " device memory heap of " +
                                      limits.device_name + "; the largest frame of this shape is " +
                                      std::to_string(largest.width) + "x" + std::to_string(largest.height));
  }
}

VkExtent2D largest_image_extent(const ImageLimits& limits, VkExtent2D wanted, uint64_t bytes_per_pixel) {
  if (wanted.width == 0 || wanted.height == 0 || bytes_per_pixel == 0) return wanted;
  // One scale for both sides keeps the aspect ratio; the side limit first, then the memory's, which
  // grows with the area (hence the square root), stepping down past rounding.
  double scale = std::min(1.0, double(limits.max_dimension) / std::max(wanted.width, wanted.height));
  const double area = double(wanted.width) * wanted.height;
  scale = std::min(scale, std::sqrt(double(limits.heap_bytes / bytes_per_pixel) / area));
  auto scaled = [&](double s) {
    return VkExtent2D{std::max(1u, uint32_t(std::floor(wanted.width * s))),
                      std::max(1u, uint32_t(std::floor(wanted.height * s)))};
  };
  VkExtent2D extent = scaled(scale);
  while (uint64_t(extent.width) * extent.height * bytes_per_pixel > limits.heap_bytes &&
         (extent.width > 1 || extent.height > 1)) {
    scale *= 0.999;
    extent = scaled(scale);
  }
  return extent;
}

}  // namespace relume::gpu
