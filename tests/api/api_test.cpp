// The public API (relume/relume.h) as a game uses it, headless on lavapipe with validation on: only the
// installed headers are included, and the library is the shared one a game links.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/image/cpu_image.h"  // reading the sprite's own layers, to know what each frame must show
#include "relume/relume.h"

namespace {

const std::filesystem::path kSeed = std::filesystem::path(RELUME_SHARED_DIR) / "seed-assets";
const std::filesystem::path kTile = kSeed / "sprites/tiles/grass01/flat";

relume::RuntimeDesc headless(uint32_t w, uint32_t h) {
  relume::RuntimeDesc d;
  d.title = "relume api test";
  d.width = w, d.height = h;
  d.headless = true;
  d.validation = true;  // every message fails the test (TearDown)
  return d;
}

struct Rgba {
  int r, g, b, a;
};
Rgba at(const relume::Image& image, uint32_t x, uint32_t y) {
  const uint8_t* p = &image.rgba[(size_t(y) * image.width + x) * 4];
  return {p[0], p[1], p[2], p[3]};
}
int brightness(Rgba c) { return c.r + c.g + c.b; }

class ApiTest : public ::testing::Test {
 protected:
  void TearDown() override {
    if (runtime) {
      EXPECT_EQ(runtime->validation_messages(), 0u) << "validation messages (see stderr)";
    }
  }
  std::unique_ptr<relume::Runtime> runtime;
};

TEST_F(ApiTest, ObjectsAndLightsChangeWhatIsDrawn) {
  runtime = std::make_unique<relume::Runtime>(headless(192, 128));
  relume::SpriteHandle tile = runtime->load_sprite(kTile);
  EXPECT_EQ(runtime->load_sprite(kTile), tile) << "the same folder loads once";
  relume::LightingDesc lit;
  lit.background = {0.2f, 0.4f, 0.6f};
  runtime->set_lighting(lit);
  relume::ObjectHandle object = runtime->create_object({.sprite = tile});

  // No light, no ambient: the paper's model draws the sprite black over the background.
  relume::FrameInfo info = runtime->draw();
  EXPECT_EQ(info.objects_drawn, 1u);
  relume::Image dark = runtime->read_image();
  ASSERT_EQ(dark.width, 192u);
  ASSERT_EQ(dark.height, 128u);
  EXPECT_EQ(brightness(at(dark, 96, 64)), 0);
  const Rgba background = at(dark, 2, 2);
  EXPECT_EQ(background.r, 51);
  EXPECT_EQ(background.g, 102);
  EXPECT_EQ(background.b, 153);

  // A point light above the tile lights its centre; moved far away, it stops.
  relume::LightHandle light =
      runtime->create_light(relume::PointLightDesc{.position = {0, 0, 60}, .colour = {1, 1, 1}, .intensity = 1.5f, .k = 0.002f});
  runtime->draw();
  const int lit_centre = brightness(at(runtime->read_image(), 96, 64));
  EXPECT_GT(lit_centre, 300);
  runtime->set_light_position(light, {5000, 5000, 60});
  runtime->draw();
  EXPECT_LT(brightness(at(runtime->read_image(), 96, 64)), lit_centre / 4);

  // The object moved off screen, then destroyed: background where it was.
  runtime->set_light_position(light, {0, 0, 60});
  runtime->set_position(object, {4000, -4000, 0});
  EXPECT_EQ(runtime->draw().objects_drawn, 0u);
  runtime->set_position(object, {0, 0, 0});
  EXPECT_EQ(runtime->draw().objects_drawn, 1u);
  runtime->destroy_object(object);
  EXPECT_EQ(runtime->draw().objects_drawn, 0u);
  const Rgba empty = at(runtime->read_image(), 96, 64);
  EXPECT_EQ(empty.r, background.r);
  EXPECT_EQ(empty.b, background.b);
}

TEST_F(ApiTest, StaleHandlesAreRefusedAndNeverAliasANewObject) {
  runtime = std::make_unique<relume::Runtime>(headless(64, 64));
  relume::SpriteHandle tile = runtime->load_sprite(kTile);
  relume::ObjectHandle a = runtime->create_object({.sprite = tile, .position = {1, 2, 3}});
  runtime->destroy_object(a);
  relume::ObjectHandle b = runtime->create_object({.sprite = tile, .position = {7, 8, 9}});  // reuses a's slot
  EXPECT_NE(a, b);
  try {
    runtime->set_position(a, {0, 0, 0});
    FAIL() << "a destroyed object's handle was accepted";
  } catch (const relume::Error& e) {
    EXPECT_EQ(e.kind(), relume::ErrorKind::usage);
    EXPECT_NE(std::string(e.what()).find("no such object"), std::string::npos) << e.what();
  }
  EXPECT_THROW(runtime->destroy_object(a), relume::Error);
  EXPECT_THROW(runtime->create_object({.sprite = relume::SpriteHandle{99}}), relume::Error);
  EXPECT_THROW(runtime->object(relume::ObjectHandle{}), relume::Error);
  EXPECT_EQ(runtime->object(b).position.x, 7.0) << "b is untouched by calls on a";

  relume::LightHandle sun = runtime->create_light(relume::DirectionalLightDesc{});
  EXPECT_THROW(runtime->set_light_position(sun, {0, 0, 1}), relume::Error) << "a directional light has no position";
  runtime->destroy_light(sun);
  EXPECT_THROW(runtime->set_light_intensity(sun, 2.0f), relume::Error);
  EXPECT_THROW(runtime->create_light(relume::PointLightDesc{.intensity = -1.0f}), relume::Error);
  EXPECT_THROW(runtime->set_position(b, {std::nan(""), 0, 0}), relume::Error);
  // A clip box with max < min on an axis would hide the whole sprite: refused, as scene files refuse it.
  EXPECT_THROW(runtime->create_object({.sprite = tile, .clipped = true, .clip = {{0, 0, 0}, {10, -1, 10}}}), relume::Error);
  EXPECT_EQ(runtime->object_count(), 1u) << "a refused create creates nothing";
  // Owned-device calls only: record() belongs to the embedded path.
  EXPECT_THROW(runtime->record(VK_NULL_HANDLE, {}, 0), relume::Error);
}

// A game spawning and despawning: every live handle keeps naming its own object, through swap-and-pop
// moves of the dense arrays, and the counts match.
TEST_F(ApiTest, ThousandsOfObjectsComeAndGo) {
  runtime = std::make_unique<relume::Runtime>(headless(256, 256));
  relume::SpriteHandle tile = runtime->load_sprite(kTile);
  std::mt19937 rng(7);
  std::vector<std::pair<relume::ObjectHandle, double>> live;
  std::set<uint64_t> seen;
  for (int step = 0; step < 60000; ++step) {
    if (live.empty() || rng() % 3 != 0) {
      const double x = double(step);
      relume::ObjectHandle h = runtime->create_object({.sprite = tile, .position = {x, 0, 0}});
      EXPECT_TRUE(seen.insert(h.id).second) << "handle value reused";
      live.push_back({h, x});
    } else {
      const size_t i = rng() % live.size();
      runtime->destroy_object(live[i].first);
      live[i] = live.back();
      live.pop_back();
    }
  }
  ASSERT_EQ(runtime->object_count(), live.size());
  for (const auto& [handle, x] : live) ASSERT_EQ(runtime->object(handle).position.x, x);
  for (const auto& [handle, x] : live) runtime->destroy_object(handle);
  EXPECT_EQ(runtime->object_count(), 0u);
  EXPECT_EQ(runtime->draw().objects_drawn, 0u);
}

TEST_F(ApiTest, BadSpriteFolderIsBadInputNamingTheFile) {
  runtime = std::make_unique<relume::Runtime>(headless(64, 64));
  try {
    runtime->load_sprite(kSeed / "sprites/no-such-sprite");
    FAIL() << "a missing sprite folder was accepted";
  } catch (const relume::Error& e) {
    EXPECT_EQ(e.kind(), relume::ErrorKind::input);
    EXPECT_NE(std::string(e.what()).find("no-such-sprite"), std::string::npos) << e.what();
  }
}

// A game streaming levels: sprites unload and load again over and over. An unload is refused while
// an object shows the sprite; its handle goes stale; a reload draws exactly what the first load drew
// (a reused page is cleared, padding included); and the pages never outgrow the most loaded at once.
TEST_F(ApiTest, SpritesUnloadAndReloadWithinTheirPeakPages) {
  runtime = std::make_unique<relume::Runtime>(headless(192, 128));
  relume::LightingDesc lit;
  lit.ambient = {1, 1, 1};
  runtime->set_lighting(lit);
  const std::filesystem::path tiles = kSeed / "sprites/tiles/grass01";
  const std::vector<std::filesystem::path> level = {tiles / "flat", tiles / "cliff-e", tiles / "slope-ne"};
  relume::SpriteHandle first = runtime->load_sprite(kTile);
  relume::ObjectHandle object = runtime->create_object({.sprite = first});
  runtime->draw();
  const relume::Image before = runtime->read_image();
  try {
    runtime->unload_sprite(first);
    FAIL() << "a sprite an object shows was unloaded";
  } catch (const relume::Error& e) {
    EXPECT_EQ(e.kind(), relume::ErrorKind::usage);
    EXPECT_NE(std::string(e.what()).find("1 object(s) still show sprite \"flat\""), std::string::npos) << e.what();
  }
  runtime->destroy_object(object);
  runtime->unload_sprite(first);
  EXPECT_EQ(runtime->sprite_count(), 0u);
  EXPECT_THROW(runtime->sprite_info(first), relume::Error) << "an unloaded sprite's handle is stale";
  EXPECT_THROW(runtime->unload_sprite(first), relume::Error);
  EXPECT_THROW(runtime->create_object({.sprite = first}), relume::Error);

  const uint32_t peak = runtime->sprite_page_count();
  for (int cycle = 0; cycle < 40; ++cycle) {
    std::vector<relume::SpriteHandle> loaded;
    std::vector<relume::ObjectHandle> objects;
    for (const auto& folder : level) {
      loaded.push_back(runtime->load_sprite(folder));
      objects.push_back(runtime->create_object({.sprite = loaded.back(), .position = {double(objects.size()) * 40, 0, 0}}));
    }
    EXPECT_NE(loaded.front(), first) << "a reloaded sprite gets a new handle";
    EXPECT_EQ(runtime->sprite_count(), level.size());
    EXPECT_EQ(runtime->draw().objects_drawn, level.size());
    for (relume::ObjectHandle o : objects) runtime->destroy_object(o);
    for (relume::SpriteHandle h : loaded) runtime->unload_sprite(h);
    ASSERT_LE(runtime->sprite_page_count(), std::max(peak, 1u)) << "cycle " << cycle;
  }
  relume::SpriteHandle again = runtime->load_sprite(kTile);
  runtime->create_object({.sprite = again});
  runtime->draw();
  const relume::Image after = runtime->read_image();
  EXPECT_EQ(after.rgba, before.rgba) << "the reloaded sprite draws as it did before";
}

TEST_F(ApiTest, LimitsRefuseWhatPassesThemNamingTheLimit) {
  runtime = std::make_unique<relume::Runtime>(headless(64, 64));
  relume::SpriteHandle tile = runtime->load_sprite(kTile);
  const relume::Limits defaults = relume::limits();
  relume::Limits small = defaults;
  small.objects = 2;
  small.lights = 1;
  relume::set_limits(small);
  runtime->create_object({.sprite = tile});
  runtime->create_object({.sprite = tile});
  std::string objects, lights;
  try {
    runtime->create_object({.sprite = tile});
  } catch (const relume::Error& e) {
    objects = e.what();
  }
  runtime->create_light(relume::PointLightDesc{});
  try {
    runtime->create_light(relume::DirectionalLightDesc{});
  } catch (const relume::Error& e) {
    lights = e.what();
  }
  relume::set_limits(defaults);
  EXPECT_NE(objects.find("create_object: 2 objects are alive, the objects limit (2;"), std::string::npos) << objects;
  EXPECT_NE(lights.find("create_light: 1 lights are alive, the lights limit (1;"), std::string::npos) << lights;
  relume::Limits zero = defaults;
  zero.triangles = 0;
  EXPECT_THROW(relume::set_limits(zero), relume::Error);
  EXPECT_EQ(relume::limits().triangles, defaults.triangles) << "a refused set changes nothing";
  runtime->create_object({.sprite = tile});  // the default limit again
}

TEST_F(ApiTest, ScreenAndWorldRoundTrip) {
  runtime = std::make_unique<relume::Runtime>(headless(320, 200));
  runtime->set_camera({.centre = {100, -50, 0}, .zoom = 1.5});
  double x = 0, y = 0;
  runtime->world_to_screen({130, -20, 12}, x, y);
  relume::Vec3 back = runtime->screen_to_world(x, y, 12);
  EXPECT_NEAR(back.x, 130, 1e-9);
  EXPECT_NEAR(back.y, -20, 1e-9);
  EXPECT_NEAR(back.z, 12, 1e-9);
  runtime->world_to_screen({100, -50, 0}, x, y);
  EXPECT_NEAR(x, 160, 1e-9);
  EXPECT_NEAR(y, 100, 1e-9);
}

// An animated sprite (BoxAnimated, pre-rendered by the fixture Api.PrerenderAnimatedBox: 8 frames at 2 fps,
// two facings) plays: at each time the object shows exactly the frame the clock names, every opaque pixel
// the stored diffuse code of that frame's view (the paper's model with ambient 1 draws the albedo as it is).
TEST_F(ApiTest, AnimatedObjectsShowTheFrameOfTheirClock) {
  const std::filesystem::path folder = RELUME_API_TEST_ANIMATED;
  runtime = std::make_unique<relume::Runtime>(headless(96, 96));
  relume::SpriteHandle box = runtime->load_sprite(folder);
  const relume::SpriteInfo info = runtime->sprite_info(box);
  ASSERT_EQ(info.animations.size(), 1u);
  const relume::AnimationInfo& anim = info.animations[0];
  EXPECT_EQ(anim.frames, 8u);
  EXPECT_DOUBLE_EQ(anim.fps, 2.0);
  EXPECT_EQ(info.facings, 2u);
  relume::LightingDesc lit;
  lit.ambient = {1, 1, 1};
  runtime->set_lighting(lit);
  relume::ObjectHandle object = runtime->create_object({.sprite = box, .rotation_deg = 180.0});
  EXPECT_THROW(runtime->play(object, "Walk"), relume::Error);

  std::ifstream meta_file(folder / "sprite.json");
  const nlohmann::json meta = nlohmann::json::parse(meta_file);
  const double ox = meta["origin"][0], oy = meta["origin"][1];
  // The diffuse layer of (frame, facing), as the image the object must show.
  auto stored = [&](uint32_t frame, double facing) {
    for (const auto& v : meta["views"])
      if (v["frame"] == frame && std::abs(double(v["facing_deg"]) - facing) < 1e-6)
        return relume::read_png_file(folder / std::string(v["layers"]["diffuse"]["file"]));
    throw std::runtime_error("no such view");
  };
  // Opaque texels that differ from the frame shown must not be there; count those that match.
  auto check_frame = [&](uint32_t frame, const std::string& when) {
    runtime->draw();
    const relume::Image image = runtime->read_image();
    const relume::CpuImage want = stored(frame, 180.0);
    const int x0 = int(image.width / 2 - std::lround(ox)), y0 = int(image.height / 2 - std::lround(oy));
    size_t opaque = 0, wrong = 0;
    for (uint32_t y = 0; y < want.height; ++y)
      for (uint32_t x = 0; x < want.width; ++x) {
        if (want.u8(x, y, 3) != 255) continue;
        ++opaque;
        const Rgba got = at(image, uint32_t(x0 + int(x)), uint32_t(y0 + int(y)));
        wrong += std::abs(got.r - want.u8(x, y, 0)) > 1 || std::abs(got.g - want.u8(x, y, 1)) > 1 ||
                 std::abs(got.b - want.u8(x, y, 2)) > 1;
      }
    EXPECT_GT(opaque, 200u) << when;
    EXPECT_LE(wrong, opaque / 100) << when << ": " << wrong << " of " << opaque << " opaque pixels are not frame " << frame;
  };

  check_frame(0, "the rest pose (an animated-only sprite rests on frame 0)");
  runtime->play(object, anim.name);
  check_frame(0, "t = 0");
  runtime->update(1.25);  // 2 fps: frame 2
  check_frame(2, "t = 1.25 s");
  runtime->update(2.5);  // t = 3.75: frame 7
  check_frame(7, "t = 3.75 s");
  runtime->update(0.25);  // t = 4.0 wraps to frame 0
  check_frame(0, "t = 4 s, looping");
  runtime->play(object, anim.name, {.speed = 2.0, .loop = false, .start_s = 1.0});
  check_frame(2, "restarted at 1 s");
  runtime->update(1.0);  // 2x speed: t = 3.0, frame 6
  check_frame(6, "t = 3 s at double speed");
  runtime->update(10.0);  // held on the last frame
  check_frame(7, "past the end, not looping");
  runtime->set_animation_time(object, 0.6);
  check_frame(1, "clock set to 0.6 s");
  // The frames really differ (a test that cannot fail otherwise).
  const relume::CpuImage f1 = stored(1, 180.0), f7 = stored(7, 180.0);
  EXPECT_NE(f1.pixels, f7.pixels);
  runtime->stop(object);
  check_frame(0, "stopped");
}

// A scene whose object plays the animation: `relume render` (SceneRuntime) at frame n and the API after
// load_scene and update(n / fps) draw the same bytes, and the frames differ over time.
TEST_F(ApiTest, SceneAnimationsPlayTheSameInTheCliAndTheApi) {
  const std::filesystem::path dir = std::filesystem::path(RELUME_API_TEST_CLI_MAP).parent_path() / "anim-scene";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    std::ofstream scene(dir / "scene.json");
    scene << R"({"format": "relume-scene", "version": 1,
      "view": {"angle_deg": 30, "center": [0, 0], "zoom": 1},
      "output": {"width": 96, "height": 96, "background": [0.1, 0.1, 0.1], "fps": 4},
      "sprites": [{"name": "box", "path": ")" << RELUME_API_TEST_ANIMATED << R"("}],
      "objects": [{"sprite": "box", "position": [0, 0, 0], "rotation_deg": 180,
                   "animation": {"name": "animation0", "speed": 1.5, "start_s": 0.5}}],
      "lights": {"ambient": [0.3, 0.3, 0.3], "directional": [{"direction": [1, -1, 2], "color": [1, 1, 1]}]}})";
  }
  const std::string render = std::string(RELUME_CLI) + " render " + (dir / "scene.json").string() + " --out " +
                             (dir / "cli.png").string() + " --frames 3 --quiet > /dev/null";
  ASSERT_EQ(std::system(render.c_str()), 0) << render;

  runtime = std::make_unique<relume::Runtime>(headless(96, 96));
  runtime->load_scene(dir / "scene.json");
  std::vector<uint8_t> previous;
  for (uint32_t frame = 0; frame < 3; ++frame) {
    if (frame) runtime->update(0.25);  // the scene's fps is 4
    runtime->draw();
    const relume::Image image = runtime->read_image();
    // The CLI compresses sequences faster (other PNG bytes): compare the pixels.
    const std::filesystem::path cli = dir / ("cli-000" + std::to_string(frame) + ".png");
    const relume::CpuImage theirs = relume::read_png_file(cli);
    ASSERT_EQ(theirs.width * theirs.height * theirs.channels, image.rgba.size()) << cli;
    EXPECT_TRUE(std::equal(image.rgba.begin(), image.rgba.end(), theirs.pixels.begin(),
                           [](uint8_t a, std::byte b) { return a == uint8_t(b); }))
        << "frame " << frame << " differs from " << cli;
    // Clock 0.5 + 1.5 t at 2 fps: frames 1, 1 (t = 0.25: clock 0.875), 2 (clock 1.25).
    if (frame == 2) {
      EXPECT_NE(image.rgba, previous) << "the animation moved on by frame 2";
    }
    previous = image.rgba;
  }
}

