// The runtime on lavapipe, validation on (any message fails): the Vulkan image against the CPU
// reference (engine/lighting/reference.h) evaluated in double precision on the very texels the pages
// hold, occlusion from reconstructed depth, sprite pages, both object-data paths.
#include <algorithm>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include <sys/stat.h>

#include <gtest/gtest.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

#include "engine/core/limits.h"
#include "engine/gpu/context.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/target.h"
#include "engine/runtime/facing_coverage.h"
#include "engine/runtime/renderer.h"
#include "engine/runtime/scene_runtime.h"
#include "engine/runtime/sprite_pages.h"
#include "engine/runtime/sprite_source.h"
#include "engine/scene/scene_lights.h"
#include "relume/runtime.h"
#include "tests/gpu_fixture.h"
#include "tests/runtime/synthetic_sprites.h"
#include "tests/sanitize/slowdown.h"

namespace relume {
namespace {

using lighting::Falloff;
using runtime::DrawObject;
using runtime::FrameDesc;
using runtime::ObjectPath;

const std::filesystem::path kShared = RELUME_SHARED_DIR;

struct Comparison {
  double max_error = 0.0;              // 8-bit units, pixels a sprite covers with alpha 255
  double max_error_translucent = 0.0;  // pixels blended by the forward pass
  double max_error_background = 0.0;
  double share_over_half = 0.0;  // of the covered pixels' channels
  size_t covered = 0;
  uint32_t worst_x = 0, worst_y = 0;  // where the opaque maximum is, for the failure message
  double worst_gpu = 0.0, worst_expected = 0.0;
};

class RuntimeTest : public test::GpuTest {
 protected:
  static constexpr uint32_t kWidth = 160, kHeight = 128;

  // The frame in an 8-bit target (what is compared), and the same frame in a float32 target, where a NaN
  // or an infinity would show instead of being written as some code: every frame these tests draw is
  // scanned for them.
  CpuImage render(const runtime::SpritePages& pages, FrameDesc frame, ObjectPath path = ObjectPath::push_constants,
                  uint32_t w = kWidth, uint32_t h = kHeight, runtime::FrameStats* stats = nullptr) {
    runtime::FrameStats s;
    CpuImage image;
    for (VkFormat format : {VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_R8G8B8A8_UNORM}) {
      runtime::Renderer renderer(device(), pages, {.color_format = format, .object_path = path});
      gpu::OffscreenTarget target(device(), {.width = w, .height = h, .color_format = format});
      target.render([&](VkCommandBuffer cmd, const gpu::FrameTarget& t) { s = renderer.record(cmd, t, frame); });
      image = target.read_color();
      if (format == VK_FORMAT_R32G32B32A32_SFLOAT) expect_finite(image);
    }
    if (stats) *stats = s;
    return image;
  }

  static void expect_finite(const CpuImage& image) {
    size_t bad = 0;
    uint32_t first_x = 0, first_y = 0;
    for (uint32_t y = 0; y < image.height; ++y)
      for (uint32_t x = 0; x < image.width; ++x)
        for (uint32_t c = 0; c < 4; ++c) {
          float v;
          std::memcpy(&v, image.pixel(x, y) + c * sizeof v, sizeof v);
          if (std::isfinite(v)) continue;
          if (bad++ == 0) first_x = x, first_y = y;
        }
    EXPECT_EQ(bad, 0u) << "NaN or infinity in the frame, first at (" << first_x << ", " << first_y << ")";
  }

  // Expected display value (0..255) of every pixel of a one-object frame, straight from the texels.
  // covered: 0 background, 1 opaque texel, 2 translucent texel.
  // origin: where the sprite's origin lands on screen; by default where runtime::placed_origin puts it.
  static std::vector<glm::dvec3> reference(const runtime::SpriteTexels& sprite, const DrawObject& object,
                                           const FrameDesc& frame, uint32_t w, uint32_t h, std::vector<int>* covered,
                                           std::optional<glm::dvec2> origin = {}) {
    lighting::Options options = frame.options;
    options.view_angle_deg = frame.view.angle_deg;
    const lighting::View lv{frame.view.angle_deg, frame.view.centre, frame.view.zoom, int(w), int(h)};
    const glm::dvec2 o = origin.value_or(
        runtime::placed_origin(lv, frame.view.placement, sprite.origin_x, sprite.origin_y, object.position));
    const runtime::FacingTexels& f = sprite.facings[0];
    const glm::dvec3 background = glm::round(glm::dvec3(frame.background) * 255.0);
    std::vector<glm::dvec3> out(size_t(w) * h, background);
    covered->assign(out.size(), 0);
    for (uint32_t py = 0; py < h; ++py)
      for (uint32_t px = 0; px < w; ++px) {
        double ix = sprite.origin_x + (px + 0.5 - o.x) / frame.view.zoom;
        double iy = sprite.origin_y + (py + 0.5 - o.y) / frame.view.zoom;
        int64_t c = int64_t(std::floor(ix)) - f.x, r = int64_t(std::floor(iy)) - f.y;
        if (c < 0 || r < 0 || c >= f.width || r >= f.height) continue;
        runtime::DecodedTexel t = runtime::decode_texel(sprite, f, uint32_t(c), uint32_t(r));
        if (!t.covered) continue;
        if (object.clip) {
          glm::dvec3 rel = t.offset;
          if (glm::any(glm::lessThan(rel, object.clip->min)) || glm::any(glm::greaterThan(rel, object.clip->max)))
            continue;
        }
        lighting::Surface s;
        s.albedo = t.albedo_code;
        if (options.mode == lighting::Mode::extended)
          for (int i = 0; i < 3; ++i) s.albedo[i] = lighting::srgb_decode(t.albedo_code[i]);
        s.normal = t.normal;
        s.position = object.position + t.offset;
        s.gloss = frame.specular ? t.gloss : 0.0;
        s.metallic = t.metallic;
        glm::dvec3 d = lighting::shade(s, *frame.lights, options).display;
        out[size_t(py) * w + px] = t.alpha >= gpu::kOpaqueAlpha ? d : t.alpha * d + (1.0 - t.alpha) * background;
        (*covered)[size_t(py) * w + px] = t.alpha >= gpu::kOpaqueAlpha ? 1 : 2;
      }
    return out;
  }

  static Comparison compare(const CpuImage& image, const std::vector<glm::dvec3>& expected,
                            const std::vector<int>& covered, const std::string& name) {
    Comparison c;
    size_t over = 0;
    for (uint32_t y = 0; y < image.height; ++y)
      for (uint32_t x = 0; x < image.width; ++x) {
        size_t i = size_t(y) * image.width + x;
        c.covered += covered[i] != 0;
        for (int ch = 0; ch < 3; ++ch) {
          double e = std::abs(double(image.u8(x, y, uint32_t(ch))) - expected[i][ch]);
          double& worst = covered[i] == 1   ? c.max_error
                          : covered[i] == 2 ? c.max_error_translucent
                                            : c.max_error_background;
          if (covered[i] == 1 && e > c.max_error)
            c.worst_x = x, c.worst_y = y, c.worst_gpu = image.u8(x, y, uint32_t(ch)),
            c.worst_expected = expected[i][ch];
          worst = std::max(worst, e);
          if (covered[i] && e > 0.5) ++over;
        }
      }
    c.share_over_half = double(over) / (3.0 * double(std::max<size_t>(c.covered, 1)));
    if (c.max_error > 1.0 || c.max_error_translucent > 1.5 || c.max_error_background > 0.0) {
      // Filament-style evidence: actual, expected and |difference| x 32 beside the test.
      CpuImage want = CpuImage::make(image.width, image.height, 4, PixelType::u8), diff = want;
      for (uint32_t y = 0; y < image.height; ++y)
        for (uint32_t x = 0; x < image.width; ++x)
          for (uint32_t ch = 0; ch < 4; ++ch) {
            double e = ch == 3 ? 255.0 : expected[size_t(y) * image.width + x][ch];
            want.pixel(x, y)[ch] = std::byte(uint8_t(std::clamp(std::lround(e), 0l, 255l)));
            double d = ch == 3 ? 255.0 : std::abs(image.u8(x, y, ch) - e) * 32.0;
            diff.pixel(x, y)[ch] = std::byte(uint8_t(std::clamp(std::lround(d), 0l, 255l)));
          }
      std::string stem = name;
      for (char& ch : stem)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      write_image_file(stem + "-actual.png", image);
      write_image_file(stem + "-expected.png", want);
      write_image_file(stem + "-diff.png", diff);
      std::printf("  wrote %s-{actual,expected,diff}.png\n", stem.c_str());
    }
    std::printf(
        "%-40s max error %.3f opaque, %.3f translucent, %.3f background (8-bit units); %.3f%% of covered "
        "channels off by > 0.5; %zu px covered\n",
        name.c_str(), c.max_error, c.max_error_translucent, c.max_error_background, 100.0 * c.share_over_half,
        c.covered);
    return c;
  }

