// What needs no pixels needs no GPU: device choice, memory types, errors, the camera maths.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include <filesystem>

#include <unistd.h>

#include "engine/gpu/device_selection.h"
#include "engine/gpu/error.h"
#include "engine/gpu/pipeline.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/retire_list.h"
#include "engine/image/cpu_image.h"
#include "engine/platform/swapchain.h"
#include "engine/view/dimetric.h"
#include "prerender/camera.h"
#include "relume_shaders/textured_quad_frag.h"
#include "relume_shaders/textured_quad_vert.h"

namespace relume::test {
namespace {

using gpu::DeviceCandidate;

DeviceCandidate candidate(uint32_t index, const char* name, VkPhysicalDeviceType type,
                          std::vector<std::string> problems = {}) {
  return {index, name, type, VK_API_VERSION_1_3, std::move(problems)};
}

TEST(DeviceSelection, PrefersDiscreteThenIntegratedThenCpu) {
  std::vector<DeviceCandidate> all = {candidate(0, "llvmpipe (LLVM 15.0.6, 256 bits)", VK_PHYSICAL_DEVICE_TYPE_CPU),
                                      candidate(1, "Intel UHD 770", VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU),
                                      candidate(2, "NVIDIA GeForce RTX 4070", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU)};
  EXPECT_EQ(gpu::choose_device(all, "").chosen, 2u);
  all.pop_back();
  EXPECT_EQ(gpu::choose_device(all, "").chosen, 1u);
  all.pop_back();
  gpu::DeviceChoice cpu = gpu::choose_device(all, "");
  EXPECT_EQ(cpu.chosen, 0u);
  EXPECT_NE(cpu.reason.find("CPU"), std::string::npos) << cpu.reason;
}

TEST(DeviceSelection, SkipsUnsuitableDevicesAndSaysWhy) {
  std::vector<DeviceCandidate> all = {
      candidate(0, "Old GPU", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, {"supports Vulkan 1.1.0, Relume needs 1.3"}),
      candidate(1, "llvmpipe", VK_PHYSICAL_DEVICE_TYPE_CPU)};
  gpu::DeviceChoice choice = gpu::choose_device(all, "");
  EXPECT_EQ(choice.chosen, 1u);
  EXPECT_NE(choice.reason.find("Old GPU"), std::string::npos) << choice.reason;
  EXPECT_NE(choice.reason.find("needs 1.3"), std::string::npos) << choice.reason;

  all.pop_back();
  gpu::DeviceChoice none = gpu::choose_device(all, "");
  EXPECT_FALSE(none.chosen);
  EXPECT_NE(none.reason.find("needs 1.3"), std::string::npos) << none.reason;
}

TEST(DeviceSelection, RequestByIndexOrCaseInsensitiveName) {
  std::vector<DeviceCandidate> all = {candidate(0, "NVIDIA GeForce RTX 4070", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU),
                                      candidate(1, "llvmpipe (LLVM 15)", VK_PHYSICAL_DEVICE_TYPE_CPU)};
  EXPECT_EQ(gpu::choose_device(all, "1").chosen, 1u);
  EXPECT_EQ(gpu::choose_device(all, "LLVMPIPE").chosen, 1u);
  EXPECT_EQ(gpu::choose_device(all, "geforce").chosen, 0u);
  gpu::DeviceChoice missing = gpu::choose_device(all, "radeon");
  EXPECT_FALSE(missing.chosen);
  EXPECT_NE(missing.reason.find("llvmpipe"), std::string::npos) << "lists the devices there are: " << missing.reason;
  EXPECT_FALSE(gpu::choose_device(all, "7").chosen);
  EXPECT_FALSE(gpu::choose_device({}, "").chosen);
}

TEST(DeviceSelection, RequestedButUnsuitableIsAnErrorNotAFallback) {
  std::vector<DeviceCandidate> all = {
      candidate(0, "llvmpipe", VK_PHYSICAL_DEVICE_TYPE_CPU),
      candidate(1, "Old GPU", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, {"no dynamicRendering"})};
  gpu::DeviceChoice choice = gpu::choose_device(all, "old");
  EXPECT_FALSE(choice.chosen);
  EXPECT_NE(choice.reason.find("no dynamicRendering"), std::string::npos) << choice.reason;
}

TEST(MemoryTypes, RequiredFlagsThenPreferred) {
  VkPhysicalDeviceMemoryProperties memory{};
  memory.memoryTypeCount = 3;
  memory.memoryTypes[0].propertyFlags = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
  memory.memoryTypes[1].propertyFlags = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  memory.memoryTypes[2].propertyFlags =
      VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT | VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
  EXPECT_EQ(gpu::find_memory_type(memory, 0b111, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT), 0u);
  EXPECT_EQ(
      gpu::find_memory_type(memory, 0b111, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT, VK_MEMORY_PROPERTY_HOST_CACHED_BIT),
      2u);
  // Preferred flags are a wish: without a cached type the plain host-visible one is taken.
  EXPECT_EQ(
      gpu::find_memory_type(memory, 0b011, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT, VK_MEMORY_PROPERTY_HOST_CACHED_BIT),
      1u);
  // The resource's allowed types are respected even when a better type exists.
  EXPECT_EQ(gpu::find_memory_type(memory, 0b001, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT), std::nullopt);
}

TEST(Errors, CarryTheResultNameAndWhatWasBeingDone) {
  gpu::VulkanError lost(VK_ERROR_DEVICE_LOST, "submitting a frame");
  std::string text = lost.what();
  EXPECT_NE(text.find("submitting a frame"), std::string::npos) << text;
  EXPECT_NE(text.find("VK_ERROR_DEVICE_LOST"), std::string::npos) << text;
  EXPECT_EQ(lost.result(), VK_ERROR_DEVICE_LOST);
  EXPECT_STREQ(gpu::vk_result_name(VK_ERROR_OUT_OF_DEVICE_MEMORY), "VK_ERROR_OUT_OF_DEVICE_MEMORY");
  EXPECT_THROW(gpu::check(VK_ERROR_OUT_OF_HOST_MEMORY, "x"), gpu::VulkanError);
  EXPECT_NO_THROW(gpu::check(VK_SUCCESS, "x"));
  EXPECT_TRUE(gpu::check_swapchain(VK_ERROR_OUT_OF_DATE_KHR, "presenting"));
  EXPECT_TRUE(gpu::check_swapchain(VK_SUBOPTIMAL_KHR, "presenting"));
  EXPECT_FALSE(gpu::check_swapchain(VK_SUCCESS, "presenting"));
  EXPECT_THROW(gpu::check_swapchain(VK_ERROR_SURFACE_LOST_KHR, "presenting"), gpu::VulkanError);
}

TEST(Reflection, MergesStagesIntoSetLayouts) {
  const shaders::ShaderBlob* stages[] = {&shaders::textured_quad_vert, &shaders::textured_quad_frag};
  std::vector<gpu::SetBindings> sets = gpu::merge_reflected_sets(stages);
  ASSERT_EQ(sets.size(), 2u);  // set 0 (per frame) unused by this pipeline, set 1 the page
  EXPECT_TRUE(sets[0].bindings.empty());
  ASSERT_EQ(sets[1].bindings.size(), 1u);
  EXPECT_EQ(sets[1].bindings[0].binding, 0u);
  EXPECT_EQ(sets[1].bindings[0].descriptorType, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER);
  EXPECT_EQ(sets[1].bindings[0].stageFlags, VkShaderStageFlags(VK_SHADER_STAGE_FRAGMENT_BIT));
}

TEST(Swapchain, SurfaceFormatAndExtentChoice) {
  std::vector<VkSurfaceFormatKHR> formats = {{VK_FORMAT_B8G8R8A8_UNORM, VK_COLOR_SPACE_SRGB_NONLINEAR_KHR},
                                             {VK_FORMAT_B8G8R8A8_SRGB, VK_COLOR_SPACE_SRGB_NONLINEAR_KHR}};
  EXPECT_EQ(platform::choose_surface_format(formats).format, VK_FORMAT_B8G8R8A8_SRGB);
  formats.pop_back();
  EXPECT_EQ(platform::choose_surface_format(formats).format, VK_FORMAT_B8G8R8A8_UNORM);

  VkSurfaceCapabilitiesKHR caps{};
  caps.currentExtent = {UINT32_MAX, UINT32_MAX};
  caps.minImageExtent = {1, 1};
  caps.maxImageExtent = {4096, 2048};
  VkExtent2D clamped = platform::choose_extent(caps, {5000, 600});
  EXPECT_EQ(clamped.width, 4096u);
  EXPECT_EQ(clamped.height, 600u);
  caps.currentExtent = {800, 600};
  EXPECT_EQ(platform::choose_extent(caps, {1, 1}).width, 800u);
}

// docs/CONVENTIONS.md: sx = (x + y)/sqrt(2), sy = (y - x)/sqrt(2) * sin(a) + z * cos(a).
TEST(Dimetric, MatchesTheDesignFormula) {
  for (double a : {0.0, 30.0, 45.0, 60.0, 90.0}) {
    double s = std::sin(a * M_PI / 180), c = std::cos(a * M_PI / 180);
    for (glm::dvec3 p : {glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1), glm::dvec3(3, -7, 2.5)}) {
      glm::dvec2 screen = view::project(a, p);
      EXPECT_NEAR(screen.x, (p.x + p.y) / std::sqrt(2.0), 1e-12);
      EXPECT_NEAR(screen.y, (p.y - p.x) / std::sqrt(2.0) * s + p.z * c, 1e-12);
    }
    // The camera looks from +X/-Y and from above: those points are nearer.
    EXPECT_GT(view::toward_camera(a, {1, -1, 0}), view::toward_camera(a, {-1, 1, 0})) << a;
    if (a > 0) {
      EXPECT_GT(view::toward_camera(a, {0, 0, 1}), 0.0) << a;
    }
  }
}

TEST(SpriteCamera, OriginPixelAndClipMatrixAgree) {
  prerender::SpriteCamera camera{.angle_deg = 30,
                                 .facing_deg = 90,
                                 .pixels_per_unit = 45.44,
                                 .width = 128,
                                 .height = 96,
                                 .origin_x = 64.5,
                                 .origin_y = 48.5};
  // The origin projects where the camera says, here the centre of pixel (64, 48).
  glm::dvec2 origin = prerender::world_to_image(camera, {0, 0, 0});
  EXPECT_DOUBLE_EQ(origin.x, 64.5);
  EXPECT_DOUBLE_EQ(origin.y, 48.5);
  // Facing 90 turns model +X into world +Y.
  glm::dvec3 world = prerender::model_to_world(camera, {1, 0, 0});
  EXPECT_NEAR(world.x, 0.0, 1e-12);
  EXPECT_NEAR(world.y, 45.44, 1e-12);

  glm::mat4 clip = prerender::model_to_clip(camera);
  for (glm::dvec3 p : {glm::dvec3(0.3, -0.2, 0.5), glm::dvec3(-1, 0.7, 0), glm::dvec3(0, 0, 0)}) {
    glm::dvec2 image = prerender::world_to_image(camera, prerender::model_to_world(camera, p));
    glm::vec4 c = clip * glm::vec4(glm::vec3(p), 1.0f);
    EXPECT_NEAR((c.x + 1) * 0.5 * camera.width, image.x, 1e-3);
    EXPECT_NEAR((c.y + 1) * 0.5 * camera.height, image.y, 1e-3);
    EXPECT_GE(c.z, 0.0f);
    EXPECT_LE(c.z, 1.0f);
  }
  // Nearer points get smaller depth.
  glm::vec4 near_point = clip * glm::vec4(0.5f, -0.5f, 0.5f, 1.0f);
  glm::vec4 far_point = clip * glm::vec4(-0.5f, 0.5f, -0.5f, 1.0f);
  EXPECT_LT(near_point.z, far_point.z);
}

}  // namespace
}  // namespace relume::test

