// Headless rendering on the shared backend, compared with exactly computed pixel values.
#include <array>
#include <cstring>

#include <gtest/gtest.h>

#include "engine/gpu/error.h"
#include "engine/gpu/pipeline.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/target.h"
#include "gpu_fixture.h"
#include "relume/interface.h"
#include "relume/push/textured_quad.h"
#include "relume_shaders/textured_quad_frag.h"
#include "relume_shaders/textured_quad_vert.h"
#include "tests/support/test_pattern.h"

namespace relume::test {
namespace {

using Rgba = std::array<uint8_t, 4>;

static_assert(sizeof(gpu::TexturedQuadPush) == shaders::textured_quad_vert_push_constant_size);
static_assert(sizeof(gpu::TexturedQuadPush) == shaders::textured_quad_frag_push_constant_size);

Rgba at(const CpuImage& image, uint32_t x, uint32_t y) {
  const std::byte* p = image.pixel(x, y);
  return {uint8_t(p[0]), uint8_t(p[1]), uint8_t(p[2]), uint8_t(p[3])};
}

// Counts pixels that differ from `expected` and reports the first few.
int count_mismatches(const CpuImage& image, const std::function<Rgba(uint32_t, uint32_t)>& expected) {
  int mismatches = 0;
  for (uint32_t y = 0; y < image.height; ++y)
    for (uint32_t x = 0; x < image.width; ++x) {
      Rgba got = at(image, x, y), want = expected(x, y);
      if (got != want && ++mismatches <= 5)
        ADD_FAILURE() << "pixel (" << x << ", " << y << "): got " << int(got[0]) << "," << int(got[1]) << ","
                      << int(got[2]) << "," << int(got[3]) << " expected " << int(want[0]) << "," << int(want[1]) << ","
                      << int(want[2]) << "," << int(want[3]);
    }
  return mismatches;
}

using RenderTest = GpuTest;

TEST_F(RenderTest, ClearIsExact) {
  gpu::OffscreenTarget target(device(), {.width = 17, .height = 9, .color_format = VK_FORMAT_R8G8B8A8_UNORM});
  target.render([](VkCommandBuffer cmd, const gpu::FrameTarget& frame) {
    gpu::begin_rendering(cmd, frame, {.color = {51 / 255.0f, 102 / 255.0f, 153 / 255.0f, 204 / 255.0f}});
    gpu::end_rendering(cmd);
  });
  CpuImage image = target.read_color();
  ASSERT_EQ(image.width, 17u);
  ASSERT_EQ(image.height, 9u);
  EXPECT_EQ(count_mismatches(image, [](uint32_t, uint32_t) { return Rgba{51, 102, 153, 204}; }), 0);
}

// Two quads from one pipeline, one page descriptor set, and different push constants per draw.
TEST_F(RenderTest, TexturedQuadsWithPushConstantsAndPageSet) {
  constexpr uint32_t kSize = 64, kTex = 4;
  std::array<Rgba, kTex * kTex> texels;
  for (uint32_t i = 0; i < texels.size(); ++i)
    texels[i] = {uint8_t(17 * i), uint8_t(255 - 13 * i), uint8_t(40 + 11 * i), uint8_t(255 - 3 * i)};

  gpu::Image texture =
      gpu::create_image(device(), {.width = kTex,
                                   .height = kTex,
                                   .format = VK_FORMAT_R8G8B8A8_UNORM,
                                   .usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                   .debug_name = "test texture"});
  gpu::upload_image(device(), texture, std::as_bytes(std::span(texels)));
  gpu::UniqueSampler sampler = gpu::create_sampler(device(), {.filter = VK_FILTER_NEAREST});

  gpu::Pipeline pipeline = gpu::create_graphics_pipeline(device(), {.vertex = &shaders::textured_quad_vert,
                                                                    .fragment = &shaders::textured_quad_frag,
                                                                    .color_format = VK_FORMAT_R8G8B8A8_UNORM,
                                                                    .debug_name = "textured quad"});
  ASSERT_EQ(pipeline.set_layouts.size(), gpu::kSetPage + 1);
  EXPECT_EQ(pipeline.push_constant_size, sizeof(gpu::TexturedQuadPush));

  VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1}};
  gpu::UniqueDescriptorPool pool = gpu::create_descriptor_pool(device(), {.max_sets = 1, .sizes = sizes});
  VkDescriptorSet page = gpu::allocate_descriptor_set(device(), pool.get(), pipeline.set_layouts[gpu::kSetPage].get());
  gpu::write_combined_image_sampler(device(), page, gpu::kBindingPageColor, texture.view.get(), sampler.get());