  // One sprite at `position`, the view centred on it unless `centre` says otherwise; both object paths.
  Comparison expect_matches_reference(const runtime::SpriteTexels& sprite, const lighting::LightSet& lights,
                                      lighting::Options options, const std::string& name,
                                      glm::dvec3 position = glm::dvec3(0.0), std::optional<runtime::ClipBox> clip = {},
                                      double zoom = 1.0) {
    runtime::SpritePages pages(device());
    runtime::SpriteId id = pages.add(name, sprite);
    DrawObject object{id, position, 0.0, clip};
    FrameDesc frame;
    frame.view = {sprite.view_angle_deg, position, zoom};
    frame.lights = &lights;
    frame.options = options;
    frame.background = {20.0f / 255.0f, 40.0f / 255.0f, 60.0f / 255.0f};
    frame.objects = {&object, 1};
    std::vector<int> covered;
    std::vector<glm::dvec3> expected = reference(sprite, object, frame, kWidth, kHeight, &covered);
    Comparison result;
    for (ObjectPath path : {ObjectPath::push_constants, ObjectPath::instance_buffer}) {
      CpuImage image = render(pages, frame, path);
      result =
          compare(image, expected, covered, name + (path == ObjectPath::push_constants ? " (push)" : " (instance)"));
      EXPECT_LE(result.max_error, 1.0) << name << " at pixel (" << result.worst_x << ", " << result.worst_y << "): GPU "
                                       << result.worst_gpu << ", reference " << result.worst_expected;
      // Blending runs in the fixed-function unit, which on llvmpipe rounds the shaded colour to 8 bits
      // before it blends (as GL does on an 8-bit target): half a unit more than a shader output.
      EXPECT_LE(result.max_error_translucent, 1.5) << name;
      EXPECT_EQ(result.max_error_background, 0.0) << name;
      EXPECT_GT(result.covered, 1000u) << name << ": the sprite must cover part of the frame";
    }
    return result;
  }
};

lighting::PointLight point(glm::dvec3 p, Falloff f, float k, float range = 0.0f, glm::vec3 colour = glm::vec3(1.0f)) {
  lighting::PointLight l;
  l.position = p;
  l.falloff = f;
  l.k = k;
  l.range = range;
  l.colour = colour;
  return l;
}

lighting::LightSet ambient_only(float a) {
  lighting::LightSet s;
  s.ambient.colour = glm::vec3(a);
  return s;
}

TEST_F(RuntimeTest, AmbientOnlyMatchesReference) {
  expect_matches_reference(test::make_dome({}), ambient_only(0.7f), {}, "paper ambient");
}

TEST_F(RuntimeTest, DirectionalLightsMatchReference) {
  lighting::LightSet lights = ambient_only(0.1f);
  lights.directional.push_back({{1.0, -0.5, 1.0}, {1.0f, 0.9f, 0.8f}, 0.8f});
  lights.directional.push_back({{-1.0, -1.0, 0.3}, {0.2f, 0.3f, 1.0f}, 0.6f});
  expect_matches_reference(test::make_dome({}), lights, {}, "paper directional");
}

TEST_F(RuntimeTest, PointLightPaperLinearMatchesReference) {
  lighting::LightSet lights = ambient_only(0.05f);
  lights.point.push_back(point({50.0, -40.0, 60.0}, Falloff::paper_linear, 0.01f));
  lights.point.push_back(point({-60.0, -10.0, 20.0}, Falloff::paper_linear, 0.02f, 0.0f, {1.0f, 0.4f, 0.2f}));
  expect_matches_reference(test::make_dome({}), lights, {}, "paper point, linear falloff");
}

TEST_F(RuntimeTest, PointLightPaperSquaredMatchesReference) {
  lighting::LightSet lights = ambient_only(0.05f);
  lights.point.push_back(point({30.0, -50.0, 45.0}, Falloff::paper_squared, 1.0f));
  lights.point.push_back(point({-20.0, 60.0, 80.0}, Falloff::paper_squared, 2.5f, 0.0f, {0.3f, 0.9f, 0.4f}));
  expect_matches_reference(test::make_dome({}), lights, {}, "paper point, squared falloff");
}

TEST_F(RuntimeTest, InverseSquareWithRangeMatchesReference) {
  lighting::LightSet lights = ambient_only(0.05f);
  // The window ends inside the dome, so the range edge crosses the sprite.
  lights.point.push_back(point({20.0, -30.0, 50.0}, Falloff::inverse_square, 0.0005f, 70.0f));
  lights.point.push_back(point({-45.0, -5.0, 10.0}, Falloff::inverse_square, 0.001f, 400.0f, {0.5f, 0.5f, 1.0f}));
  expect_matches_reference(test::make_dome({}), lights, {}, "inverse square with range");
}

TEST_F(RuntimeTest, SpotLightsMatchReference) {
  lighting::LightSet lights = ambient_only(0.05f);
  lighting::SpotLight soft;
  soft.light = point({0.0, -20.0, 120.0}, Falloff::inverse_square, 0.00005f, 400.0f);
  soft.direction = {0.0, 0.2, -1.0};
  soft.inner_deg = 8.0f;
  soft.outer_deg = 18.0f;
  lighting::SpotLight hard = soft;
  hard.light = point({-80.0, -80.0, 40.0}, Falloff::paper_linear, 0.01f, 0.0f, {1.0f, 0.5f, 0.2f});
  hard.direction = {1.0, 1.0, -0.4};
  hard.inner_deg = 12.0f;
  hard.outer_deg = 12.0f;  // inner >= outer: a hard edge
  lights.spot = {soft, hard};
  expect_matches_reference(test::make_dome({}), lights, {}, "spot lights");
}

lighting::LightSet mixed_lights() {
  lighting::LightSet lights = ambient_only(0.08f);
  lights.directional.push_back({{0.5, -1.0, 1.2}, {1.0f, 0.95f, 0.9f}, 1.5f});
  lights.point.push_back(point({40.0, -50.0, 40.0}, Falloff::inverse_square, 0.0004f, 300.0f, {1.0f, 0.6f, 0.3f}));
  lights.point.back().intensity = 3.0f;
  return lights;
}

TEST_F(RuntimeTest, ExtendedModeEachToneMapMatchesReference) {
  for (lighting::ToneMap op : {lighting::ToneMap::clamp, lighting::ToneMap::reinhard, lighting::ToneMap::aces_fitted}) {
    lighting::Options o;
    o.mode = lighting::Mode::extended;
    o.exposure = 1.3;
    o.tone_map = op;
    expect_matches_reference(test::make_dome({}), mixed_lights(), o, "extended, tone map " + std::to_string(int(op)));
  }
}

TEST_F(RuntimeTest, GlossyAndMetallicSpriteMatchesReference) {
  lighting::Options o;
  o.mode = lighting::Mode::extended;
  expect_matches_reference(test::make_dome({.gloss = 0.6}), mixed_lights(), o, "extended, gloss 0.6");
  expect_matches_reference(test::make_dome({.gloss = 0.35, .metallic = 0.8}), mixed_lights(), o,
                           "extended, gloss 0.35 metallic 0.8");
}

TEST_F(RuntimeTest, TranslucentEdgesAreShadedByTheForwardPass) {
  lighting::LightSet lights = mixed_lights();
  expect_matches_reference(test::make_dome({.edge_alpha = 0.5}), lights, {}, "translucent edge, paper");
  lighting::Options o;
  o.mode = lighting::Mode::extended;
  expect_matches_reference(test::make_dome({.edge_alpha = 0.25}), lights, o, "translucent edge, extended");
}

TEST_F(RuntimeTest, ScenesFarFromTheOriginLightTheSame) {
  // 10^6 px away: float32 would step 0.0625 px there; positions are made camera-relative in double.
  const glm::dvec3 far{1.0e6, -1.0e6, 0.0};
  lighting::LightSet lights = ambient_only(0.05f);
  lights.point.push_back(point(far + glm::dvec3(10.0, -30.0, 45.0), Falloff::inverse_square, 0.0005f, 150.0f));
  lights.point.push_back(point(far + glm::dvec3(-30.0, 10.0, 30.0), Falloff::paper_squared, 1.0f));
  expect_matches_reference(test::make_dome({}), lights, {}, "10^6 px from the origin", far);
}

// 10^7 and 10^9 px out: float32 steps 1 and 64 px there; only camera-relative double positions hold.
TEST_F(RuntimeTest, ScenesVeryFarFromTheOriginLightTheSame) {
  for (double distance : {1.0e7, 1.0e9}) {
    const glm::dvec3 far{distance, -distance / 3.0, 0.0};
    lighting::LightSet lights = ambient_only(0.05f);
    lights.point.push_back(point(far + glm::dvec3(10.0, -30.0, 45.0), Falloff::inverse_square, 0.0005f, 150.0f));
    lights.point.push_back(point(far + glm::dvec3(-30.0, 10.0, 30.0), Falloff::paper_squared, 1.0f));
    lights.spot.push_back({point(far + glm::dvec3(0.0, -20.0, 90.0), Falloff::paper_linear, 0.005f), {0.0, 0.1, -1.0},
                           10.0f, 25.0f});
    expect_matches_reference(test::make_dome({}), lights, {}, std::to_string(distance) + " px from the origin", far);
  }
}

// Cases where the model is at its edges, each with a defined answer the reference gives and the GPU must
// match: a point light exactly at a texel's own position (no direction: it adds nothing there, and
// normally around it); a light inside the sprite's box, behind every surface it faces; directional light
// grazing the top at 1e-9 rad; attenuation 0 (no falloff), tiny and huge (1e30: nothing; 1e-30 inverse
// square: clamped radiance); in both lighting models.
TEST_F(RuntimeTest, HardGeometricCasesMatchTheReference) {
  const runtime::SpriteTexels dome = test::make_dome({.radius = 36.0, .gloss = 0.4});
  const runtime::FacingTexels& f = dome.facings[0];
  const runtime::DecodedTexel top = runtime::decode_texel(dome, f, f.width / 2, f.height / 2 - 4);
  ASSERT_TRUE(top.covered);
  lighting::Options extended;
  extended.mode = lighting::Mode::extended;
  extended.tone_map = lighting::ToneMap::aces_fitted;
  for (const lighting::Options& options : {lighting::Options{}, extended}) {
    const std::string model = options.mode == lighting::Mode::paper ? "paper" : "extended";
    for (Falloff falloff : {Falloff::paper_linear, Falloff::paper_squared, Falloff::inverse_square}) {
      lighting::LightSet at_texel = ambient_only(0.05f);
      at_texel.point.push_back(point(top.offset, falloff, falloff == Falloff::inverse_square ? 0.001f : 0.05f));
      expect_matches_reference(dome, at_texel, options, model + ": a point light at a texel's own position");
    }
    lighting::LightSet inside = ambient_only(0.05f);
    inside.point.push_back(point({0.0, 0.0, 5.0}, Falloff::paper_linear, 0.0f));  // under the dome's surface
    inside.spot.push_back({point({3.0, -2.0, 8.0}, Falloff::paper_linear, 0.0f), {0.0, 0.0, 1.0}, 20.0f, 60.0f});
    const Comparison c = expect_matches_reference(dome, inside, options, model + ": lights inside, behind the surface");
    EXPECT_LE(c.max_error, 1.0);

    lighting::LightSet grazing = ambient_only(0.05f);
    grazing.directional.push_back({{1.0, 0.0, 1e-9}, {1.0f, 1.0f, 1.0f}, 1.0f});
    grazing.directional.push_back({{0.0, -1.0, -1e-9}, {0.5f, 0.5f, 1.0f}, 1.0f});
    expect_matches_reference(dome, grazing, options, model + ": grazing directional lights");

    lighting::LightSet attenuation = ambient_only(0.05f);
    attenuation.point.push_back(point({40.0, -40.0, 50.0}, Falloff::paper_linear, 0.0f, 0.0f, {0.3f, 0.2f, 0.1f}));
    attenuation.point.push_back(point({-40.0, 40.0, 50.0}, Falloff::paper_squared, 1e30f));
    attenuation.point.push_back(point({0.0, -60.0, 30.0}, Falloff::inverse_square, 1e-30f, 0.0f, {0.2f, 0.1f, 0.3f}));
    attenuation.point.push_back(point({60.0, 0.0, 40.0}, Falloff::paper_linear, 1e-30f, 0.0f, {0.1f, 0.1f, 0.1f}));
    expect_matches_reference(dome, attenuation, options, model + ": attenuation 0, tiny and huge");
  }
}

// Normals quantised to (almost) zero length: a normal layer whose codes all sit at the middle (16-bit
// 32768: 1.5e-5 per axis) lights as the reference says a normal of that length does (normals are used
// as decoded, not renormalised): next to nothing but the ambient.
TEST_F(RuntimeTest, NormalsOfAlmostZeroLengthLightAsTheReference) {
  runtime::SpriteTexels flat = test::make_dome({.radius = 30.0, .gloss = 0.5});
  for (runtime::FacingTexels& f : flat.facings)
    for (uint32_t y = 0; y < f.height; ++y)
      for (uint32_t x = 0; x < f.width; ++x) {
        uint16_t n[4];
        std::memcpy(n, f.normal.pixel(x, y), sizeof n);
        n[0] = n[1] = n[2] = 32768;
        std::memcpy(f.normal.pixel(x, y), n, sizeof n);
      }
  lighting::LightSet lights = mixed_lights();
  lighting::Options extended;
  extended.mode = lighting::Mode::extended;
  for (const lighting::Options& o : {lighting::Options{}, extended})
    expect_matches_reference(flat, lights, o, o.mode == lighting::Mode::paper ? "zero-length normals, paper"
                                                                              : "zero-length normals, extended");
}

// One texel: a sprite of a single opaque pixel, and one of a single translucent pixel, lit and placed
// like any other.
TEST_F(RuntimeTest, OnePixelSpritesMatchTheReference) {
  for (uint8_t alpha : {uint8_t(255), uint8_t(100)}) {
    runtime::SpriteTexels dot;
    dot.width = dot.height = 1;
    dot.origin_x = dot.origin_y = 0.5;
    dot.box_min = glm::dvec3(-0.5), dot.box_max = glm::dvec3(0.5);
    runtime::FacingTexels f;
    f.width = f.height = 1;
    f.color = CpuImage::make(1, 1, 4, PixelType::u8);
    f.normal = CpuImage::make(1, 1, 4, PixelType::u16);
    f.offset = CpuImage::make(1, 1, 4, PixelType::u16);
    const uint8_t rgba[4] = {200, 120, 40, alpha};
    for (int i = 0; i < 4; ++i) f.color.pixel(0, 0)[i] = std::byte(rgba[i]);
    const uint16_t normal[4] = {32768, 32768, 65535, 0}, offset[4] = {32768, 32768, 32768, 0};
    std::memcpy(f.normal.pixel(0, 0), normal, sizeof normal);
    std::memcpy(f.offset.pixel(0, 0), offset, sizeof offset);
    dot.facings.push_back(std::move(f));
    runtime::SpritePages pages(device());
    const runtime::SpriteId id = pages.add("dot", dot);
    lighting::LightSet lights = ambient_only(0.2f);
    lights.point.push_back(point({5.0, -5.0, 10.0}, Falloff::paper_squared, 1.0f));
    const DrawObject object{id, {2.0, -3.0, 1.0}, 0.0, {}};
    FrameDesc frame;
    frame.view = {30.0, glm::dvec3(0.0), 1.0};
    frame.lights = &lights;
    frame.background = {20.0f / 255.0f, 40.0f / 255.0f, 60.0f / 255.0f};
    frame.objects = {&object, 1};
    std::vector<int> covered;
    const std::vector<glm::dvec3> expected = reference(dot, object, frame, kWidth, kHeight, &covered);
    const Comparison c = compare(render(pages, frame), expected, covered, "one-pixel sprite, alpha " + std::to_string(alpha));
    EXPECT_EQ(c.covered, 1u);
    EXPECT_LE(c.max_error, 1.0);
    EXPECT_LE(c.max_error_translucent, 1.1);
    EXPECT_EQ(c.max_error_background, 0.0);
  }
}

TEST_F(RuntimeTest, ClipBoxDiscardsTexelsOutsideIt) {
  runtime::ClipBox clip{{-100.0, -100.0, -5.0}, {100.0, 100.0, 100.0}};  // the dome's top only
  Comparison c =
      expect_matches_reference(test::make_dome({}), ambient_only(0.9f), {}, "clip box", glm::dvec3(0.0), clip);
  // The unclipped dome covers 5,024 px (the other tests); z >= -5 keeps its upper part only.
  EXPECT_LT(c.covered, 4500u);
  EXPECT_GT(c.covered, 3000u);
}

TEST_F(RuntimeTest, SeedTileMatchesReference) {
  runtime::SpriteTexels tile = runtime::load_sprite_texels(kShared / "seed-assets/sprites/tiles/grass01/flat");
  lighting::LightSet lights = ambient_only(0.1f);
  lights.directional.push_back({{1.0, -1.0, 1.0}, {0.9f, 0.9f, 0.8f}, 1.0f});
  lights.point.push_back(point({30.0, -30.0, 40.0}, Falloff::paper_squared, 1.0f));
  expect_matches_reference(tile, lights, {}, "seed tile flat");
}

// Two walls whose depths cross: each pixel must show the wall nearer to the camera there, which
// painter's order cannot get right for both halves.
TEST_F(RuntimeTest, CrossingDepthsOccludeCorrectly) {
  runtime::SpriteTexels red = test::make_wall(100.0, 40.0, 20.0, {1.0, 0.0, 0.0});
  runtime::SpriteTexels blue = test::make_wall(100.0, 40.0, 70.0, {0.0, 0.0, 1.0});
  runtime::SpritePages pages(device());
  runtime::SpriteId r = pages.add("red", red), b = pages.add("blue", blue);
  const lighting::LightSet lights = ambient_only(1.0f);
  for (bool red_first : {true, false}) {
    DrawObject objects[2] = {{red_first ? r : b, {0, 0, 0}, 0.0, {}}, {red_first ? b : r, {0, 0, 0}, 0.0, {}}};
    FrameDesc frame;
    frame.view = {30.0, {0.0, 0.0, 20.0}, 1.0};
    frame.lights = &lights;
    frame.objects = objects;
    CpuImage image = render(pages, frame);
    // Expected: per pixel, the wall whose decoded position is nearer the camera.
    const glm::dvec3 v = lighting::view_direction(30.0);
    const lighting::View lv{30.0, frame.view.centre, 1.0, int(kWidth), int(kHeight)};
    size_t checked = 0, wrong = 0, red_wins = 0, blue_wins = 0;
    for (uint32_t py = 0; py < kHeight; ++py)
      for (uint32_t px = 0; px < kWidth; ++px) {
        double best_t = -1e300;
        int winner = -1;
        for (int k = 0; k < 2; ++k) {
          const runtime::SpriteTexels& s = k == 0 ? red : blue;
          glm::dvec2 o = lighting::to_screen(lv, glm::dvec3(0.0));
          int64_t c = int64_t(std::floor(s.origin_x + px + 0.5 - o.x)),
                  rr = int64_t(std::floor(s.origin_y + py + 0.5 - o.y));
          if (c < 0 || rr < 0 || c >= s.width || rr >= s.height) continue;
          runtime::DecodedTexel t = runtime::decode_texel(s, s.facings[0], uint32_t(c), uint32_t(rr));
          if (!t.covered) continue;
          double depth = glm::dot(t.offset, v);
          if (depth > best_t + 1e-3)
            best_t = depth, winner = k;
          else if (std::abs(depth - best_t) <= 1e-3)
            winner = -2;  // a tie: the crossing line itself
        }
        if (winner < 0) continue;
        ++checked;
        (winner == 0 ? red_wins : blue_wins)++;
        bool is_red = image.u8(px, py, 0) > 200 && image.u8(px, py, 2) < 50;
        bool is_blue = image.u8(px, py, 2) > 200 && image.u8(px, py, 0) < 50;
        if ((winner == 0 && !is_red) || (winner == 1 && !is_blue)) ++wrong;
      }
    std::printf("crossing walls (%s first): %zu px checked, red nearer on %zu, blue on %zu, %zu wrong\n",
                red_first ? "red" : "blue", checked, red_wins, blue_wins, wrong);
    EXPECT_GT(red_wins, 300u);  // both walls win somewhere: the depths really cross
    EXPECT_GT(blue_wins, 300u);
    EXPECT_EQ(wrong, 0u);
  }
}

TEST_F(RuntimeTest, ASpriteAtAnotherViewAngleIsAnError) {
  runtime::SpritePages pages(device());
  runtime::SpriteId id = pages.add("dome45", test::make_dome({.view_angle_deg = 45.0}));
  DrawObject object{id, {0, 0, 0}, 0.0, {}};
  const lighting::LightSet lights = ambient_only(1.0f);
  FrameDesc frame;
  frame.view = {30.0, {0, 0, 0}, 1.0};
  frame.lights = &lights;
  frame.objects = {&object, 1};
  try {
    render(pages, frame);
    FAIL() << "expected ViewAngleMismatch";
  } catch (const runtime::ViewAngleMismatch& e) {
    EXPECT_NE(std::string(e.what()).find("dome45: pre-rendered at a view angle of 45"), std::string::npos) << e.what();
  }
}

TEST_F(RuntimeTest, PagesPackFacingsWithoutOverlapAndKeepPadding) {
  runtime::SpritePages pages(device(), {.size = 512, .padding = 1});
  std::vector<runtime::SpriteId> ids;
  for (int i = 0; i < 40; ++i)
    ids.push_back(pages.add("dome" + std::to_string(i), test::make_dome({.radius = 20.0 + (i % 7) * 6.0})));
  EXPECT_GE(pages.page_count(), 2u);  // 40 domes do not fit one 512 px page: more pages opened
  std::map<uint32_t, std::vector<atlas::Rect>> rects;
  for (runtime::SpriteId id : ids)
    for (const runtime::PagedFacing& f : pages.sprite(id).facings) rects[f.page.index].push_back(f.rect);
  for (auto& [page, list] : rects) {
    for (size_t i = 0; i < list.size(); ++i) {
      const atlas::Rect& a = list[i];
      EXPECT_GE(a.x, 1u);
      EXPECT_GE(a.y, 1u);
      EXPECT_LE(a.x + a.w + 1, 512u);
      EXPECT_LE(a.y + a.h + 1, 512u);
      for (size_t j = i + 1; j < list.size(); ++j) {
        const atlas::Rect& b = list[j];
        bool apart = a.x + a.w + 2 <= b.x || b.x + b.w + 2 <= a.x || a.y + a.h + 2 <= b.y || b.y + b.h + 2 <= a.y;
        EXPECT_TRUE(apart) << "page " << page << " rects " << i << " and " << j << " overlap or share padding";
      }
    }
  }
  // The texels on the GPU are the sprite's, at its rect; padding stays transparent.
  const runtime::PagedFacing& f = pages.sprite(ids[3]).facings[0];
  CpuImage colour = pages.read_texture(f.page, 0);
  runtime::SpriteTexels dome = test::make_dome({.radius = 20.0 + 3 * 6.0});
  for (uint32_t y = 0; y < f.rect.h; ++y)
    for (uint32_t x = 0; x < f.rect.w; ++x)
      for (uint32_t c = 0; c < 4; ++c)
        ASSERT_EQ(colour.u8(f.rect.x + x, f.rect.y + y, c), dome.facings[0].color.u8(x, y, c));
  for (uint32_t x = f.rect.x - 1; x <= f.rect.x + f.rect.w; ++x) {
    EXPECT_EQ(colour.u8(x, f.rect.y - 1, 3), 0);
    EXPECT_EQ(colour.u8(x, f.rect.y + f.rect.h, 3), 0);
  }
}

TEST_F(RuntimeTest, UniformTilesFillAPage) {
  // The paper's flat tile covers its whole 128x96 image (nothing to trim). Without padding the page
  // reaches the arithmetic limit, 8 x 10 tiles = 93.75%; the default 1-texel ring (so a bilinear tap
  // never reads a neighbour) leaves room for 7 x 10 = 82.03%.
  runtime::SpriteTexels tile = runtime::load_sprite_texels(kShared / "seed-assets/sprites/tiles/grass01/flat");
  ASSERT_EQ(tile.facings[0].width, 128u);
  ASSERT_EQ(tile.facings[0].height, 96u);
  for (uint32_t padding : {0u, 1u}) {
    runtime::SpritePages pages(device(), {.size = 1024, .padding = padding});
    uint32_t added = 0;
    while (pages.page_count() <= 1) {
      pages.add("tile" + std::to_string(added), tile);
      ++added;
    }
    std::printf("128x96 tiles, padding %u: %u fit one 1024 page, occupancy %.4f\n", padding, added - 1,
                pages.occupancy(runtime::PageId{0}));
    EXPECT_GE(pages.occupancy(runtime::PageId{0}), padding == 0 ? 0.93 : 0.82);
  }
}

TEST_F(RuntimeTest, ObjectPathsAndPageBindsAgree) {
  runtime::SpritePages pages(device(), {.size = 256});
  std::vector<runtime::SpriteId> ids;
  for (int i = 0; i < 12; ++i) ids.push_back(pages.add("d" + std::to_string(i), test::make_dome({.radius = 30.0})));
  ASSERT_GE(pages.page_count(), 2u);
  std::vector<DrawObject> objects;
  for (int i = 0; i < 12; ++i) objects.push_back({ids[size_t(i)], {i * 20.0 - 120.0, i * 7.0 - 40.0, 0.0}, 0.0, {}});
  lighting::LightSet lights = mixed_lights();
  FrameDesc frame;
  frame.view = {30.0, {0, 0, 0}, 1.0};
  frame.lights = &lights;
  frame.objects = objects;
  runtime::FrameStats push_stats, instance_stats;
  CpuImage a = render(pages, frame, ObjectPath::push_constants, 256, 192, &push_stats);
  CpuImage b = render(pages, frame, ObjectPath::instance_buffer, 256, 192, &instance_stats);
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_EQ(push_stats.page_binds, pages.page_count());  // one bind per page, objects sorted by page
  EXPECT_EQ(push_stats.objects_drawn, 12u);
  EXPECT_LT(instance_stats.draws, push_stats.draws);  // instanced runs per page
}

// Removing sprites frees their pages for reuse: a page holding nothing loaded is cleared and packed
// anew, a page still holding a loaded sprite keeps it intact, and the page count stays at the peak.
TEST_F(RuntimeTest, RemovedSpritesFreeTheirPagesAndTheLimitHolds) {
  runtime::SpritePages pages(device(), {.size = 128});  // one 76 px dome a page
  const runtime::SpriteTexels dome = test::make_dome({.radius = 36.0});
  const runtime::SpriteId keep = pages.add("keep", dome);
  const CpuImage kept_page = pages.read_texture(runtime::PageId{0}, 0);
  for (int cycle = 0; cycle < 10; ++cycle) {
    const runtime::SpriteId a = pages.add("a", dome), b = pages.add("b", dome);
    EXPECT_EQ(pages.page_count(), 3u) << "cycle " << cycle;
    EXPECT_EQ(pages.live_page_count(), 3u);
    EXPECT_TRUE(pages.contains(a));
    pages.remove(a);
    pages.remove(b);
    EXPECT_FALSE(pages.contains(a));
    EXPECT_EQ(pages.live_page_count(), 1u);
    EXPECT_EQ(pages.sprite_count(), 1u);
  }
  EXPECT_EQ(pages.read_texture(runtime::PageId{0}, 0).pixels, kept_page.pixels) << "a live sprite's page is untouched";
  EXPECT_EQ(pages.sprite(keep).name, "keep");
  // An emptied page takes a smaller sprite: everything outside its rect is transparent again (no texel of
  // the sprites that were there is left for a bilinear tap or a padding ring to find).
  const runtime::SpriteId small = pages.add("small", test::make_dome({.radius = 30.0}));  // 64 px: not beside "keep"
  const runtime::PagedFacing& placed = pages.sprite(small).facings[0];
  ASSERT_EQ(placed.page.index, 1u);
  const CpuImage reused = pages.read_texture(placed.page, 0);
  size_t stale = 0;
  for (uint32_t y = 0; y < reused.height; ++y)
    for (uint32_t x = 0; x < reused.width; ++x) {
      const bool inside = x >= placed.rect.x && x < placed.rect.x + placed.rect.w && y >= placed.rect.y &&
                          y < placed.rect.y + placed.rect.h;
      if (!inside && reused.u8(x, y, 3) != 0) ++stale;
    }
  EXPECT_EQ(stale, 0u) << "texels of removed sprites are left on a reused page";
  pages.remove(small);

  set_current_limits(parse_limits("sprite_pages=3", {}, "test"));
  pages.add("c", dome);
  pages.add("d", dome);  // pages 2 and 3, reused
  std::string message;
  try {
    pages.add("e", dome);
  } catch (const Error& e) {
    message = e.what();
  }
  set_current_limits({});
  EXPECT_NE(message.find("its texels need sprite page 4, above the sprite_pages limit (3;"), std::string::npos) << message;
  EXPECT_EQ(pages.page_count(), 3u);
  EXPECT_EQ(pages.sprite_count(), 3u) << "a refused add leaves nothing behind";
  pages.add("f", test::make_dome({.radius = 10.0}));  // nothing leaked: room on the pages is as before
}

// Valid values that break naive arithmetic (issue 11): directions whose plain length overflows or
// underflows, intensities and an ambient past float's range, exposures huge and tiny. Each frame matches
// the double reference, and what should be bright is bright: no light vanishes, no NaN turns black.
TEST_F(RuntimeTest, HardLightValuesMatchTheReferenceAndStayBright) {
  const lighting::Surface up{.albedo = glm::dvec3(0.5), .normal = {0.0, 0.0, 1.0}};
  auto lit = [](const lighting::LightSet& lights, const lighting::Options& o, const lighting::Surface& s) {
    return lighting::shade(s, lights, o).display;
  };
  auto directional = [](glm::dvec3 toward) {
    lighting::LightSet set;
    lighting::DirectionalLight d;
    d.toward = toward;
    set.directional.push_back(d);
    return set;
  };
  const glm::dvec3 plain = lit(directional({1, 1, 1}), {}, up);
  ASSERT_GT(plain.r, 50.0);
  for (glm::dvec3 toward : {glm::dvec3(1e308, 1e308, 1e308), glm::dvec3(1e-308, 1e-308, 1e-308)}) {
    EXPECT_NEAR(lit(directional(toward), {}, up).r, plain.r, 1e-9) << toward.x;
    expect_matches_reference(test::make_dome({}), directional(toward), {}, "directional toward " + std::to_string(toward.x));
  }
  const glm::dvec3 side = lit(directional({1, 0, 0}), {}, {.albedo = glm::dvec3(0.5), .normal = {1.0, 0.0, 0.0}});
  EXPECT_NEAR(lit(directional({5e-324, 0, 0}), {}, {.albedo = glm::dvec3(0.5), .normal = {1.0, 0.0, 0.0}}).r, side.r,
              1e-9);
  expect_matches_reference(test::make_dome({}), directional({5e-324, 0, 0}), {}, "directional toward 5e-324");

  lighting::LightSet spot_set;
  lighting::SpotLight spot;
  spot.light = point({-60, 0, 60}, Falloff::paper_linear, 0.001f);
  spot.direction = {1e308, 0, -1e308};  // down at 45 degrees, toward the dome
  spot.outer_deg = 40;
  spot_set.spot.push_back(spot);
  lighting::LightSet spot_unit = spot_set;
  spot_unit.spot[0].direction = {1, 0, -1};
  const lighting::Surface facing{.albedo = glm::dvec3(0.5), .normal = glm::normalize(glm::dvec3(-1, 0, 1))};
  EXPECT_GT(lit(spot_set, {}, facing).r, 50.0);
  EXPECT_NEAR(lit(spot_set, {}, facing).r, lit(spot_unit, {}, facing).r, 1e-9);
  expect_matches_reference(test::make_dome({}), spot_set, {}, "spot axis 1e308");

  // Past float's range: a light of 3e38 (two of them sum to inf in float) and an ambient of 1e39 (inf as
  // a float). Both models stay white where lit, the extended one through every tone map.
  lighting::LightSet blinding = directional({0, 0, 1});
  blinding.directional[0].intensity = 3e38f;
  blinding.directional.push_back(blinding.directional[0]);
  blinding.ambient.colour = glm::vec3(float(1e39));
  for (lighting::ToneMap op : {lighting::ToneMap::clamp, lighting::ToneMap::reinhard, lighting::ToneMap::aces_fitted})
    for (lighting::Mode mode : {lighting::Mode::paper, lighting::Mode::extended}) {
      lighting::Options o;
      o.mode = mode;
      o.tone_map = op;
      EXPECT_NEAR(lit(blinding, o, up).r, 255.0, 0.5) << int(mode) << " " << int(op);
      expect_matches_reference(test::make_dome({.gloss = 0.6}), blinding, o,
                               "blinding, mode " + std::to_string(int(mode)) + " tone map " + std::to_string(int(op)));
    }
  // ACES returned NaN once exposure x intensity passed about 1.2e19; a tiny exposure is black.
  for (double exposure : {1e20, 1e38, 1e-30}) {
    lighting::Options o;
    o.mode = lighting::Mode::extended;
    o.exposure = exposure;
    EXPECT_NEAR(lit(directional({0, 0, 1}), o, up).r, exposure > 1.0 ? 255.0 : 0.0, 0.5) << exposure;
    expect_matches_reference(test::make_dome({}), directional({0, 0, 1}), o, "exposure " + std::to_string(exposure));
  }
}

// Issue 11's culling case on the GPU: sixteen weak paper-linear lights (k = 1) in a ring just past their
// influence radius from the dome; judged one by one every tile culled them all, 2.4 steps too dark.
TEST_F(RuntimeTest, ManyWeakLightsStayWithinTheCullingBound) {
  lighting::LightSet ring;
  const double r = lighting::influence_radius(point({}, Falloff::paper_linear, 1.0f), lighting::kDefaultThreshold);
  for (int i = 0; i < 16; ++i) {
    const double a = 2.0 * M_PI * (i + 0.5) / 16.0;
    // Top-down, so screen distance is ground distance: every tile around the dome is past each light's
    // own disc (the nearest tile corner is 36 + 16 px from the centre), yet the dome's sides face them.
    ring.point.push_back(point({(r + 60.0) * std::cos(a), (r + 60.0) * std::sin(a), 0.0}, Falloff::paper_linear, 1.0f));
  }
  ring.ambient.colour = glm::vec3(0.2f);
  const Comparison c = expect_matches_reference(test::make_dome({.radius = 36.0, .view_angle_deg = 90.0}), ring, {},
                                                "sixteen weak lights");
  EXPECT_LE(c.max_error, 1.0);
}

// The extreme view angles: a side view (0: the ground is edge-on, no screen point has a ground
// position) and top-down (90).
TEST_F(RuntimeTest, SideAndTopDownViewsMatchReference) {
  for (double angle : {0.0, 90.0}) {
    lighting::LightSet lights = mixed_lights();
    lighting::Options o;
    o.mode = lighting::Mode::extended;
    expect_matches_reference(test::make_dome({.view_angle_deg = angle, .gloss = 0.3}), lights, {},
                             "view angle " + std::to_string(int(angle)) + ", paper");
    expect_matches_reference(test::make_dome({.view_angle_deg = angle, .gloss = 0.3}), lights, o,
                             "view angle " + std::to_string(int(angle)) + ", extended", {10.0, -20.0, 5.0});
  }
}

TEST_F(RuntimeTest, ZoomedViewMatchesReference) {
  // Zoom 2: each texel covers 2x2 screen pixels (nearest texel, as the reference maps them).
  expect_matches_reference(test::make_dome({.radius = 28.0}), mixed_lights(), {}, "zoom 2", glm::dvec3(0.0), {}, 2.0);
  lighting::Options o;
  o.mode = lighting::Mode::extended;
  // Minified: a zoom whose texel boundaries never fall exactly on a pixel centre in this frame (with a
  // rational zoom like 0.75 some do, and nearest sampling may then take either texel).
  expect_matches_reference(test::make_dome({.radius = 50.0, .gloss = 0.5}), mixed_lights(), o, "zoom 0.7071",
                           glm::dvec3(0.0), {}, 0.7071);
}

// Placement, at zooms where texels double and drop and at a position whose projection is fractional:
// exact puts the image's origin at lighting::to_screen of the position, each pixel showing the texel
// under its centre; pixel moves the image's top-left corner to the nearest whole pixel. Each GPU image
// against a reference placed by hand (not through runtime::placed_origin); the two placements differ,
// so the test tells them apart.
TEST_F(RuntimeTest, PlacementExactIsTheProjectionAndPixelSnapsTheCorner) {
  const runtime::SpriteTexels dome = test::make_dome({.radius = 30.0, .edge_alpha = 0.5});
  runtime::SpritePages pages(device());
  const runtime::SpriteId id = pages.add("dome", dome);
  const lighting::LightSet lights = mixed_lights();
  const glm::dvec3 position{3.37, -1.21, 0.43};
  // Zooms of few digits, where pixel centres fall exactly on texel edges without the tie shift.
  for (double zoom : {0.7, 1.5}) {
    const std::string name = "zoom " + std::to_string(zoom);
    const DrawObject object{id, position, 0.0, {}};
    FrameDesc frame;
    frame.view = {dome.view_angle_deg, glm::dvec3(0.0), zoom};
    frame.lights = &lights;
    frame.background = {20.0f / 255.0f, 40.0f / 255.0f, 60.0f / 255.0f};
    frame.objects = {&object, 1};
    const lighting::View lv{dome.view_angle_deg, glm::dvec3(0.0), zoom, int(kWidth), int(kHeight)};
    // Both placements as CONVENTIONS.md states them, images 1/128 texel up and left (the tie shift).
    const glm::dvec2 shift(view::kTexelTieShift * zoom);
    const glm::dvec2 projected = lighting::to_screen(lv, position) - shift;
    const glm::dvec2 image_origin = zoom * glm::dvec2(dome.origin_x, dome.origin_y);
    const glm::dvec2 snapped = glm::round(projected + shift - image_origin) + image_origin - shift;
    ASSERT_GT(glm::length(snapped - projected), 0.2) << "the projection must be off the pixel grid";
    // No pixel centre within 2e-4 texel of a texel edge under either placement (with the shift): nearest
    // sampling is then unambiguous, and float32 on the GPU picks the texel double precision picks.
    for (const glm::dvec2& o : {projected, snapped})
      for (uint32_t p = 0; p < std::max(kWidth, kHeight); ++p)
        for (double at : {(p + 0.5 - o.x) / zoom, (p + 0.5 - o.y) / zoom})
          ASSERT_GT(std::abs(at - std::round(at)), 2e-4) << name << ": a texel edge at pixel " << p;

    std::vector<int> covered_exact, covered_pixel;
    const std::vector<glm::dvec3> exact = reference(dome, object, frame, kWidth, kHeight, &covered_exact, projected);
    const std::vector<glm::dvec3> pixel = reference(dome, object, frame, kWidth, kHeight, &covered_pixel, snapped);
    frame.view.placement = view::Placement::exact;
    const CpuImage exact_image = render(pages, frame);
    Comparison c = compare(exact_image, exact, covered_exact, "placement exact, " + name);
    EXPECT_LE(c.max_error, 1.0) << name;
    EXPECT_LE(c.max_error_translucent, 1.5) << name;
    EXPECT_EQ(c.max_error_background, 0.0) << name;
    EXPECT_GT(c.covered, 1000u) << name;
    frame.view.placement = view::Placement::pixel;
    const CpuImage pixel_image = render(pages, frame);
    c = compare(pixel_image, pixel, covered_pixel, "placement pixel, " + name);
    EXPECT_LE(c.max_error, 1.0) << name;
    EXPECT_LE(c.max_error_translucent, 1.5) << name;
    EXPECT_EQ(c.max_error_background, 0.0) << name;
    // What snapping costs against the exact placement: whole texels moved at the silhouette.
    double worst = 0.0;
    size_t moved = 0;
    for (uint32_t y = 0; y < kHeight; ++y)
      for (uint32_t x = 0; x < kWidth; ++x)
        for (uint32_t ch = 0; ch < 3; ++ch) {
          const double e = std::abs(pixel_image.u8(x, y, ch) - exact[size_t(y) * kWidth + x][ch]);
          worst = std::max(worst, e);
          moved += e > 1.0;
        }
    std::printf("placement pixel against exact, %s: max %.1f units, %zu channels off by > 1\n", name.c_str(), worst,
                moved);
    EXPECT_GT(worst, 20.0) << name << ": snapping moved nothing, so this test cannot tell the placements apart";
  }
}

TEST_F(RuntimeTest, ThousandsOfLightsMatchReference) {
  // No light maximum: 3000 windowed point lights and 500 spots over and around one sprite; each pixel
  // evaluates only its tile's list, and still matches the reference that sums every light.
  lighting::LightSet lights = ambient_only(0.02f);
  uint64_t state = 12345;
  auto next = [&]() {  // a fixed LCG: the same lights on every machine
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) / double(1ull << 53);
  };
  for (int i = 0; i < 3000; ++i) {
    glm::dvec3 p{next() * 200.0 - 100.0, next() * 200.0 - 100.0, next() * 80.0};
    lighting::PointLight l = point(p, Falloff::inverse_square, 0.01f, float(8.0 + next() * 25.0),
                                   {float(next()), float(next()), float(next())});
    l.intensity = 0.6f;
    lights.point.push_back(l);
  }
  for (int i = 0; i < 500; ++i) {
    lighting::SpotLight s;
    s.light = point({next() * 200.0 - 100.0, next() * 200.0 - 100.0, 20.0 + next() * 60.0}, Falloff::inverse_square,
                    0.005f, float(20.0 + next() * 40.0));
    s.light.intensity = 0.5f;
    s.direction = {next() - 0.5, next() - 0.5, -1.0};
    s.inner_deg = 10.0f;
    s.outer_deg = 35.0f;
    lights.spot.push_back(s);
  }
  lighting::Options o;
  o.mode = lighting::Mode::extended;
  o.tone_map = lighting::ToneMap::reinhard;
  expect_matches_reference(test::make_dome({.radius = 45.0}), lights, o, "3000 point + 500 spot lights");
}

// Two frames in flight whose targets differ in size, so every frame replaces the G-buffer while the
// other slot's frame may still read the old one: the retire list must keep it alive until then. (Freed
// at once instead, validation reports the G-buffer's pool and memory as in use, failing the test.)
TEST_F(RuntimeTest, ResizingWithFramesInFlightRetiresTheOldGBuffer) {
  runtime::SpritePages pages(device());
  const runtime::SpriteId id = pages.add("dome", test::make_dome({}));
  runtime::Renderer renderer(device(), pages, {.color_format = VK_FORMAT_R8G8B8A8_UNORM, .frames_in_flight = 2});
  gpu::OffscreenTarget targets[2] = {
      gpu::OffscreenTarget(device(), {.width = 160, .height = 128, .color_format = VK_FORMAT_R8G8B8A8_UNORM}),
      gpu::OffscreenTarget(device(), {.width = 100, .height = 90, .color_format = VK_FORMAT_R8G8B8A8_UNORM})};
  const VkDevice dev = device().get();
  gpu::UniqueCommandPool pools[2];
  gpu::UniqueFence fences[2];
  VkCommandBuffer cmds[2];
  for (int i = 0; i < 2; ++i) {
    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.queueFamilyIndex = device().queue_family();
    VkCommandPool pool = VK_NULL_HANDLE;
    ASSERT_EQ(vkCreateCommandPool(dev, &pool_info, nullptr, &pool), VK_SUCCESS);
    pools[i] = gpu::UniqueCommandPool(dev, pool);
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = pool;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    ASSERT_EQ(vkAllocateCommandBuffers(dev, &alloc, &cmds[i]), VK_SUCCESS);
    VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    fence_info.flags = VK_FENCE_CREATE_SIGNALED_BIT;
    VkFence fence = VK_NULL_HANDLE;
    ASSERT_EQ(vkCreateFence(dev, &fence_info, nullptr, &fence), VK_SUCCESS);
    fences[i] = gpu::UniqueFence(dev, fence);
  }
  const lighting::LightSet lights = ambient_only(0.7f);
  const DrawObject object{id, {0, 0, 0}, 0.0, {}};
  for (uint32_t f = 0; f < 8; ++f) {
    const uint32_t slot = f % 2;
    VkFence fence = fences[slot].get();
    device().wait(fence, "waiting for a frame slot");
    ASSERT_EQ(vkResetFences(dev, 1, &fence), VK_SUCCESS);
    ASSERT_EQ(vkResetCommandPool(dev, pools[slot].get(), 0), VK_SUCCESS);
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    ASSERT_EQ(vkBeginCommandBuffer(cmds[slot], &begin), VK_SUCCESS);
    const gpu::FrameTarget target = targets[slot].target();
    gpu::transition(cmds[slot], target.color_image, VK_IMAGE_ASPECT_COLOR_BIT, gpu::kFreshColorAttachment);
    FrameDesc frame;
    frame.view = {30.0, {0, 0, 0}, 1.0};
    frame.lights = &lights;
    frame.objects = {&object, 1};
    frame.frame_slot = slot;
    const runtime::FrameStats stats = renderer.record(cmds[slot], target, frame);
    EXPECT_EQ(stats.objects_drawn, 1u);
    ASSERT_EQ(vkEndCommandBuffer(cmds[slot]), VK_SUCCESS);
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmds[slot];
    ASSERT_EQ(vkQueueSubmit(device().queue(), 1, &submit, fence), VK_SUCCESS);
  }
  device().wait_idle();
}

TEST_F(RuntimeTest, SpritesAddedBetweenFramesAppear) {
  // Pages grow while a renderer uses them: a sprite added after a frame (onto a new page) is drawn by
  // the next frame of the same renderer.
  runtime::SpritePages pages(device(), {.size = 128});
  runtime::SpriteId first = pages.add("first", test::make_dome({.radius = 30.0, .albedo_code = {1.0, 0.0, 0.0}}));
  runtime::Renderer renderer(device(), pages, {.color_format = VK_FORMAT_R8G8B8A8_UNORM});
  gpu::OffscreenTarget target(device(), {.width = kWidth, .height = kHeight, .color_format = VK_FORMAT_R8G8B8A8_UNORM});
  const lighting::LightSet lights = ambient_only(1.0f);
  std::vector<DrawObject> objects{{first, {-20.0, -20.0, 0.0}, 0.0, {}}};
  FrameDesc frame;
  frame.view = {30.0, {0, 0, 0}, 1.0};
  frame.lights = &lights;
  auto draw = [&] {
    frame.objects = objects;
    target.render([&](VkCommandBuffer cmd, const gpu::FrameTarget& t) { renderer.record(cmd, t, frame); });
    return target.read_color();
  };
  auto count = [](const CpuImage& image, int channel) {
    size_t n = 0;
    for (uint32_t y = 0; y < image.height; ++y)
      for (uint32_t x = 0; x < image.width; ++x) n += image.u8(x, y, uint32_t(channel)) > 200;
    return n;
  };
  CpuImage before = draw();
  EXPECT_GT(count(before, 0), 2000u);
  EXPECT_EQ(count(before, 2), 0u);
  runtime::SpriteId second = pages.add("second", test::make_dome({.radius = 30.0, .albedo_code = {0.0, 0.0, 1.0}}));
  EXPECT_EQ(pages.page_count(), 2u);  // a 64 px dome leaves no room for another on a 128 px page
  objects.push_back({second, {30.0, 30.0, 0.0}, 0.0, {}});
  CpuImage after = draw();
  EXPECT_GT(count(after, 0), 1000u);
  EXPECT_GT(count(after, 2), 1000u);
}

TEST_F(RuntimeTest, ASceneWhoseSpriteHasAnotherViewAngleIsRefusedAtLoad) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "relume-runtime-angle";
  std::filesystem::create_directories(dir);
  scene::Scene s;
  s.view.angle_deg = 45.0;
  s.sprites.push_back({"flat", (kShared / "seed-assets/sprites/tiles/grass01/flat").string()});
  s.objects.push_back({"flat", {0, 0, 0}, 0.0, {}});
  scene::write_scene_json(s, dir / "scene.json");
  try {
    runtime::SceneRuntime loaded(device(), dir / "scene.json");
    FAIL() << "expected a SceneFormatError";
  } catch (const scene::SceneFormatError& e) {
    std::string what = e.what();
    EXPECT_NE(what.find("scene.json: sprites[0]: sprite \"flat\" was pre-rendered at a view angle of 30"),
              std::string::npos)
        << what;
  }
}