// Shadows through the API: a light switched to cast shadows darkens part of the map and nothing else
// changes; the ninth shadow-casting light is refused.
TEST_F(ApiTest, LightsCastShadowsWhenAsked) {
  runtime = std::make_unique<relume::Runtime>(headless(320, 240));
  relume::Runtime::SceneContents map = runtime->load_scene(kSeed / "maps/testMap.yaml");
  runtime->draw();
  const relume::Image lit = runtime->read_image();
  for (relume::LightHandle h : map.lights) runtime->set_light_shadows(h, true);
  EXPECT_EQ(runtime->draw().shadowed_lights, map.lights.size());
  const relume::Image shadowed = runtime->read_image();
  size_t darker = 0, brighter = 0;
  for (size_t i = 0; i < lit.rgba.size(); ++i) {
    darker += shadowed.rgba[i] + 8 < lit.rgba[i];
    brighter += shadowed.rgba[i] > lit.rgba[i] + 1;
  }
  EXPECT_GT(darker, 2000u) << "the map's walls cast no shadow";
  EXPECT_EQ(brighter, 0u) << "a shadow can only take light away";
  for (relume::LightHandle h : map.lights) runtime->set_light_shadows(h, false);
  runtime->draw();
  EXPECT_EQ(runtime->read_image().rgba, lit.rgba) << "shadows off draws the frame as before";

  std::vector<relume::LightHandle> casting;
  for (int i = 0; i < 8; ++i)
    casting.push_back(runtime->create_light(relume::PointLightDesc{.position = {double(i), 0, 50}, .shadows = true}));
  EXPECT_THROW(runtime->create_light(relume::PointLightDesc{.shadows = true}), relume::Error);
  EXPECT_THROW(runtime->set_light_shadows(map.lights.front(), true), relume::Error);
  runtime->destroy_light(casting.back());
  runtime->set_light_shadows(map.lights.front(), true);  // room again
}