  // Quad A: the whole texture over pixels [16, 48) x [16, 48), 8x8 pixels per texel, untinted.
  gpu::TexturedQuadPush quad_a{{-0.5f, -0.5f, 0.5f, 0.5f}, {0, 0, 1, 1}, {1, 1, 1, 1}};
  // Quad B: texel (2, 1) alone over pixels [0, 8) x [56, 64), red and alpha forced to 0 and 1 by the tint.
  gpu::TexturedQuadPush quad_b{{-1.0f, 0.75f, -0.75f, 1.0f}, {0.5f, 0.25f, 0.75f, 0.5f}, {0, 1, 1, 1}};

  gpu::OffscreenTarget target(device(), {.width = kSize, .height = kSize, .color_format = VK_FORMAT_R8G8B8A8_UNORM});
  target.render([&](VkCommandBuffer cmd, const gpu::FrameTarget& frame) {
    gpu::begin_rendering(cmd, frame, {.color = {0, 0, 0, 1}});
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.layout.get(), gpu::kSetPage, 1, &page, 0,
                            nullptr);
    for (const gpu::TexturedQuadPush& quad : {quad_a, quad_b}) {
      vkCmdPushConstants(cmd, pipeline.layout.get(), pipeline.push_constant_stages, 0, sizeof(quad), &quad);
      vkCmdDraw(cmd, 6, 1, 0, 0);
    }
    gpu::end_rendering(cmd);
  });
  CpuImage image = target.read_color();

  auto expected = [&](uint32_t x, uint32_t y) -> Rgba {
    if (x >= 16 && x < 48 && y >= 16 && y < 48) return texels[((y - 16) / 8) * kTex + (x - 16) / 8];
    if (x < 8 && y >= 56) {
      Rgba t = texels[1 * kTex + 2];
      return {0, t[1], t[2], t[3]};
    }
    return {0, 0, 0, 255};
  };
  EXPECT_EQ(count_mismatches(image, expected), 0);
}

// The demo's test card, checked against the formula in shaders/glsl/test_pattern.frag.
TEST_F(RenderTest, TestPatternMatchesItsDefinition) {
  constexpr uint32_t kWidth = 128, kHeight = 64;
  testing::TestPattern pattern(device(), VK_FORMAT_R8G8B8A8_UNORM);
  gpu::OffscreenTarget target(device(), {.width = kWidth, .height = kHeight, .color_format = VK_FORMAT_R8G8B8A8_UNORM});
  target.render([&](VkCommandBuffer cmd, const gpu::FrameTarget& frame) { pattern.record(cmd, frame, 0.0f); });
  CpuImage image = target.read_color();
  // Bars: 0.75 * 255 = 191.25 -> 191; ramp level k/15 of 255 is 17k, exact.
  EXPECT_EQ(at(image, 0, 0), (Rgba{191, 191, 191, 255}));        // white bar
  EXPECT_EQ(at(image, 20, 10), (Rgba{191, 191, 0, 255}));        // yellow bar
  EXPECT_EQ(at(image, 127, 31), (Rgba{0, 0, 0, 255}));           // black bar
  EXPECT_EQ(at(image, 8 * 3 + 1, 35), (Rgba{51, 51, 51, 255}));  // ramp step 3
  EXPECT_EQ(at(image, 127, 39), (Rgba{255, 255, 255, 255}));     // ramp step 15
  // Checker below the ramp: 16-px squares alternate 0.1 and 0.9 (25.5 -> 25 or 26 by the rounding rule).
  Rgba dark = at(image, 56, 50), light = at(image, 40, 50);
  EXPECT_NEAR(dark[0], 26, 1);
  EXPECT_NEAR(light[0], 230, 1);
}

TEST_F(RenderTest, DepthTargetReadsBackTheClearDepth) {
  gpu::OffscreenTarget target(
      device(),
      {.width = 8, .height = 8, .color_format = VK_FORMAT_R8G8B8A8_UNORM, .depth_format = VK_FORMAT_D32_SFLOAT});
  target.render([](VkCommandBuffer cmd, const gpu::FrameTarget& frame) {
    gpu::begin_rendering(cmd, frame, {.depth = 0.375f});
    gpu::end_rendering(cmd);
  });
  CpuImage depth = target.read_depth();
  ASSERT_EQ(depth.type, PixelType::f32);
  float value = 0;
  std::memcpy(&value, depth.pixel(3, 5), sizeof(value));
  EXPECT_EQ(value, 0.375f);
}

TEST_F(RenderTest, ReadingATargetBeforeRenderingIsAnError) {
  gpu::OffscreenTarget target(device(), {.width = 4, .height = 4});
  EXPECT_THROW(target.read_color(), gpu::VulkanError);
}

TEST_F(RenderTest, OversizedImageIsRefusedWithTheLimit) {
  uint32_t too_big = device().info().limits.maxImageDimension2D + 1;
  try {
    gpu::create_image(device(), {.width = too_big, .height = 4, .usage = VK_IMAGE_USAGE_SAMPLED_BIT});
    FAIL() << "expected an error";
  } catch (const gpu::VulkanError& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(too_big)), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace relume::test