TEST(NearestFacing, PicksTheClosestFacingAcrossTheWrap) {
  runtime::PagedSprite sprite;
  for (double f : {0.0, 90.0, 180.0, 270.0}) sprite.facings.push_back({.facing_deg = f});
  sprite.poses = {runtime::Pose{0, 4}};
  EXPECT_EQ(runtime::nearest_facing(sprite, 10.0).index, 0u);
  EXPECT_EQ(runtime::nearest_facing(sprite, 350.0).index, 0u);
  EXPECT_EQ(runtime::nearest_facing(sprite, -30.0).index, 0u);
  EXPECT_EQ(runtime::nearest_facing(sprite, 100.0).index, 1u);
  EXPECT_EQ(runtime::nearest_facing(sprite, 225.0 + 1e-6).index, 3u);
  EXPECT_EQ(runtime::nearest_facing(sprite, 225.0).index, 2u);  // a tie goes to the first listed
  EXPECT_EQ(runtime::nearest_facing(sprite, 720.0 + 181.0).index, 2u);
}

TEST(NearestFacing, ChoosesAmongThePosesFacingsOnly) {
  runtime::PagedSprite sprite;
  sprite.name = "walker";
  // Pose 0: facings 0 and 180; pose 1 (an animation frame): 0, 90, 180, 270.
  for (double f : {0.0, 180.0, 0.0, 90.0, 180.0, 270.0}) sprite.facings.push_back({.facing_deg = f});
  sprite.poses = {runtime::Pose{0, 2}, runtime::Pose{2, 4}};
  EXPECT_EQ(runtime::nearest_facing(sprite, 80.0, 0).index, 0u);
  EXPECT_EQ(runtime::nearest_facing(sprite, 100.0, 0).index, 1u);
  EXPECT_EQ(runtime::nearest_facing(sprite, 80.0, 1).index, 3u);
  EXPECT_EQ(runtime::nearest_facing(sprite, 300.0, 1).index, 5u);
  EXPECT_THROW(runtime::nearest_facing(sprite, 0.0, 2), std::invalid_argument);
}

