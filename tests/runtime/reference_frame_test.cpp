// The whole-frame reference (engine/runtime/reference_frame.h) against the Vulkan renderer on the
// paper's map, lavapipe, validation on (any message fails): the tolerances every GPU path is held to,
// and a negative control that shows the comparison can fail.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/common.hpp>

#include "engine/gpu/target.h"
#include "engine/runtime/reference_frame.h"
#include "engine/runtime/renderer.h"
#include "engine/runtime/scene_runtime.h"
#include "engine/scene/paper_map.h"
#include "engine/scene/scene.h"
#include "tests/gpu_fixture.h"
#include "tests/runtime/synthetic_sprites.h"
#include "engine/lighting/light_binning.h"
#include "engine/runtime/sprite_source.h"

namespace relume {
namespace {

const std::filesystem::path kMapFile = std::filesystem::path(RELUME_SHARED_DIR) / "seed-assets/maps/testMap.yaml";

class ReferenceFrameTest : public test::GpuTest {
 protected:
  CpuImage render(runtime::SceneRuntime& scene, const runtime::FrameDesc& frame, uint32_t w, uint32_t h,
                  runtime::RendererDesc desc = {}) {
    runtime::Renderer renderer(device(), scene.pages(), desc);
    gpu::OffscreenTarget target(device(), {.width = w, .height = h, .color_format = desc.color_format});
    target.render([&](VkCommandBuffer cmd, const gpu::FrameTarget& t) { renderer.record(cmd, t, frame); });
    return target.read_color();
  }

