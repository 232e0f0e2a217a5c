// relume::Limits: their text form, and each limit refusing what passes it with a message that names
// the file or the call and the limit (pure CPU: the frame check is tested with a made-up device).
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/limits.h"
#include "engine/core/text_file.h"
#include "engine/image/cpu_image.h"
#include "engine/runtime/renderer.h"
#include "engine/scene/paper_map.h"
#include "engine/scene/scene.h"
#include "engine/sprite/sprite_meta.h"
#include "prerender/model/model.h"
#include "tests/temp_dir.h"

namespace relume {
namespace {

// Sets limits for one test and puts the defaults back.
struct ScopedLimits {
  explicit ScopedLimits(const std::string& text) { set_current_limits(parse_limits(text, Limits{}, "test")); }
  ~ScopedLimits() { set_current_limits(Limits{}); }
};

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(Limits, ParseSetsNamedFieldsWithSuffixes) {
  const Limits l = parse_limits("image_side=4096, file_bytes=2G,text_file_bytes=512K,lights=10,objects=1M", {}, "--limit");
  EXPECT_EQ(l.image_side, 4096u);
  EXPECT_EQ(l.file_bytes, 2ull << 30);
  EXPECT_EQ(l.text_file_bytes, 512ull << 10);
  EXPECT_EQ(l.lights, 10u);
  EXPECT_EQ(l.objects, 1u << 20);
  EXPECT_EQ(l.triangles, Limits{}.triangles);  // untouched
  EXPECT_EQ(parse_limits(to_string(l), {}, "round trip").file_bytes, l.file_bytes);
  EXPECT_EQ(to_string(parse_limits(to_string(l), {}, "x")), to_string(l));
}

TEST(Limits, ParseRefusesWhatIsNoLimit) {
  auto message = [](const std::string& text) { return refusal([&] { parse_limits(text, {}, "--limit"); }); };
  EXPECT_TRUE(contains(message("pixels=3"), "--limit: \"pixels=3\": no such limit (names: image_side, file_bytes"));
  EXPECT_TRUE(contains(message("lights"), "expected NAME=VALUE"));
  EXPECT_TRUE(contains(message("lights=-1"), "whole number"));
  EXPECT_TRUE(contains(message("lights=1.5"), "whole number"));
  EXPECT_TRUE(contains(message("lights=0"), "at least 1"));
  EXPECT_TRUE(contains(message("lights=5G"), "below 2^32"));
  EXPECT_TRUE(contains(message("file_bytes=99999999999999999999"), "whole number"));
  EXPECT_TRUE(contains(message("file_bytes=17179869184G"), "too large"));
  try {
    parse_limits("x=1", {}, "--limit");
    ADD_FAILURE() << "an unknown limit was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::usage);
  }
}

TEST(Limits, TextFilesPastTheLimitAreRefusedBeforeReading) {
  test::TempDir dir("relume-limits");
  const auto file = dir.path / "scene.json";
  std::ofstream(file) << R"({"format": "relume-scene", "version": 1, "sprites": [], "objects": []})";
  EXPECT_NO_THROW(scene::read_scene_json(file));
  ScopedLimits small("text_file_bytes=16");
  const std::string m = refusal([&] { scene::read_scene_json(file); });
  EXPECT_TRUE(contains(m, "scene.json")) << m;
  EXPECT_TRUE(contains(m, "text_file_bytes limit (16;")) << m;
}

std::string scene_with(int objects, int lights) {
  std::string s = R"({"format": "relume-scene", "version": 1, "sprites": [{"name": "t", "path": "t"}], "objects": [)";
  for (int i = 0; i < objects; ++i) s += std::string(i ? "," : "") + R"({"sprite": "t", "position": [0, 0, 0]})";
  s += R"(], "lights": {"point": [)";
  for (int i = 0; i < lights; ++i) s += std::string(i ? "," : "") + R"({"position": [0, 0, 9], "color": [1, 1, 1]})";
  return s + "]}}";
}

TEST(Limits, ScenesPastTheObjectOrLightLimitAreRefused) {
  EXPECT_NO_THROW(scene::parse_scene_json(scene_with(3, 3), "s.json"));
  ScopedLimits small("objects=2,lights=2");
  EXPECT_NO_THROW(scene::parse_scene_json(scene_with(2, 2), "s.json"));
  const std::string objects = refusal([] { scene::parse_scene_json(scene_with(3, 0), "s.json"); });
  EXPECT_TRUE(contains(objects, "s.json: objects: 3 objects, above the objects limit (2;")) << objects;
  const std::string lights = refusal([] { scene::parse_scene_json(scene_with(0, 3), "s.json"); });
  EXPECT_TRUE(contains(lights, "s.json: lights: 3 lights, above the lights limit (2;")) << lights;
}

TEST(Limits, PaperMapTilesCountAsObjects) {
  const auto map = std::filesystem::path(RELUME_SHARED_DIR) / "seed-assets/maps/testMap.yaml";
  const size_t tiles = scene::read_paper_map_yaml(map).placed.size();
  ASSERT_GT(tiles, 10u);
  ScopedLimits small("objects=10");
  const std::string m = refusal([&] { scene::read_paper_map_yaml(map); });
  EXPECT_TRUE(contains(m, "testMap.yaml")) << m;
  EXPECT_TRUE(contains(m, "objects limit (10;")) << m;
}

TEST(Limits, ImagesPastTheSideOrFileLimitAreRefused) {
  test::TempDir dir("relume-limits");
  const auto file = dir.path / "layer.png";
  write_image_file(file, CpuImage::make(40, 20, 4, PixelType::u8));
  EXPECT_NO_THROW(read_png_file(file));
  {
    ScopedLimits small("image_side=32");
    const std::string m = refusal([&] { read_png_file(file); });
    EXPECT_TRUE(contains(m, "layer.png")) << m;
    EXPECT_TRUE(contains(m, "40x20 is outside 1..32 (the image_side limit (32;")) << m;
  }
  {
    ScopedLimits small("file_bytes=10");
    const std::string m = refusal([&] { read_png_file(file); });
    EXPECT_TRUE(contains(m, "layer.png")) << m;
    EXPECT_TRUE(contains(m, "the file_bytes limit (10;")) << m;
  }
}

TEST(Limits, ModelsPastTheTriangleOrFileLimitAreRefused) {
  const auto box = std::filesystem::path(RELUME_SHARED_DIR) / "models/Box/glTF-Binary/Box.glb";  // 12 triangles
  EXPECT_NO_THROW(prerender::load_gltf(box));
  {
    ScopedLimits small("triangles=11");
    const std::string m = refusal([&] { prerender::load_gltf(box); });
    EXPECT_TRUE(contains(m, "Box.glb")) << m;
    EXPECT_TRUE(contains(m, "more than 11 triangles")) << m;
    EXPECT_TRUE(contains(m, "triangles limit (11;")) << m;
  }
  {
    ScopedLimits small("file_bytes=100");
    const std::string m = refusal([&] { prerender::load_gltf(box); });
    EXPECT_TRUE(contains(m, "Box.glb")) << m;
    EXPECT_TRUE(contains(m, "file_bytes limit (100;")) << m;
  }
  ScopedLimits exact("triangles=12");
  EXPECT_NO_THROW(prerender::load_gltf(box));
}

// lavapipe's numbers: 16384 px sides, one 2 GiB heap.
runtime::FrameLimits lavapipe() {
  return {.max_dimension = 16384, .dimension_source = "maxImageDimension2D", .heap_bytes = 2ull << 30,
          .device_name = "llvmpipe"};
}

TEST(FrameLimits, FramesPastTheHeapAreRefusedNamingTheLargestThatFits) {
  // G-buffer 32 bytes a pixel, target 4, readback 4: 40 a pixel, so 7327 x 7327 is the largest square.
  EXPECT_EQ(runtime::frame_image_bytes({100, 10}, 4, true), 40u * 1000);
  EXPECT_EQ(runtime::frame_image_bytes({100, 10}, 4, false), 36u * 1000);
  EXPECT_NO_THROW(runtime::check_frame_extent(lavapipe(), {7327, 7327}, 4, true, "scene.json: output"));
  const std::string m =
      refusal([] { runtime::check_frame_extent(lavapipe(), {7700, 7700}, 4, true, "scene.json: output"); });
  EXPECT_TRUE(contains(m, "scene.json: output: a 7700x7700 frame needs 2262 MiB")) << m;
  EXPECT_TRUE(contains(m, "than the 2048 MiB device memory heap of llvmpipe")) << m;
  EXPECT_TRUE(contains(m, "the largest frame of this shape is 7327x7327")) << m;
  try {
    runtime::check_frame_extent(lavapipe(), {7700, 7700}, 4, true, "x");
    ADD_FAILURE() << "a frame past the heap was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::input);  // the user's size to change: exit 1
  }
  const std::string side = refusal([] { runtime::check_frame_extent(lavapipe(), {16385, 8}, 4, true, "--width"); });
  EXPECT_TRUE(contains(side, "--width: 16385x8 has a side above 16384 px")) << side;
}

TEST(FrameLimits, ClampKeepsTheShapeAndFits) {
  for (VkExtent2D wanted : {VkExtent2D{20000, 10000}, VkExtent2D{9000, 9000}, VkExtent2D{16384, 100},
                            VkExtent2D{65536, 65536}, VkExtent2D{1, 65536}}) {
    const VkExtent2D fit = runtime::clamp_frame_extent(lavapipe(), wanted, 4, false);
    EXPECT_NO_THROW(runtime::check_frame_extent(lavapipe(), fit, 4, false, "fit")) << fit.width << "x" << fit.height;
    EXPECT_NEAR(double(fit.width) / fit.height, double(wanted.width) / wanted.height,
                0.01 * double(wanted.width) / wanted.height + 1.0 / fit.height);
    // Within 0.2% of the largest: one more percent would not fit.
    EXPECT_ANY_THROW(runtime::check_frame_extent(
        lavapipe(), {uint32_t(fit.width * 1.01) + 1, uint32_t(fit.height * 1.01) + 1}, 4, false, "larger"));
  }
  const VkExtent2D small{640, 480};
  const VkExtent2D same = runtime::clamp_frame_extent(lavapipe(), small, 4, false);
  EXPECT_EQ(same.width, 640u);
  EXPECT_EQ(same.height, 480u);
}

TEST(FrameLimits, TheImageSideLimitLowersTheDevicesAndSaysSo) {
  gpu::DeviceInfo device;
  device.name = "some GPU";
  device.limits.maxImageDimension2D = 32768;
  device.memory.memoryHeapCount = 2;
  device.memory.memoryHeaps[0] = {256ull << 20, 0};  // host memory: not counted
  device.memory.memoryHeaps[1] = {8ull << 30, VK_MEMORY_HEAP_DEVICE_LOCAL_BIT};
  runtime::FrameLimits l = gpu::image_limits(device);
  EXPECT_EQ(l.max_dimension, 16384u);  // image_side's default is below the device's
  EXPECT_EQ(l.heap_bytes, 8ull << 30);
  ScopedLimits small("image_side=1000");
  l = gpu::image_limits(device);
  EXPECT_EQ(l.max_dimension, 1000u);
  const std::string m = refusal([&] { runtime::check_frame_extent(l, {1001, 10}, 4, true, "--width/--height"); });
  EXPECT_TRUE(contains(m, "--width/--height: 1001x10 has a side above 1000 px, the image_side limit (1000;")) << m;
}

}  // namespace
}  // namespace relume