TEST(AnimationFrame, FollowsTheClockAndWrapsOrHolds) {
  using runtime::animation_frame_at;
  EXPECT_EQ(animation_frame_at(0.0, 10.0, 4, true), 0u);
  EXPECT_EQ(animation_frame_at(0.0999, 10.0, 4, true), 0u);
  EXPECT_EQ(animation_frame_at(0.1, 10.0, 4, true), 1u);  // exactly on a boundary: that frame
  EXPECT_EQ(animation_frame_at(0.35, 10.0, 4, true), 3u);
  EXPECT_EQ(animation_frame_at(0.45, 10.0, 4, true), 0u);
  EXPECT_EQ(animation_frame_at(-0.05, 10.0, 4, true), 3u);  // played backwards
  EXPECT_EQ(animation_frame_at(0.45, 10.0, 4, false), 3u);
  EXPECT_EQ(animation_frame_at(-1.0, 10.0, 4, false), 0u);
  EXPECT_EQ(animation_frame_at(1e300, 10.0, 4, true), 0u) << "a time past float precision is still a frame";
  EXPECT_LT(animation_frame_at(1e9 + 0.123, 30.0, 7, true), 7u);
  EXPECT_EQ(animation_frame_at(std::nan(""), 10.0, 4, true), 0u);
}

