// What one device can hold of a set of same-sized images (a frame's G-buffer and target, the
// pre-renderer's layer targets): each side at most maxImageDimension2D (or relume::Limits::image_side
// when lower), and all of them within its largest device-local heap (2 GiB on lavapipe). Checked
// before anything is allocated, so an impossible size is the user's to change (exit code 1) rather
// than a failed allocation (exit code 3).
#pragma once

#include <cstdint>
#include <string>

#include <vulkan/vulkan_core.h>

namespace relume::gpu {

struct DeviceInfo;

struct ImageLimits {
  uint32_t max_dimension = 0;    // the device's maxImageDimension2D, or the image_side limit when lower
  std::string dimension_source;  // which of the two, for messages
  uint64_t heap_bytes = 0;
  std::string device_name;
};
ImageLimits image_limits(const DeviceInfo& device);

// Refuses (relume::Error, kind input) an extent past either limit: `what` names the option or file
// (e.g. "scene.json: output"), `holds` what the images are ("G-buffer, target, readback"); the message
// names the size, the bytes, the limit, the device and the largest extent of the same shape that fits.
void check_image_extent(const ImageLimits& limits, VkExtent2D extent, uint64_t bytes_per_pixel, const std::string& what,
                        const std::string& holds);
// The largest extent of `wanted`'s aspect ratio that check_image_extent accepts.
VkExtent2D largest_image_extent(const ImageLimits& limits, VkExtent2D wanted, uint64_t bytes_per_pixel);

}  // namespace relume::gpu
