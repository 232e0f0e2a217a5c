#include "tests/support/test_pattern.h"

#include "engine/gpu/error.h"
#include "relume/push/test_pattern.h"
#include "relume_shaders/fullscreen_vert.h"
#include "relume_shaders/test_pattern_frag.h"

namespace relume::testing {

static_assert(sizeof(gpu::TestPatternPush) == shaders::test_pattern_frag_push_constant_size);

TestPattern::TestPattern(const gpu::Device& device, VkFormat color_format)
    : pipeline_(gpu::create_graphics_pipeline(device, {.vertex = &shaders::fullscreen_vert,
                                                       .fragment = &shaders::test_pattern_frag,
                                                       .color_format = color_format,
                                                       .debug_name = "test pattern pipeline"})),
      format_(color_format) {}

void TestPattern::record(VkCommandBuffer cmd, const gpu::FrameTarget& target, float time_s) const {
  if (target.color_format != format_)
    throw gpu::VulkanError(VK_ERROR_FORMAT_NOT_SUPPORTED, "drawing the test pattern into a target of another format");
  gpu::begin_rendering(cmd, target);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_.get());
  gpu::TestPatternPush push{{float(target.extent.width), float(target.extent.height), time_s, 0.0f}};
  vkCmdPushConstants(cmd, pipeline_.layout.get(), pipeline_.push_constant_stages, 0, sizeof(push), &push);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  gpu::end_rendering(cmd);
}

}  // namespace relume::testing