// Every pose's texels reach the GPU: an object in pose k draws pose k's colour.
TEST_F(RuntimeTest, AnObjectDrawsThePoseItIsIn) {
  runtime::SpriteTexels sprite = test::make_dome({.radius = 20.0, .albedo_code = {0.2, 0.2, 0.2}});
  const runtime::FacingTexels rest = sprite.facings.front();
  const glm::dvec3 codes[] = {{0.2, 0.2, 0.2}, {0.9, 0.1, 0.1}, {0.1, 0.9, 0.1}, {0.1, 0.1, 0.9}};
  for (int k = 1; k < 4; ++k) {
    runtime::FacingTexels f = rest;
    for (uint32_t y = 0; y < f.height; ++y)
      for (uint32_t x = 0; x < f.width; ++x)
        if (f.color.u8(x, y, 3) > 0)
          for (int c = 0; c < 3; ++c) f.color.pixel(x, y)[c] = std::byte(uint8_t(std::lround(codes[k][c] * 255.0)));
    sprite.facings.push_back(f);
  }
  sprite.poses = {{0, 1}, {1, 1}, {2, 1}, {3, 1}};
  sprite.animations = {{"Pulse", 10.0, 3, 1, 0.3}};
  runtime::SpritePages pages(device());
  const runtime::SpriteId id = pages.add("pulse", sprite);
  ASSERT_EQ(pages.sprite(id).poses.size(), 4u);
  const lighting::LightSet lights = ambient_only(1.0f);  // the paper's model: the stored codes exactly
  FrameDesc frame;
  frame.view = {30.0, {0, 0, 0}, 1.0};
  frame.lights = &lights;
  for (uint32_t pose = 0; pose < 4; ++pose) {
    const DrawObject object{id, {0, 0, 0}, 0.0, {}, pose};
    frame.objects = {&object, 1};
    const CpuImage image = render(pages, frame);
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(int(image.u8(kWidth / 2, kHeight / 2, uint32_t(c))), int(std::lround(codes[pose][c] * 255.0)))
          << "pose " << pose << " channel " << c;
  }
  const DrawObject bad{id, {0, 0, 0}, 0.0, {}, 4};
  frame.objects = {&bad, 1};
  EXPECT_THROW(render(pages, frame), std::invalid_argument);
}