namespace relume::test {
namespace {

// Straight alpha must survive a PNG write/read unchanged (OpenImageIO would otherwise divide by alpha),
// and 16-bit images keep all their bits.
// An object retired while slot s is recorded lives until slot s is recorded again, and no longer.
TEST(RetireList, KeepsObjectsUntilTheirSlotComesRoundAgain) {
  struct Counted {
    explicit Counted(int* counter) : destroyed(counter) {}
    Counted(const Counted&) = delete;
    ~Counted() { ++*destroyed; }
    int* destroyed;
  };
  int destroyed = 0;
  {
    gpu::RetireList list(2);
    list.begin_frame(0);
    list.retire(std::make_unique<Counted>(&destroyed));
    list.begin_frame(1);  // the other slot's frame may still be in flight
    EXPECT_EQ(destroyed, 0);
    list.retire(std::make_unique<Counted>(&destroyed));
    list.begin_frame(0);  // slot 0's fence was waited on: its frame, and every earlier one, is done
    EXPECT_EQ(destroyed, 1);
    list.begin_frame(1);
    EXPECT_EQ(destroyed, 2);
    list.retire(std::make_unique<Counted>(&destroyed));
    EXPECT_THROW(list.begin_frame(2), std::invalid_argument);
  }
  EXPECT_EQ(destroyed, 3);  // what is left goes with the list
}

TEST(ImageFiles, PngRoundTripKeepsStraightAlphaAnd16Bits) {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("relume-png-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  CpuImage rgba = CpuImage::make(3, 2, 4, PixelType::u8);
  for (size_t i = 0; i < rgba.pixels.size(); ++i) rgba.pixels[i] = std::byte(uint8_t(37 * i + 11));
  rgba.pixel(1, 1)[3] = std::byte{0};  // colour under zero alpha is kept too
  write_image_file(dir / "rgba.png", rgba);
  CpuImage back = read_png_file(dir / "rgba.png");
  EXPECT_EQ(back.channels, 4u);
  EXPECT_EQ(back.pixels, rgba.pixels);

  CpuImage deep = CpuImage::make(2, 2, 3, PixelType::u16);
  for (size_t i = 0; i < deep.pixels.size(); ++i) deep.pixels[i] = std::byte(uint8_t(101 * i + 7));
  write_image_file(dir / "deep.png", deep);
  CpuImage deep_back = read_png_file(dir / "deep.png");
  EXPECT_EQ(deep_back.type, PixelType::u16);
  EXPECT_EQ(deep_back.pixels, deep.pixels);
  // No temporary file is left behind.
  size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2u);
  std::filesystem::remove_all(dir);

  EXPECT_THROW(read_png_file(dir / "missing.png"), ImageFileError);
}

}  // namespace
}  // namespace relume::test