// The paper's map through load_scene draws exactly what `relume render` draws of it (the CLI's image is
// written by the fixture Api.RenderMapWithCli).
TEST_F(ApiTest, LoadSceneDrawsWhatTheCliRenders) {
  const std::string cli_png = RELUME_API_TEST_CLI_MAP;
  ASSERT_TRUE(std::filesystem::exists(cli_png)) << cli_png << ": run through ctest (its fixture renders the map)";
  runtime = std::make_unique<relume::Runtime>(headless(320, 240));
  relume::Runtime::SceneContents contents = runtime->load_scene(kSeed / "maps/testMap.yaml");
  EXPECT_GT(contents.objects.size(), 70u);
  EXPECT_GT(contents.lights.size(), 0u);
  relume::FrameInfo info = runtime->draw();
  EXPECT_EQ(info.objects_drawn + info.objects_culled, contents.objects.size());
  relume::Image image = runtime->read_image();
  const std::filesystem::path ours = std::filesystem::path(cli_png).parent_path() / "api-map.png";
  relume::write_png(ours, image);
  // Byte-compare the decoded pixels through the CLI's own image check (same PNG writer, same options).
  const std::string command = "cmp -s " + ours.string() + " " + cli_png;
  EXPECT_EQ(std::system(command.c_str()), 0) << ours << " differs from " << cli_png;
}

}  // namespace