// Hostile sprite folders: each refused with the file and the field, never a crash or a wrong image.
class BadSpriteFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("relume-bad-sprite-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    for (const auto& e : std::filesystem::directory_iterator(kShared / "seed-assets/sprites/tiles/grass01/flat"))
      std::filesystem::copy_file(e.path(), dir_ / e.path().filename());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string error() {
    try {
      runtime::load_sprite_texels(dir_);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "(no error)";
  }
  void replace_in_yaml(const std::string& from, const std::string& to) {
    std::ifstream in(dir_ / "sprite.yaml", std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, from.size(), to);
    std::ofstream(dir_ / "sprite.yaml", std::ios::binary | std::ios::trunc) << text;
  }
  std::filesystem::path dir_;
};

TEST_F(BadSpriteFolder, MissingLayerFileNamesTheFile) {
  std::filesystem::remove(dir_ / "flat_normal_0.png");
  EXPECT_NE(error().find("flat_normal_0.png"), std::string::npos) << error();
}

TEST_F(BadSpriteFolder, TruncatedPngNamesTheFile) {
  std::filesystem::resize_file(dir_ / "flat_offset_0.png", 100);
  EXPECT_NE(error().find("flat_offset_0.png"), std::string::npos) << error();
}

TEST_F(BadSpriteFolder, LayerOfTheWrongSizeIsRefused) {
  replace_in_yaml("  - 128\n  - 96", "  - 128\n  - 64");  // the metadata says 128x64, the images are 128x96
  EXPECT_NE(error().find("views[0].layers.diffuse.rect"), std::string::npos) << error();
}

TEST_F(BadSpriteFolder, EmptyBoxIsRefused) {
  replace_in_yaml("    max:\n    - 1.469694", "    max:\n    - -1.469694");
  std::string e = error();
  EXPECT_TRUE(e.find("box") != std::string::npos || e.find("posExtents") != std::string::npos) << e;
}

TEST_F(BadSpriteFolder, NotAPngIsRefused) {
  std::ofstream(dir_ / "flat_diffuse_0.png", std::ios::binary | std::ios::trunc) << "GIF89a not a png at all";
  EXPECT_NE(error().find("flat_diffuse_0.png"), std::string::npos) << error();
}

// A layer of the wrong bit depth (16-bit normals where the paper's encoding stores 8) names the layer
// and both depths, not a decoder's internals.
TEST_F(BadSpriteFolder, LayerOfTheWrongBitDepthIsRefused) {
  write_image_file(dir_ / "flat_normal_0.png", CpuImage::make(128, 96, 3, PixelType::u16));
  EXPECT_NE(error().find("views[0].layers.normal: flat_normal_0.png has 16-bit samples, the encoding has 8"),
            std::string::npos)
      << error();
}

// A FIFO in place of a layer would block the reader forever: refused as not a regular file.
TEST_F(BadSpriteFolder, FifoLayerIsRefusedWithoutBlocking) {
  std::filesystem::remove(dir_ / "flat_diffuse_0.png");
  ASSERT_EQ(::mkfifo((dir_ / "flat_diffuse_0.png").c_str(), 0600), 0);
  EXPECT_NE(error().find("flat_diffuse_0.png: is not a regular file"), std::string::npos) << error();
}

// A layer whose header claims 16000 x 16000 (a few hundred bytes that would inflate to a gigabyte):
// refused from the header against the sprite's stated 128 x 96, before a pixel is decoded.
TEST_F(BadSpriteFolder, OversizedPngHeaderIsRefusedBeforeDecoding) {
  auto crc32 = [](const std::string& bytes) {
    uint32_t c = 0xFFFFFFFFu;
    for (unsigned char b : bytes) {
      c ^= b;
      for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return c ^ 0xFFFFFFFFu;
  };
  auto be32 = [](uint32_t v) { return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; };
  auto chunk = [&](const std::string& type, const std::string& data) {
    return be32(uint32_t(data.size())) + type + data + be32(crc32(type + data));
  };
  const std::string ihdr = be32(16000) + be32(16000) + std::string{8, 6, 0, 0, 0};  // 8-bit RGBA
  const std::string idat{'\x78', '\x9c', '\x03', '\x00', '\x00', '\x00', '\x00', '\x01'};  // an empty zlib stream
  std::ofstream(dir_ / "flat_diffuse_0.png", std::ios::binary | std::ios::trunc)
      << "\x89PNG\r\n\x1a\n" + chunk("IHDR", ihdr) + chunk("IDAT", idat) + chunk("IEND", "");
  const auto start = std::chrono::steady_clock::now();
  const std::string e = error();
  EXPECT_NE(e.find("views[0].layers.diffuse.rect: does not hold a 128x96 image inside flat_diffuse_0.png "
                   "(16000x16000, refused before decoding)"),
            std::string::npos)
      << e;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0 * test::kSlowdown);
}

TEST_F(RuntimeTest, NegativeFalloffAndIntensityMatchReference) {
  // The reference reads k < 0 as no falloff and adds nothing for intensity <= 0; so must the GPU.
  lighting::LightSet lights = ambient_only(0.1f);
  lights.point.push_back(point({40.0, -40.0, 60.0}, Falloff::paper_linear, -0.01f, 0.0f, {0.5f, 0.5f, 0.5f}));
  lights.point.push_back(point({-40.0, 0.0, 50.0}, Falloff::paper_squared, 1.0f));
  lights.point.back().intensity = -1.0f;
  expect_matches_reference(test::make_dome({}), lights, {}, "negative k and intensity");
}

TEST_F(RuntimeTest, ATargetOfAnotherFormatIsRefused) {
  runtime::SpritePages pages(device());
  runtime::Renderer renderer(device(), pages, {.color_format = VK_FORMAT_R8G8B8A8_UNORM});
  gpu::OffscreenTarget target(device(), {.width = 16, .height = 16, .color_format = VK_FORMAT_R8G8B8A8_SRGB});
  const lighting::LightSet lights = ambient_only(1.0f);
  FrameDesc frame;
  frame.lights = &lights;
  EXPECT_THROW(target.render([&](VkCommandBuffer cmd, const gpu::FrameTarget& t) { renderer.record(cmd, t, frame); }),
               std::invalid_argument);
}

// The paper's map (testMap.yaml, its sprites unchanged) with the paper demo's lights: rendered twice
// bit for bit the same, every pixel against a CPU z-buffer + reference of the same texels, and the
// faces turned toward the point lights brighter than those turned away.
TEST_F(RuntimeTest, PaperMapMatchesReferenceAndIsStable) {
  const std::filesystem::path map_file = kShared / "seed-assets/maps/testMap.yaml";
  runtime::SceneRuntime scene(device(), map_file);
  const uint32_t w = 1024, h = 768;
  runtime::FrameDesc frame = scene.frame(0);
  CpuImage a = render(scene.pages(), frame, ObjectPath::push_constants, w, h);
  CpuImage b = render(scene.pages(), frame, ObjectPath::push_constants, w, h);
  EXPECT_EQ(a.pixels, b.pixels) << "two renders of the same frame differ";

  // CPU: the nearest texel per pixel over every object (what the depth test keeps), then shade().
  const scene::Scene& sc = scene.scene();
  std::vector<runtime::SpriteTexels> sprites;
  std::map<std::string, size_t> index;
  for (const scene::SceneSprite& s : sc.sprites) {
    index[s.name] = sprites.size();
    sprites.push_back(runtime::load_sprite_texels(scene::sprite_folder(map_file, s)));
  }
  const lighting::View lv{frame.view.angle_deg, frame.view.centre, 1.0, int(w), int(h)};
  const glm::dvec3 v = lighting::view_direction(frame.view.angle_deg);
  // Every surface under each pixel; the GPU keeps the nearest opaque one (depth test) and blends the
  // translucent ones in front of it (forward pass).
  struct Layer {
    double t;
    runtime::DecodedTexel texel;
    glm::dvec3 position;
  };
  std::vector<std::vector<Layer>> layers(size_t(w) * h);
  for (const scene::SceneObject& o : sc.objects) {
    const runtime::SpriteTexels& s = sprites[index.at(o.sprite)];
    const runtime::FacingTexels& f = s.facings[0];
    const glm::dvec2 origin = runtime::placed_origin(lv, view::Placement::pixel, s.origin_x, s.origin_y, o.position);
    for (uint32_t y = 0; y < f.height; ++y)
      for (uint32_t x = 0; x < f.width; ++x) {
        runtime::DecodedTexel t = runtime::decode_texel(s, f, x, y);
        if (!t.covered) continue;
        double px = std::floor(origin.x + (f.x + x + 0.5 - s.origin_x)),
               py = std::floor(origin.y + (f.y + y + 0.5 - s.origin_y));
        if (px < 0 || py < 0 || px >= w || py >= h) continue;
        layers[size_t(py) * w + size_t(px)].push_back(
            {glm::dot(o.position - frame.view.centre + t.offset, v), t, o.position + t.offset});
      }
  }
  lighting::Options options = frame.options;
  options.view_angle_deg = frame.view.angle_deg;
  auto shade = [&](const Layer& l) {
    lighting::Surface surface;
    surface.albedo = l.texel.albedo_code;
    surface.normal = l.texel.normal;
    surface.position = l.position;
    return lighting::shade(surface, *frame.lights, options).display;
  };
  const glm::dvec3 background = glm::round(glm::dvec3(frame.background) * 255.0);
  size_t covered = 0, within = 0, ambiguous = 0, translucent = 0;
  double toward_sum = 0.0, away_sum = 0.0;
  size_t toward_n = 0, away_n = 0;
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      std::vector<Layer>& list = layers[size_t(y) * w + x];
      if (list.empty()) continue;
      ++covered;
      std::sort(list.begin(), list.end(), [](const Layer& p, const Layer& q) { return p.t > q.t; });
      size_t base = 0;
      while (base < list.size() && list[base].texel.alpha < gpu::kOpaqueAlpha) ++base;
      // Two opaque surfaces within float rounding of each other, or translucent ones stacked: the
      // result depends on rounding or draw order, not on the model.
      bool tie = base + 1 < list.size() && list[base].t - list[base + 1].t < 0.01;
      if (tie || base > 1) {
        ++ambiguous;
        continue;
      }
      glm::dvec3 expected = base < list.size() ? glm::round(shade(list[base])) : background;
      double tolerance = 1.0;
      if (base == 1) {  // one translucent texel in front: blended over the 8-bit result behind it
        const double alpha = list[0].texel.alpha;
        expected = alpha * shade(list[0]) + (1.0 - alpha) * expected;
        tolerance = 1.5;
        ++translucent;
      } else {
        expected = shade(list[base]);
      }
      double err = 0.0;
      for (uint32_t c = 0; c < 3; ++c) err = std::max(err, std::abs(a.u8(x, y, c) - expected[c]));
      within += err <= tolerance;
      if (err > tolerance && std::getenv("RELUME_DEBUG_MAP") && (x + y) % 97 == 0)
        std::printf("  (%u,%u) gpu %d %d %d ref %.1f %.1f %.1f layers %zu base %zu\n", x, y, a.u8(x, y, 0),
                    a.u8(x, y, 1), a.u8(x, y, 2), expected.r, expected.g, expected.b, list.size(), base);
      if (base != 0) continue;
      const Layer& n = list[0];
      lighting::Surface surface;
      surface.albedo = n.texel.albedo_code;
      // Plausibility: facing the paper demo's main (bright, bluish-white) directional light vs facing
      // away from both directional lights.
      const auto& d = frame.lights->directional;
      double main = glm::dot(n.texel.normal, glm::normalize(d.at(0).toward));
      double other = glm::dot(n.texel.normal, glm::normalize(d.at(1).toward));
      double luminance = 0.2126 * a.u8(x, y, 0) + 0.7152 * a.u8(x, y, 1) + 0.0722 * a.u8(x, y, 2);
      double albedo = 0.2126 * surface.albedo.r + 0.7152 * surface.albedo.g + 0.0722 * surface.albedo.b;
      if (albedo < 0.05) continue;
      if (main > 0.5) toward_sum += luminance / albedo, ++toward_n;
      if (main < 0.0 && other < 0.0) away_sum += luminance / albedo, ++away_n;
    }
  const double share = double(within) / double(covered - ambiguous);
  std::printf(
      "paper map: %zu px covered (%zu under one translucent texel), %zu ambiguous, %.4f%% of the rest "
      "within tolerance of the reference; "
      "brightness/albedo facing the main light %.1f (%zu px), facing away from both %.1f (%zu px)\n",
      covered, translucent, ambiguous, 100.0 * share, toward_sum / double(std::max<size_t>(toward_n, 1)), toward_n,
      away_sum / double(std::max<size_t>(away_n, 1)), away_n);
  EXPECT_GT(covered, size_t(w) * h / 3);
  EXPECT_GE(share, 0.999);
  ASSERT_GT(toward_n, 1000u);
  ASSERT_GT(away_n, 100u);
  EXPECT_GT(toward_sum / double(toward_n), 1.2 * away_sum / double(away_n));
}

