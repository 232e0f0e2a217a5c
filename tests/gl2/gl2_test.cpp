// The GL2 path (bench/gl2) on llvmpipe through EGL surfaceless: the paper's renderer, every variant of
// its Tables 3.2 and 4.1-4.4, drawing the paper's map. The final variant is held against the
// double-precision reference frame, every variant against the final one, and the call counts against
// what each optimisation is meant to remove.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <span>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <glm/common.hpp>

#include "bench/gl2/gl2_renderer.h"
#include "engine/runtime/reference_frame.h"
#include "engine/runtime/scene_runtime.h"
#include "engine/scene/paper_map.h"
#include "engine/scene/scene.h"
#include "engine/scene/scene_lights.h"

namespace relume {
namespace {

const std::filesystem::path kMap = RELUME_SHARED_DIR "/seed-assets/maps/testMap.yaml";

enum class Clips {
  none,
  cells,           // scene::PaperSceneOptions::cell_clip_boxes: each tile's cell box + 4 px (cuts nothing visible)
  occluded_sides,  // the paper's culling: a flat tile with tiles in front at its level keeps only its top
};

// A flat tile at (column, row, level) whose front neighbours (the two in the row below, staggered,
// and the one two rows below) all reach its level: its sides are drawn over by them, so only its top
// face (plus 4 px, as the paper's boxes were grown) is kept.
bool sides_hidden(const scene::PaperMap& map, const scene::PlacedTile& t) {
  if (!map.tiles[t.sprite].ends_with("/flat") || t.row < 2) return false;
  const auto reaches = [&](int64_t column, uint32_t row) {
    return column >= 0 && column < int64_t(map.width) && map.cells[row][size_t(column)].size() > t.level;
  };
  const int64_t c = t.column, left = t.row % 2 ? c : c - 1;  // odd rows are shifted half a cell right
  return reaches(left, t.row - 1) && reaches(left + 1, t.row - 1) && reaches(c, t.row - 2);
}

// The paper's map with a light set, its sprites' texels and objects, on the CPU only.
struct PaperMap {
  scene::Scene scene;
  std::vector<std::unique_ptr<runtime::SpriteTexels>> texels;
  std::vector<const runtime::SpriteTexels*> sprites;
  std::vector<runtime::CpuObject> objects;
  lighting::LightSet lights;
  uint32_t clipped = 0;  // objects with a clip box

  PaperMap(uint32_t directional, uint32_t point, Clips clips) {
    const scene::PaperMap map = scene::read_paper_map_yaml(kMap);
    scene::PaperSceneOptions options;
    options.seed_assets = "..";  // as runtime::read_scene_file reads testMap.yaml
    options.directional_lights = directional;
    options.point_lights = point;
    options.cell_clip_boxes = clips == Clips::cells;
    scene = scene::scene_from_paper_map(map, options);
    std::map<std::string, const runtime::SpriteTexels*> by_name;
    for (const scene::SceneSprite& s : scene.sprites) {
      texels.push_back(std::make_unique<runtime::SpriteTexels>(runtime::load_sprite_texels(scene::sprite_folder(kMap, s))));
      sprites.push_back(texels.back().get());
      by_name[s.name] = texels.back().get();
    }
    for (size_t i = 0; i < scene.objects.size(); ++i) {
      const scene::SceneObject& o = scene.objects[i];
      runtime::CpuObject c{by_name.at(o.sprite), o.position, o.rotation_deg, std::nullopt};
      if (o.clip_box) c.clip = runtime::ClipBox{o.clip_box->min, o.clip_box->max};
      if (clips == Clips::occluded_sides && sides_hidden(map, map.placed.at(i))) {
        const double h = scene::kPaperCellWorld / 2.0 + 4.0, v = scene::kPaperTileHeightWorld / 2.0 + 4.0;
        c.clip = runtime::ClipBox{{-h, -h, scene::kPaperTileTopWorld - 4.0}, {h, h, v}};
      }
      clipped += c.clip.has_value();
      objects.push_back(c);
    }
    lights = scene::lights_at(scene, 0.0);
  }

