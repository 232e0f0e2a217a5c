// A test card for the backend and window tests and the benchmarks (never in the product): one
// full-screen triangle with a procedural pattern, the same on the headless and the windowed platform.
#pragma once

#include <vulkan/vulkan_core.h>

#include "engine/gpu/pipeline.h"
#include "engine/gpu/target.h"

namespace relume::testing {

class TestPattern {
 public:
  TestPattern(const gpu::Device& device, VkFormat color_format);
  // Records the pattern into `target` (which must have the colour format given at construction).
  void record(VkCommandBuffer cmd, const gpu::FrameTarget& target, float time_s) const;

 private:
  gpu::Pipeline pipeline_;
  VkFormat format_;
};

}  // namespace relume::testing