// Every frame strategy (which pixels are lit, how a pixel finds its lights, how objects reach the
// shaders) draws the very same image: on the paper's map with the paper's lights (nothing to cull:
// the automatic loop reads the uniform block) and with range-limited lights (tile lists).
TEST_F(RuntimeTest, EveryFrameStrategyDrawsTheSameImage) {
  const std::filesystem::path map_file = kShared / "seed-assets/maps/testMap.yaml";
  runtime::SceneRuntime scene(device(), map_file);
  lighting::LightSet ranged = scene.frame(0).lights ? *scene.frame(0).lights : lighting::LightSet{};
  for (int i = 0; i < 40; ++i)
    ranged.point.push_back(point({-300.0 + 37.0 * i, 200.0 - 23.0 * (i % 9), 40.0}, Falloff::inverse_square, 0.002f,
                                 160.0f, glm::vec3(0.4f, 0.3f, 0.2f)));
  const uint32_t w = 1024, h = 768;  // the whole map, with background around it
  gpu::OffscreenTarget target(device(), {.width = w, .height = h, .color_format = VK_FORMAT_R8G8B8A8_UNORM});
  for (const bool ranged_lights : {false, true}) {
    FrameDesc frame = scene.frame(0);
    if (ranged_lights) frame.lights = &ranged;
    std::optional<CpuImage> first;
    for (runtime::LightingBounds bounds : {runtime::LightingBounds::covered, runtime::LightingBounds::full_screen})
      for (runtime::LightLoop loop :
           {runtime::LightLoop::automatic, runtime::LightLoop::tile_lists, runtime::LightLoop::all_lights})
        for (ObjectPath path : {ObjectPath::push_constants, ObjectPath::instance_buffer}) {
          runtime::Renderer renderer(device(), scene.pages(),
                                     {.object_path = path, .lighting_bounds = bounds, .light_loop = loop});
          runtime::FrameStats stats;
          target.render([&](VkCommandBuffer cmd, const gpu::FrameTarget& t) { stats = renderer.record(cmd, t, frame); });
          CpuImage image = target.read_color();
          const std::string name = std::string(ranged_lights ? "ranged" : "paper") + " lights, bounds " +
                                   std::to_string(int(bounds)) + ", loop " + std::to_string(int(loop)) + ", path " +
                                   std::to_string(int(path));
          if (loop == runtime::LightLoop::automatic) {
            EXPECT_EQ(stats.light_lists_used, ranged_lights) << name;
          }
          if (bounds == runtime::LightingBounds::covered) {
            EXPECT_LT(stats.lighting_pixels, uint64_t(w) * h) << name;
          } else {
            EXPECT_EQ(stats.lighting_pixels, uint64_t(w) * h) << name;
          }
          if (!first)
            first = std::move(image);
          else
            EXPECT_EQ(image.pixels, first->pixels) << name << " differs from the default strategy";
        }
  }
}