  runtime::CpuFrameDesc frame(uint32_t width, uint32_t height) const {
    runtime::CpuFrameDesc f;
    f.width = width, f.height = height;
    f.view = {scene.view.angle_deg, {scene.view.center_x, scene.view.center_y, 0.0}, scene.view.zoom};
    f.lights = &lights;
    f.options = scene::lighting_options(scene);
    f.specular = scene::specular_enabled(scene);
    f.background = runtime::display_background(scene);
    f.objects = objects;
    return f;
  }
};

// One context for the whole binary; a failure to make it fails every test with its message.
gl2::Context& context() {
  static std::unique_ptr<gl2::Context> ctx;
  static std::string error;
  if (!ctx && error.empty()) {
    try {
      ctx = std::make_unique<gl2::Context>();
      std::printf("GL2 path on %s, OpenGL %s\n", ctx->renderer().c_str(), ctx->version().c_str());
    } catch (const gl2::Gl2Error& e) {
      error = e.what();
    }
  }
  if (!ctx) throw gl2::Gl2Error(error);
  return *ctx;
}

struct Drawn {
  CpuImage image;
  gl2::Gl2Stats stats;
  uint32_t dropped = 0;
};

Drawn draw(const PaperMap& map, gl2::Variant variant, uint32_t width, uint32_t height) {
  gl2::Renderer renderer(context(), map.sprites, variant, width, height);
  Drawn d;
  d.stats = renderer.render(map.frame(width, height));
  d.image = renderer.read_color();
  d.dropped = renderer.lights_dropped();
  return d;
}

struct ImageDiff {
  int max = 0;             // largest channel difference (8-bit units, rgb)
  uint64_t over_one = 0;   // pixels with some channel off by more than 1
  uint64_t differing = 0;  // pixels with any difference
};

ImageDiff diff(const CpuImage& a, const CpuImage& b) {
  ImageDiff d;
  for (uint32_t y = 0; y < a.height; ++y)
    for (uint32_t x = 0; x < a.width; ++x) {
      int m = 0;
      for (uint32_t c = 0; c < 3; ++c) m = std::max(m, std::abs(int(a.u8(x, y, c)) - int(b.u8(x, y, c))));
      d.max = std::max(d.max, m);
      d.over_one += m > 1;
      d.differing += m > 0;
    }
  return d;
}

constexpr uint32_t kWidth = 512, kHeight = 384;

TEST(Gl2, ContextIsDesktopGlOnSurfacelessEgl) {
  gl2::Context& c = context();
  EXPECT_FALSE(c.renderer().empty());
  // "4.5 (Compatibility Profile) Mesa 22.3.6" on llvmpipe; at least 2.1 anywhere.
  const std::string v = c.version();
  ASSERT_FALSE(v.empty());
  EXPECT_TRUE(v[0] >= '3' || v.rfind("2.1", 0) == 0) << v;
}

TEST(Gl2, VariantNamesAreThePapers) {
  std::vector<std::string> names;
  for (gl2::Variant v : gl2::kVariants) names.emplace_back(gl2::name(v));
  EXPECT_EQ(names, (std::vector<std::string>{"initial", "cpu-speed", "uniforms", "glstate", "tex-packing",
                                             "vbo-packing", "fshader-if", "bbox-attrib", "cull-pixels",
                                             "less-lights"}));
  EXPECT_EQ(gl2::light_limits(gl2::Variant::cull_pixels).directional, 4u);
  EXPECT_EQ(gl2::light_limits(gl2::Variant::cull_pixels).point, 8u);
  EXPECT_EQ(gl2::light_limits(gl2::Variant::less_lights).directional, 2u);
  EXPECT_EQ(gl2::light_limits(gl2::Variant::less_lights).point, 6u);
}

// The image against the reference two ways. The reference keeps each pixel's nearest texel (depth);
// the paper's renderer keeps the last one drawn (painter's order, no depth buffer), so the two can
// differ only where objects overlap. Painter's order is made of the reference itself: every object
// rendered alone; the last one covering a pixel is what painter's order shows there.
struct ReferenceCheck {
  runtime::FrameError depth;  // against the whole-frame (depth) reference
  double painter_opaque = 0.0, painter_translucent = 0.0, painter_background = 0.0;
  uint64_t blended_over_objects = 0;  // translucent over another object: not in the painter's check
  uint64_t overlapped = 0;            // pixels two or more objects cover
  uint64_t over_one_not_overlapped = 0;  // pixels off the depth reference by > 1 that one object covers
};

ReferenceCheck check_against_reference(const PaperMap& map, const CpuImage& image) {
  const runtime::CpuFrameDesc frame = map.frame(image.width, image.height);
  ReferenceCheck r;
  const runtime::ReferenceFrame depth = runtime::render_reference_frame(frame);
  r.depth = runtime::compare_to_reference(image, depth);
  const size_t n = size_t(image.width) * image.height;
  std::vector<uint32_t> covering(n, 0);
  std::vector<runtime::Coverage> top(n, runtime::Coverage::background);
  std::vector<glm::dvec3> painter(n, glm::round(glm::dvec3(frame.background) * 255.0));
  for (const runtime::CpuObject& object : map.objects) {
    runtime::CpuFrameDesc alone = frame;
    alone.objects = std::span(&object, 1);
    const runtime::ReferenceFrame one = runtime::render_reference_frame(alone);
    for (size_t i = 0; i < n; ++i)
      if (one.coverage[i] != runtime::Coverage::background)
        ++covering[i], top[i] = one.coverage[i], painter[i] = one.display[i];
  }
  for (uint32_t y = 0; y < image.height; ++y)
    for (uint32_t x = 0; x < image.width; ++x) {
      const size_t i = size_t(y) * image.width + x;
      double worst = 0.0, worst_depth = 0.0;
      for (uint32_t c = 0; c < 3; ++c) {
        worst = std::max(worst, std::abs(image.u8(x, y, c) - painter[i][int(c)]));
        worst_depth = std::max(worst_depth, std::abs(image.u8(x, y, c) - depth.display[i][int(c)]));
      }
      r.overlapped += covering[i] > 1;
      r.over_one_not_overlapped += covering[i] <= 1 && worst_depth > 1.0;
      if (top[i] == runtime::Coverage::background) r.painter_background = std::max(r.painter_background, worst);
      if (top[i] == runtime::Coverage::opaque) r.painter_opaque = std::max(r.painter_opaque, worst);
      if (top[i] == runtime::Coverage::translucent) {
        if (covering[i] > 1)
          ++r.blended_over_objects;
        else
          r.painter_translucent = std::max(r.painter_translucent, worst);
      }
    }
  return r;
}

void print(const char* what, const ReferenceCheck& r) {
  const runtime::FrameError& e = r.depth;
  std::printf("%s vs painter's order of the reference: opaque %.3f, translucent %.3f, background %.3f "
              "(%llu translucent px over other objects not checked)\n",
              what, r.painter_opaque, r.painter_translucent, r.painter_background,
              (unsigned long long)r.blended_over_objects);
  std::printf("%s vs the depth reference: opaque %.3f (%llu px), translucent %.3f (%llu px), background %.3f, "
              "over 1: %.3f%%, over 0.5: %.3f%% of all px, worst at (%u, %u); %llu px overlapped, %llu px "
              "off by > 1 where one object covers\n",
              what, e.max_opaque, (unsigned long long)e.opaque_pixels, e.max_translucent,
              (unsigned long long)e.translucent_pixels, e.max_background, 100.0 * e.share_over_one,
              100.0 * e.share_over_half, e.worst_x, e.worst_y, (unsigned long long)r.overlapped,
              (unsigned long long)r.over_one_not_overlapped);
}

// Where painter's order shows one object's texel, the GL2 path lights it as the reference does; it
// differs from the depth reference only at pixels two objects cover (painter's order against depth).
void expect_reference(const ReferenceCheck& r, double max_depth_share_over_one) {
  EXPECT_LE(r.painter_opaque, 0.6);
  EXPECT_LE(r.painter_translucent, 1.0);
  EXPECT_EQ(r.painter_background, 0.0);
  EXPECT_EQ(r.over_one_not_overlapped, 0u);
  EXPECT_EQ(r.depth.max_background, 0.0);
  EXPECT_LE(r.depth.share_over_one, max_depth_share_over_one);
}

// The paper's final renderer (2 + 6 lights, its clip boxes) against the double-precision reference.
TEST(Gl2, FinalVariantMatchesTheReferenceFrame) {
  const PaperMap map(2, 6, Clips::occluded_sides);
  ASSERT_GT(map.clipped, 10u);
  const Drawn d = draw(map, gl2::Variant::less_lights, kWidth, kHeight);
  EXPECT_EQ(d.dropped, 0u);
  const ReferenceCheck r = check_against_reference(map, d.image);
  print("less-lights", r);
  EXPECT_GT(r.depth.opaque_pixels, uint64_t(kWidth) * kHeight / 2);  // the map fills most of the frame
  expect_reference(r, 0.02);
}

// The check can fail: the same image against the reference of a frame whose lights moved.
TEST(Gl2, ReferenceComparisonCatchesMovedLights) {
  PaperMap map(2, 6, Clips::occluded_sides);
  const Drawn d = draw(map, gl2::Variant::less_lights, kWidth, kHeight);
  map.lights = scene::lights_at(map.scene, 1.0);
  const ReferenceCheck r = check_against_reference(map, d.image);
  EXPECT_GT(r.painter_opaque, 2.0);
  EXPECT_GT(r.over_one_not_overlapped, 1000u);
}

// 4 + 8 lights: every variant before less-lights holds them all, less-lights draws the first 2 + 6.
TEST(Gl2, LightsBeyondTheVariantsLimitsAreDropped) {
  const PaperMap map(4, 8, Clips::occluded_sides);
  const Drawn all = draw(map, gl2::Variant::cull_pixels, kWidth, kHeight);
  const Drawn fewer = draw(map, gl2::Variant::less_lights, kWidth, kHeight);
  EXPECT_EQ(all.dropped, 0u);
  EXPECT_EQ(fewer.dropped, 4u);
  const ReferenceCheck r = check_against_reference(map, all.image);
  print("cull-pixels, 4 + 8 lights", r);
  expect_reference(r, 0.02);
  EXPECT_GT(check_against_reference(map, fewer.image).painter_opaque, 2.0);
}

// Every variant draws the final variant's image where the frame lies within its light limits (2 + 6).
// Without clip boxes, and with the cell boxes (which cut nothing drawn), every variant draws the very
// same texels, so the images agree to float rounding.
TEST(Gl2, EveryVariantDrawsTheFinalImage) {
  for (Clips clips : {Clips::none, Clips::cells}) {
    const PaperMap map(2, 6, clips);
    const Drawn final_image = draw(map, gl2::Variant::less_lights, kWidth, kHeight);
    for (gl2::Variant v : gl2::kVariants) {
      const Drawn d = draw(map, v, kWidth, kHeight);
      const ImageDiff e = diff(d.image, final_image.image);
      std::printf("%-12s vs less-lights, %s: max %d, %llu px differ\n", std::string(gl2::name(v)).c_str(),
                  clips == Clips::none ? "no clip boxes" : "cell clip boxes", e.max, (unsigned long long)e.differing);
      EXPECT_LE(e.max, 1) << gl2::name(v);
      EXPECT_EQ(d.stats.draws, final_image.stats.draws) << gl2::name(v);
      EXPECT_EQ(d.stats.pixels_rasterized, final_image.stats.pixels_rasterized) << gl2::name(v);
    }
  }
}

// With the paper's culling (hidden tile sides clipped away), variants before cull-pixels ignore the
// boxes: they draw those sides and painter's order covers them again, except where the tiles in
// front leave a gap (their 0.37 px overlap, edge texels). From cull-pixels on the images agree to rounding.
TEST(Gl2, EveryVariantDrawsTheFinalImageWithTheClipBoxes) {
  const PaperMap map(2, 6, Clips::occluded_sides);
  const Drawn final_image = draw(map, gl2::Variant::less_lights, kWidth, kHeight);
  const uint64_t pixels = uint64_t(kWidth) * kHeight;
  for (gl2::Variant v : gl2::kVariants) {
    const Drawn d = draw(map, v, kWidth, kHeight);
    const ImageDiff e = diff(d.image, final_image.image);
    std::printf("%-12s vs less-lights, the paper's clip boxes: max %d, %llu px differ (%llu by more than 1), "
                "%llu px rasterized\n",
                std::string(gl2::name(v)).c_str(), e.max, (unsigned long long)e.differing,
                (unsigned long long)e.over_one, (unsigned long long)d.stats.pixels_rasterized);
    if (v >= gl2::Variant::cull_pixels) {
      EXPECT_LE(e.max, 1) << gl2::name(v);
    } else {
      EXPECT_LE(double(e.over_one), 0.01 * double(pixels)) << gl2::name(v);
      EXPECT_GT(d.stats.pixels_rasterized, final_image.stats.pixels_rasterized) << gl2::name(v);
    }
  }
}

TEST(Gl2, CallCountsFollowTheOptimisations) {
  const PaperMap map(4, 8, Clips::occluded_sides);
  std::map<gl2::Variant, gl2::Gl2Stats> s;
  for (gl2::Variant v : gl2::kVariants) s[v] = draw(map, v, kWidth, kHeight).stats;
  const gl2::Gl2Stats& initial = s[gl2::Variant::initial];
  ASSERT_GT(initial.draws, 20u);
  // The first renderer: 3 textures, 2 buffers and every uniform for every draw.
  EXPECT_EQ(initial.texture_binds, 3 * initial.draws);
  EXPECT_EQ(initial.buffer_binds, 2 * initial.draws);
  EXPECT_EQ(initial.uniform_calls % initial.draws, 0u);
  EXPECT_GE(initial.uniform_calls / initial.draws, 14u);
  EXPECT_EQ(s[gl2::Variant::cpu_speed].uniform_calls, initial.uniform_calls);
  // Uniform caching: only what changes between draws (the object's origin and position, mostly).
  const gl2::Gl2Stats& uniforms = s[gl2::Variant::uniforms];
  EXPECT_LT(uniforms.uniform_calls, initial.uniform_calls / 3);
  EXPECT_LT(uniforms.uniform_bytes, initial.uniform_bytes / 5);
  // Sprite pages: textures bound when the page changes (the map's tiles fit one or two pages).
  const gl2::Gl2Stats& tex = s[gl2::Variant::tex_packing];
  EXPECT_LE(tex.texture_binds, 3 * 4u);
  EXPECT_EQ(tex.buffer_binds, 2 * tex.draws);
  const gl2::Gl2Stats& vbo = s[gl2::Variant::vbo_packing];
  EXPECT_LE(vbo.buffer_binds, 2 * 4u);
  // The box in vertex attributes: two uniforms fewer on the first draw.
  EXPECT_LT(s[gl2::Variant::bbox_attrib].uniform_calls, s[gl2::Variant::fshader_if].uniform_calls);
  // Clip boxes: fewer pixels rasterized.
  EXPECT_LT(s[gl2::Variant::cull_pixels].pixels_rasterized, initial.pixels_rasterized);
  for (gl2::Variant v : gl2::kVariants) {
    EXPECT_EQ(s[v].draws, v >= gl2::Variant::cull_pixels ? s[gl2::Variant::cull_pixels].draws : initial.draws)
        << gl2::name(v);
    EXPECT_GE(s[v].cpu_ms, 0.0);
  }
}

TEST(Gl2, BadFramesAreRefused) {
  const PaperMap map(2, 6, Clips::occluded_sides);
  gl2::Renderer renderer(context(), map.sprites, gl2::Variant::less_lights, 64, 48);
  runtime::CpuFrameDesc f = map.frame(64, 48);
  runtime::SpriteTexels stranger;
  const runtime::CpuObject unknown[1] = {{&stranger, {0.0, 0.0, 0.0}, 0.0, std::nullopt}};
  f.objects = unknown;
  EXPECT_THROW(renderer.render(f), std::invalid_argument);
  f = map.frame(64, 48);
  f.options.mode = lighting::Mode::extended;
  EXPECT_THROW(renderer.render(f), std::invalid_argument);
  EXPECT_THROW(renderer.render(map.frame(65, 48)), std::invalid_argument);
  renderer.render(map.frame(64, 48));  // still usable
}

// The paper's benchmark resolution: frame times printed (never asserted: speed is measured in bench/).
TEST(Gl2, PaperBenchmarkAt1024x768) {
  for (auto [d, p] : {std::pair{4u, 8u}, std::pair{2u, 6u}}) {
    const PaperMap map(d, p, Clips::occluded_sides);
    for (gl2::Variant v : gl2::kVariants) {
      gl2::Renderer renderer(context(), map.sprites, v, 1024, 768);
      const runtime::CpuFrameDesc frame = map.frame(1024, 768);
      renderer.render(frame);  // warm-up: llvmpipe compiles the shaders on first use
      double best = 1e300, cpu = 0.0;
      gl2::Gl2Stats stats;
      for (int i = 0; i < 5; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        stats = renderer.render(frame);
        best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        cpu = stats.cpu_ms;
      }
      std::printf("1024x768 %u+%u lights %-12s %7.2f ms/frame (cpu %.3f ms), %u draws, %u tex binds, %u buf binds, "
                  "%u uniform calls (%llu B), %llu px\n",
                  d, p, std::string(gl2::name(v)).c_str(), best, cpu, stats.draws, stats.texture_binds,
                  stats.buffer_binds, stats.uniform_calls, (unsigned long long)stats.uniform_bytes,
                  (unsigned long long)stats.pixels_rasterized);
      EXPECT_GT(stats.draws, 0u);
    }
  }
}

}  // namespace
}  // namespace relume