  static runtime::ReferenceFrame reference(const runtime::CpuFrameDesc& frame) {
    const auto t0 = std::chrono::steady_clock::now();
    runtime::ReferenceFrame r = runtime::render_reference_frame(frame);
    std::printf("  reference %ux%u: %.0f ms\n", frame.width, frame.height,
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    return r;
  }

  static runtime::FrameError compare(const CpuImage& image, const runtime::ReferenceFrame& ref,
                                     const std::string& name) {
    const runtime::FrameError e = runtime::compare_to_reference(image, ref);
    std::printf(
        "%-36s max %.3f opaque (%llu px), %.3f translucent (%llu px), %.3f background; %.4f%% of pixels off by > 1, "
        "%.4f%% by > 0.5; worst at (%u, %u)\n",
        name.c_str(), e.max_opaque, (unsigned long long)e.opaque_pixels, e.max_translucent,
        (unsigned long long)e.translucent_pixels, e.max_background, 100.0 * e.share_over_one, 100.0 * e.share_over_half,
        e.worst_x, e.worst_y);
    return e;
  }

  // The tolerances of tests/runtime: a shader output within 1 unit; blending 1.5, because llvmpipe
  // rounds the shaded colour to 8 bits before it blends; the background exact.
  static void expect_within_tolerance(const runtime::FrameError& e, const std::string& name) {
    EXPECT_LE(e.max_opaque, 1.0) << name << ": worst pixel (" << e.worst_x << ", " << e.worst_y << ")";
    EXPECT_LE(e.max_translucent, 1.5) << name;
    EXPECT_EQ(e.max_background, 0.0) << name;
    EXPECT_GT(e.opaque_pixels, 10000u) << name << ": the map must cover much of the frame";
  }
};

// The map as `relume render` loads it (2 directional + 2 point lights), frame 0 and a later frame
// zoomed in, with both object paths.
TEST_F(ReferenceFrameTest, PaperMapMatchesTheRenderer) {
  runtime::SceneRuntime scene(device(), kMapFile);
  constexpr uint32_t w = 320, h = 240;
  struct Case {
    const char* name;
    uint32_t frame;
    double zoom;
    runtime::ObjectPath path;
  };
  // Zoom 2: every pixel centre falls a quarter texel from a texel edge, so the GPU's interpolated texel
  // coordinate cannot round onto the other texel.
  const Case cases[] = {{"map, frame 0, push", 0, 1.0, runtime::ObjectPath::push_constants},
                        {"map, frame 0, instance", 0, 1.0, runtime::ObjectPath::instance_buffer},
                        {"map, frame 7, zoom 2", 7, 2.0, runtime::ObjectPath::push_constants}};
  for (const Case& c : cases) {
    runtime::FrameDesc frame = scene.frame(c.frame);
    frame.view.zoom = c.zoom;
    const CpuImage image = render(scene, frame, w, h, {.object_path = c.path});
    const runtime::ReferenceFrame ref = reference(scene.cpu_frame(frame, w, h));
    expect_within_tolerance(compare(image, ref, c.name), c.name);
  }
}

// The paper's benchmark light set (4 directional + 8 point) and clip boxes: the paper's cell boxes on
// every tile (its renderer's culling), and on every third tile one that cuts the tile at x = 20, so
// texels outside an object's clip box are not there, on either side.
TEST_F(ReferenceFrameTest, ClipBoxesAndThePapersLightsMatchTheRenderer) {
  scene::PaperSceneOptions options;
  options.seed_assets = "..";  // sprite paths relative to maps/, as runtime::read_scene_file does
  options.directional_lights = 4;
  options.point_lights = 8;
  options.cell_clip_boxes = true;
  scene::Scene clipped = scene::scene_from_paper_map(scene::read_paper_map_yaml(kMapFile), options);
  for (size_t i = 0; i < clipped.objects.size(); i += 3) clipped.objects[i].clip_box->max.x = 20.0;
  runtime::SceneRuntime scene(device(), clipped, kMapFile);
  constexpr uint32_t w = 320, h = 240;
  const runtime::FrameDesc frame = scene.frame(3);
  const CpuImage image = render(scene, frame, w, h);
  runtime::CpuFrameDesc cpu = scene.cpu_frame(frame, w, h);
  const runtime::ReferenceFrame ref = reference(cpu);
  const runtime::FrameError e = compare(image, ref, "map, clip boxes, 4 + 8 lights");
  expect_within_tolerance(e, "clip boxes");
  // The same frame without clip boxes covers more: the cut tiles show what was behind their cut part.
  std::vector<runtime::CpuObject> unclipped(cpu.objects.begin(), cpu.objects.end());
  for (runtime::CpuObject& o : unclipped) o.clip.reset();
  cpu.objects = unclipped;
  const runtime::ReferenceFrame whole = runtime::render_reference_frame(cpu);
  size_t differ = 0;
  for (size_t i = 0; i < whole.display.size(); ++i) differ += whole.display[i] != ref.display[i];
  std::printf("  %zu px differ from the unclipped frame\n", differ);
  EXPECT_GT(differ, 1000u);
}

// ---- Shadows (docs/LIGHTING.md): the renderer's march against the reference's, on the same G-buffer.

// Pixels where the reference with shadows is darker than without by more than `by` units.
size_t shadowed_pixels(const runtime::ReferenceFrame& lit, const runtime::ReferenceFrame& shadowed, double by) {
  size_t n = 0;
  for (size_t i = 0; i < lit.display.size(); ++i)
    n += (lit.display[i].r + lit.display[i].g + lit.display[i].b) -
             (shadowed.display[i].r + shadowed.display[i].g + shadowed.display[i].b) >
         3.0 * by;
  return n;
}

// The paper's map with both of its point lights and both directional lights casting shadows: walls and
// bridges shadow the ground. The renderer agrees with the reference wherever the two marches agree; a ray
// grazing an occluder's edge may step onto the other pixel in float, so a few edge pixels differ.
TEST_F(ReferenceFrameTest, ShadowsOnThePapersMapMatchTheReference) {
  runtime::SceneRuntime scene(device(), kMapFile);
  constexpr uint32_t w = 320, h = 240;
  runtime::FrameDesc frame = scene.frame(2);
  lighting::LightSet lights = *frame.lights;
  const runtime::ReferenceFrame unshadowed = reference(scene.cpu_frame(frame, w, h));
  for (lighting::PointLight& l : lights.point) l.shadow.enabled = true;
  for (lighting::DirectionalLight& l : lights.directional) l.shadow.enabled = true;
  frame.lights = &lights;
  runtime::Renderer renderer(device(), scene.pages(), {});
  gpu::OffscreenTarget target(device(), {.width = w, .height = h, .color_format = VK_FORMAT_R8G8B8A8_UNORM});
  runtime::FrameStats stats;
  target.render([&](VkCommandBuffer cmd, const gpu::FrameTarget& t) { stats = renderer.record(cmd, t, frame); });
  EXPECT_EQ(stats.shadowed_lights, 4u);
  EXPECT_EQ(stats.point_lights + stats.directional_lights, 0u) << "shadow-casting lights are in no other loop";
  const CpuImage image = target.read_color();
  const runtime::ReferenceFrame ref = reference(scene.cpu_frame(frame, w, h));
  const runtime::FrameError e = compare(image, ref, "map, 4 shadow-casting lights");
  const size_t in_shadow = shadowed_pixels(unshadowed, ref, 4.0);
  std::printf("  %zu px in shadow (darker by > 4 units than without shadows)\n", in_shadow);
  EXPECT_GT(in_shadow, 1500u) << "the map's walls must shadow the ground";
  EXPECT_LT(e.share_over_one, 0.004) << "more than edge pixels disagree";
  EXPECT_EQ(e.max_background, 0.0);
}

// A known occluder: a dome held 60 px above a floor of the paper's grass tiles, a directional light at 45
// degrees from +x. Its shadow is the dome's outline moved 60 px toward -x: the floor there is dark, the
// floor as far toward +x is lit as without shadows, and a light with nothing in its way changes no pixel.
TEST_F(ReferenceFrameTest, ADomeCastsItsShadowWhereTheRayCastPutsIt) {
  std::vector<runtime::SpriteTexels> texels;
  texels.push_back(runtime::load_sprite_texels(std::filesystem::path(RELUME_SHARED_DIR) /
                                               "seed-assets/sprites/tiles/grass01/flat"));
  texels.push_back(test::make_dome({.radius = 24.0, .albedo_code = {0.8, 0.8, 0.8}}));
  runtime::SpritePages pages(device());
  const runtime::SpriteId tile = pages.add("tile", texels[0]), dome = pages.add("dome", texels[1]);
  // The tile's top face (its sprite's box is the paper's, not tight).
  const double top = scene::kPaperTileTopWorld, cell = scene::kPaperCellWorld;
  std::vector<runtime::DrawObject> objects;
  std::vector<runtime::CpuObject> cpu_objects;
  for (int y = -2; y <= 2; ++y)
    for (int x = -2; x <= 2; ++x) {
      objects.push_back({tile, {x * cell, y * cell, 0.0}, 0.0, {}});
      cpu_objects.push_back({&texels[0], {x * cell, y * cell, 0.0}});
    }
  const glm::dvec3 dome_at{0.0, 0.0, top + 60.0};
  objects.push_back({dome, dome_at, 0.0, {}});
  cpu_objects.push_back({&texels[1], dome_at});

  lighting::LightSet lights;
  lights.ambient.colour = glm::vec3(0.15f);
  lighting::DirectionalLight sun;
  sun.toward = {1.0, 0.0, 1.0};
  sun.intensity = 0.9f;
  lights.directional.push_back(sun);
  constexpr uint32_t w = 400, h = 300;
  runtime::FrameDesc frame;
  frame.view = {30.0, {0.0, 0.0, top}, 1.0};
  frame.objects = objects;
  runtime::CpuFrameDesc cpu;
  cpu.width = w, cpu.height = h;
  cpu.view = frame.view;
  cpu.objects = cpu_objects;
  auto draw = [&](const lighting::LightSet& l) {
    frame.lights = &l;
    runtime::Renderer renderer(device(), pages, {});
    gpu::OffscreenTarget target(device(), {.width = w, .height = h, .color_format = VK_FORMAT_R8G8B8A8_UNORM});
    target.render([&](VkCommandBuffer cmd, const gpu::FrameTarget& t) { renderer.record(cmd, t, frame); });
    return target.read_color();
  };
  const CpuImage lit = draw(lights);
  lighting::LightSet casting = lights;
  casting.directional[0].shadow.enabled = true;
  const CpuImage shadowed = draw(casting);
  cpu.lights = &casting;
  const runtime::FrameError e = compare(shadowed, reference(cpu), "dome over tiles, hard shadow");
  EXPECT_LT(e.share_over_one, 0.002);

  const lighting::View view{30.0, frame.view.centre, 1.0, int(w), int(h)};
  auto sum_at = [&](const CpuImage& image, const glm::dvec3& world) {
    const glm::dvec2 p = lighting::to_screen(view, world);
    const uint32_t x = uint32_t(p.x), y = uint32_t(p.y);
    return int(image.u8(x, y, 0)) + image.u8(x, y, 1) + image.u8(x, y, 2);
  };
  // Where the ray cast puts the shadow's centre, and a floor point as far the other way.
  const glm::dvec3 in_shadow{-60.0, 0.0, top}, in_light{60.0, 0.0, top};

  EXPECT_LT(sum_at(shadowed, in_shadow), sum_at(lit, in_shadow) - 100) << "no shadow where the dome's falls";
  EXPECT_EQ(sum_at(shadowed, in_light), sum_at(lit, in_light)) << "a shadow where the light is unobstructed";
  // The shadow's extent along y at its centre: the dome's radius either side (within 4 px of edge stepping).
  int inside = 0;
  for (double y = -40.0; y <= 40.0; y += 1.0) inside += sum_at(shadowed, {-60.0, y, top}) < sum_at(lit, {-60.0, y, top}) - 100;
  EXPECT_NEAR(inside, 2 * 24 + 1, 8) << "the shadow's width across the ray is not the dome's";

  // Soft: four rays; the penumbra holds values between lit and shadowed.
  casting.directional[0].shadow.softness = 12.0f;
  const CpuImage soft = draw(casting);
  const runtime::FrameError es = compare(soft, reference(cpu), "dome over tiles, soft shadow");
  EXPECT_LT(es.share_over_one, 0.002);
  int between = 0;
  for (double y = -40.0; y <= 40.0; y += 1.0) {
    const int s0 = sum_at(shadowed, {-60.0, y, top}), s1 = sum_at(soft, {-60.0, y, top}), l = sum_at(lit, {-60.0, y, top});
    between += s1 > s0 + 30 && s1 < l - 30;
  }
  EXPECT_GT(between, 4) << "a soft shadow has a penumbra";

  // The floor alone under a lamp: nothing is in the way of any ray, and no pixel may change (the floor
  // must not shadow itself).
  frame.objects = std::span(objects).first(25);
  lighting::LightSet open = lights;
  open.directional.clear();
  lighting::PointLight lamp;
  lamp.position = {2 * cell, -2 * cell, top + 80.0};
  lamp.falloff = lighting::Falloff::paper_squared;
  lamp.k = 1.0f;
  open.point.push_back(lamp);
  const CpuImage unshadowed_lamp = draw(open);
  open.point[0].shadow.enabled = true;
  const CpuImage shadowed_lamp = draw(open);
  size_t changed = 0;
  for (size_t i = 0; i < unshadowed_lamp.pixels.size(); ++i) changed += unshadowed_lamp.pixels[i] != shadowed_lamp.pixels[i];
  std::printf("  lamp over the open floor: %zu bytes change with shadows on\n", changed);
  EXPECT_LT(changed, unshadowed_lamp.pixels.size() / 200) << "the floor shadows itself";
}

// Translucent sprites stacked over one another: llvmpipe rounds each shaded colour to 8 bits before it
// blends, and each blend into the 8-bit target rounds again, so the error grows with the layers over a
// pixel. The bound docs/LIGHTING.md states: over an opaque pixel (within 0.5; the background is exact),
// e_0 = 0.5, and each layer of alpha a gives e = (1 - a) e_prev + 0.5 a + 0.6 (0.6: the blend's rounding
// and llvmpipe's fixed-point division by 255): 1.1 for one layer, approaching 0.5 + 0.6 / a for many.
TEST_F(ReferenceFrameTest, StackedTranslucentSpritesStayWithinTheBlendingBound) {
  lighting::LightSet lights;
  lights.ambient.colour = glm::vec3(0.3f);
  lighting::DirectionalLight sun;
  sun.toward = {1.0, -0.5, 1.0};
  sun.intensity = 0.8f;
  lights.directional.push_back(sun);
  lighting::PointLight lamp;
  lamp.position = {20.0, -30.0, 60.0};
  lamp.falloff = lighting::Falloff::paper_squared;
  lights.point.push_back(lamp);
  const glm::dvec3 toward_camera = lighting::view_direction(30.0);
  constexpr uint32_t w = 160, h = 128;
  for (const uint8_t alpha_code : {uint8_t(128), uint8_t(64)}) {
    const double a = alpha_code / 255.0;
    runtime::SpriteTexels glass = test::make_dome({.radius = 30.0, .albedo_code = {0.9, 0.5, 0.2}});
    for (runtime::FacingTexels& f : glass.facings)
      for (uint32_t y = 0; y < f.height; ++y)
        for (uint32_t x = 0; x < f.width; ++x)
          if (f.color.u8(x, y, 3) > 0) f.color.pixel(x, y)[3] = std::byte(alpha_code);
    runtime::SpritePages pages(device());
    const runtime::SpriteId id = pages.add("glass", glass);
    double bound = 0.5, worst = 0.0;
    for (uint32_t layers = 1; layers <= 4; ++layers) {
      bound = (1.0 - a) * bound + 0.5 * a + 0.6;
      std::vector<runtime::DrawObject> objects;
      std::vector<runtime::CpuObject> cpu_objects;
      for (uint32_t i = 0; i < layers; ++i) {  // one behind the other along the view ray, 3 px apart on screen
        const glm::dvec3 at = 12.0 * double(i) * toward_camera + glm::dvec3(3.0 * i, 0.0, 0.0);
        objects.push_back({id, at, 0.0, {}});
        cpu_objects.push_back({&glass, at});
      }
      runtime::FrameDesc frame;
      frame.view = {30.0, glm::dvec3(0.0), 1.0};
      frame.lights = &lights;
      frame.background = {20.0f / 255.0f, 40.0f / 255.0f, 60.0f / 255.0f};  // exact in 8 bits
      frame.objects = objects;
      runtime::CpuFrameDesc cpu;
      cpu.width = w, cpu.height = h;
      cpu.view = frame.view;
      cpu.lights = &lights;
      cpu.background = frame.background;
      cpu.objects = cpu_objects;
      runtime::Renderer renderer(device(), pages, {});
      gpu::OffscreenTarget target(device(), {.width = w, .height = h, .color_format = VK_FORMAT_R8G8B8A8_UNORM});
      target.render([&](VkCommandBuffer cmd, const gpu::FrameTarget& t) { renderer.record(cmd, t, frame); });
      const std::string name = std::to_string(layers) + " layers of alpha " + std::to_string(alpha_code) + "/255";
      const runtime::FrameError e = compare(target.read_color(), reference(cpu), name);
      std::printf("  bound %.3f\n", bound);
      EXPECT_GT(e.translucent_pixels, 2000u) << name;
      EXPECT_EQ(e.opaque_pixels, 0u) << name << ": every texel is translucent";
      EXPECT_LE(e.max_translucent, bound + 1e-3) << name;
      EXPECT_EQ(e.max_background, 0.0) << name;
      worst = std::max(worst, e.max_translucent);
    }
    // The layers add up: four are measurably worse than the 1.0 a single layer is held to.
    EXPECT_GT(worst, 1.0) << "alpha " << int(alpha_code) << ": stacking cost nothing, so the bound is not tested";
  }
}

// Negative control: the reference with one light moved must disagree with the renderer, or the
// comparison proves nothing.
TEST_F(ReferenceFrameTest, AMovedLightIsCaught) {
  runtime::SceneRuntime scene(device(), kMapFile);
  constexpr uint32_t w = 320, h = 240;
  const runtime::FrameDesc frame = scene.frame(0);
  const CpuImage image = render(scene, frame, w, h);
  runtime::CpuFrameDesc cpu = scene.cpu_frame(frame, w, h);
  lighting::LightSet moved = *frame.lights;
  ASSERT_FALSE(moved.point.empty());
  moved.point[0].position += glm::dvec3(40.0, -40.0, 0.0);  // 57 px across the ground
  cpu.lights = &moved;
  const runtime::FrameError e = compare(image, reference(cpu), "map, one point light moved (control)");
  EXPECT_GT(e.max_opaque, 1.0);
  EXPECT_GT(e.share_over_one, 0.001);
  EXPECT_EQ(e.max_background, 0.0);  // the background does not depend on the lights
}

// The comparison itself: the reference rounded to 8 bits is within half a unit of itself everywhere,
// and a pixel changed by 3 units is found and counted.
TEST_F(ReferenceFrameTest, ComparisonCountsAndLocates) {
  runtime::SceneRuntime scene(device(), kMapFile);
  constexpr uint32_t w = 160, h = 120;
  const runtime::FrameDesc frame = scene.frame(0);
  const runtime::ReferenceFrame ref = reference(scene.cpu_frame(frame, w, h));
  CpuImage image = CpuImage::make(w, h, 4, PixelType::u8);
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x)
      for (uint32_t c = 0; c < 3; ++c)
        image.pixel(x, y)[c] = std::byte(uint8_t(std::lround(ref.display[size_t(y) * w + x][int(c)])));
  runtime::FrameError e = runtime::compare_to_reference(image, ref);
  EXPECT_LE(e.max, 0.5);
  EXPECT_EQ(e.share_over_half, 0.0);
  EXPECT_EQ(e.opaque_pixels + e.translucent_pixels,
            size_t(std::count_if(ref.coverage.begin(), ref.coverage.end(),
                                 [](runtime::Coverage c) { return c != runtime::Coverage::background; })));
  const uint32_t x = 70, y = 60;
  ASSERT_EQ(ref.coverage[size_t(y) * w + x], runtime::Coverage::opaque) << "pick a covered pixel";
  const uint8_t v = image.u8(x, y, 1);
  image.pixel(x, y)[1] = std::byte(uint8_t(v > 128 ? v - 3 : v + 3));
  e = runtime::compare_to_reference(image, ref);
  EXPECT_GT(e.max_opaque, 2.5);
  EXPECT_EQ(e.worst_x, x);
  EXPECT_EQ(e.worst_y, y);
  EXPECT_DOUBLE_EQ(e.share_over_one, 1.0 / (w * h));
}

// relume-bench's benchmark scene (scene::benchmark_map, pure CPU): a ground tile in every cell, one in
// five cells with a second tile from the source's upper tiles, in the paper's draw order.
TEST(BenchmarkMap, GroundEverywhereAndASparseSecondLayer) {
  const scene::PaperMap source = scene::read_paper_map_yaml(kMapFile);
  const scene::PaperMap m = scene::benchmark_map(source, 10, 28);
  ASSERT_EQ(m.cells.size(), 28u);
  size_t second = 0;
  for (uint32_t r = 0; r < 28; ++r)
    for (uint32_t c = 0; c < 10; ++c) {
      const std::vector<uint32_t>& stack = m.cells[r][c];
      ASSERT_EQ(stack.size(), (2 * c + r) % 5 == 0 ? 2u : 1u) << c << ", " << r;
      EXPECT_EQ(stack[0], source.cells[r % source.height][c % source.width][0]);
      if (stack.size() < 2) continue;
      ++second;
      EXPECT_NE(stack[1], 0u) << "a wall or bridge, not the grass";
    }
  EXPECT_EQ(second, 56u);
  ASSERT_EQ(m.placed.size(), 280u + second);
  EXPECT_EQ(m.placed.front().row, 27u);  // far rows first
  EXPECT_EQ(m.placed.back().row, 0u);
  for (const scene::PlacedTile& t : m.placed)
    EXPECT_EQ(t.position, scene::paper_cell_position(t.column, t.row, t.level));
}

}  // namespace
}  // namespace relume