// The paper's culling (PaperSceneOptions::cull_hidden_sides) clips away texels the depth test hides,
// and a few that show through the translucent seams between the front neighbours: measured, 129 of
// 786k pixels change, by up to 14 units (the paper accepted the same). Far fewer G-buffer pixels.
TEST_F(RuntimeTest, PaperCullingRemovesOnlyHiddenTexels) {
  const std::filesystem::path map_file = kShared / "seed-assets/maps/testMap.yaml";
  scene::PaperSceneOptions options;
  options.seed_assets = "..";
  const scene::PaperMap map = scene::read_paper_map_yaml(map_file);
  runtime::SceneRuntime plain(device(), scene::scene_from_paper_map(map, options), map_file);
  options.cull_hidden_sides = true;
  runtime::SceneRuntime culled(device(), scene::scene_from_paper_map(map, options), map_file);
  size_t clipped = 0;
  for (const scene::SceneObject& o : culled.scene().objects) clipped += o.clip_box.has_value();
  EXPECT_GT(clipped, 10u) << "the paper's map has tiles whose sides its neighbours hide";
  const uint32_t w = 1024, h = 768;
  runtime::FrameStats plain_stats, culled_stats;
  CpuImage a = render(plain.pages(), plain.frame(0), ObjectPath::push_constants, w, h, &plain_stats);
  CpuImage b = render(culled.pages(), culled.frame(0), ObjectPath::push_constants, w, h, &culled_stats);
  size_t differing = 0;
  int worst = 0;
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      int d = 0;
      for (uint32_t c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a.u8(x, y, c)) - int(b.u8(x, y, c))));
      differing += d > 0;
      worst = std::max(worst, d);
    }
  EXPECT_LE(differing, 200u) << "culling changed more than the seams, by up to " << worst;
  EXPECT_LE(worst, 16);
  EXPECT_LT(culled_stats.gbuffer_pixels * 20, plain_stats.gbuffer_pixels * 19);
}

// Where a facing's texels lie: the hull holds every opaque texel and hugs a dimetric diamond (half
// its bounding rect), and the translucent runs hold every translucent texel and little else.
TEST(FacingCoverage, HullHoldsTheOpaqueTexelsAndRunsTheTranslucentOnes) {
  const uint32_t w = 128, h = 64;
  CpuImage color = CpuImage::make(w, h, 4, PixelType::u8);
  auto inside = [&](double x, double y, double grow) {  // the diamond |x - 64| / 64 + |y - 32| / 32 <= 1
    return std::abs(x - 64.0) / (64.0 + grow) + std::abs(y - 32.0) / (32.0 + grow / 2.0) <= 1.0;
  };
  size_t opaque = 0, translucent = 0;
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      const bool core = inside(x + 0.5, y + 0.5, -3.0), edge = inside(x + 0.5, y + 0.5, 0.0);
      color.pixel(x, y)[3] = std::byte(core ? 255 : edge ? 128 : 0);
      opaque += core, translucent += edge && !core;
    }
  const runtime::FacingCoverage c = runtime::facing_coverage(color);
  ASSERT_TRUE(c.any_opaque && c.any_translucent);
  ASSERT_GE(c.opaque_hull.size(), 3u);
  double area = 0.0;
  for (size_t i = 0; i < c.opaque_hull.size(); ++i) {
    const glm::dvec2 a = c.opaque_hull[i], b = c.opaque_hull[(i + 1) % c.opaque_hull.size()];
    area += a.x * b.y - a.y * b.x;
  }
  area = std::abs(area) / 2.0;
  EXPECT_LT(area, 0.6 * w * h) << "the hull should hug the diamond, not its rect";
  EXPECT_GE(area, double(opaque));
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      const uint8_t a = color.u8(x, y, 3);
      if (a == 255) {  // every corner of an opaque texel lies in the hull (convex: all edges agree)
        for (const glm::dvec2 q : {glm::dvec2(x, y), glm::dvec2(x + 1, y), glm::dvec2(x, y + 1), glm::dvec2(x + 1, y + 1)}) {
          double sign = 0.0;
          for (size_t i = 0; i < c.opaque_hull.size(); ++i) {
            const glm::dvec2 p0 = c.opaque_hull[i], p1 = c.opaque_hull[(i + 1) % c.opaque_hull.size()];
            const double cross = (p1.x - p0.x) * (q.y - p0.y) - (p1.y - p0.y) * (q.x - p0.x);
            if (std::abs(cross) < 1e-9) continue;
            if (sign == 0.0) sign = cross;
            ASSERT_GT(cross * sign, 0.0) << "opaque texel (" << x << ", " << y << ") outside the hull";
          }
        }
      } else if (a > 0) {
        std::vector<runtime::TexelSpan> runs;
        runtime::translucent_runs(c, y, y + 1, runs);
        EXPECT_TRUE(std::any_of(runs.begin(), runs.end(), [&](const runtime::TexelSpan& r) { return r.x0 <= x && x < r.x1; }))
            << "translucent texel (" << x << ", " << y << ") in no run";
      }
    }
  size_t run_texels = 0;
  for (uint32_t y = 0; y < h; ++y) {
    std::vector<runtime::TexelSpan> runs;
    runtime::translucent_runs(c, y, y + 1, runs);
    for (const runtime::TexelSpan& r : runs) run_texels += r.x1 - r.x0;
  }
  EXPECT_LT(run_texels, 3 * translucent) << "the runs should cover the outline, not the whole facing";
}

}  // namespace
}  // namespace relume
