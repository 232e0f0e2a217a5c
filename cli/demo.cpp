// `relume demo`: everything from nothing. Generates the village's glTF models and textures in code
// (prerender/procedural/), pre-renders them with the same code as `relume prerender`, lays out and
// lights the village (a walking villager, a day's light, flickering flames, shadows), renders it headless
// to out/demo.png (dusk) plus a day of frames, and opens the viewer when a display exists.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "cli/output_guard.h"
#include "cli/progress.h"
#include "engine/gpu/context.h"
#include "engine/platform/host_memory.h"
#include "engine/runtime/scene_runtime.h"
#include "engine/scene/paper_map.h"
#include "engine/scene/scene.h"
#include "engine/view/dimetric.h"
#include "prerender/procedural/demo_character.h"
#include "prerender/procedural/demo_models.h"

namespace relume::cli {

namespace {

namespace fs = std::filesystem;

// The demo's village, laid out on the world grid of map cells (engine/scene/paper_map.h), in cell
// coordinates (x, y) and stack levels: a cottage with a cobbled yard and a well before its door, a dirt
// lane down to a raised meadow reached by a ramp and by stairs, a walled garden, trees, torches and
// lamps; every other cell on screen is grass. A villager walks from the door to the meadow and back.
// One cycle of the light takes kDayS seconds: dusk at t = 0 (the still), night, dawn, day, dusk again.
constexpr double kDayS = 12.0;

scene::Scene demo_scene(uint32_t width, uint32_t height) {
  scene::Scene s;
  s.output = {width, height, {0.02, 0.025, 0.045}, 12.0 / kDayS};  // the 12-frame sequence spans a day
  // Shadow rays reach 200 px: a low sun's long rays are marched in at most 32 steps, and a shorter
  // reach keeps the steps small enough for a torch's pole to shadow without gaps.
  s.lighting = {scene::LightingModel::extended, 1.0, scene::ToneMap::aces_fitted, true, {40.0, 200.0}};
  for (const prerender::DemoModel& m : prerender::demo_model_list()) s.sprites.push_back({m.name, "sprites/" + m.name});

  const double cell = scene::kPaperCellWorld, level = scene::kPaperTileHeightWorld, top = scene::kPaperTileTopWorld;
  auto tile_at = [&](double x, double y, double l) { return glm::dvec3(x * cell, y * cell, l * level); };
  // Where something standing on the ground of level l at (x, y) has its origin.
  auto ground = [&](double x, double y, double l) { return tile_at(x, y, l) + glm::dvec3(0.0, 0.0, top); };
  auto place = [&](const char* sprite, glm::dvec3 at, double rotation = 0.0) {
    s.objects.push_back({sprite, at, rotation, std::nullopt});
  };

  // Ground: what each cell of level 0 is, and the meadow raised a level (x 3..5, y -2..1) with a ramp
  // up from the lane on its -X side (x = 2) and stairs down from its front (y = -3).
  auto house_cell = [](int x, int y) { return (x == -1 || x == 0) && (y == 3 || y == 4); };
  auto yard = [](int x, int y) { return x >= -3 && x <= 2 && y >= 0 && y <= 2; };
  auto lane = [](int x, int y) {
    return (x == 0 && y == -1) || (x == 1 && y == -1) || (x == 0 && y == -2) || (x == -1 && y == -3) ||
           (x == 0 && y == -3) || (x == -1 && y == -4);
  };
  auto meadow = [](int x, int y) { return x >= 3 && x <= 5 && y >= -2 && y <= 1; };
  auto ramp = [](int x, int y) { return x == 2 && (y == -1 || y == 0); };
  auto stairs = [](int x, int y) { return x == 4 && y == -3; };
  const double half_w = width / 2.0 + 128.0, half_h = height / 2.0 + 160.0;
  const int reach = int(std::ceil((half_w + 2.0 * half_h) / cell)) + 2;
  for (int x = -reach; x <= reach; ++x)
    for (int y = -reach; y <= reach; ++y) {
      glm::dvec2 p = view::project(prerender::kDemoViewAngleDeg, tile_at(x, y, 0));
      if (std::abs(p.x) > half_w || std::abs(p.y) > half_h) continue;
      const char* floor = yard(x, y) || house_cell(x, y) ? "tile-cobble" : lane(x, y) ? "tile-dirt" : "tile-flat";
      place(floor, tile_at(x, y, 0));
      if (meadow(x, y)) place("tile-flat", tile_at(x, y, 1));
      if (ramp(x, y)) place("tile-slope-nw", tile_at(x, y, 1));
      if (stairs(x, y)) place("tile-stairs-sw", tile_at(x, y, 1));
    }

  // The cottage (two cells square, its door facing -Y onto the yard) and what stands around it.
  place("house", ground(-0.5, 3.5, 0));
  place("well", ground(-2.0, 1.0, 0));
  place("barrel", ground(1.05, 3.0, 0));
  place("barrel", ground(1.35, 3.45, 0));
  place("crate", ground(1.2, 4.1, 0), 15.0);
  place("crate", ground(-2.1, 3.1, 0), 60.0);
  place("barrel", ground(-2.3, 2.3, 0));
  place("crate", ground(1.7, 1.9, 0), 30.0);
  // A walled garden west of the yard: stone walls on its edges, a gap toward the lane.
  for (int x = -7; x <= -4; ++x) {
    place("wall", ground(x, -0.5, 0));
    if (x != -5) place("wall", ground(x, -4.5, 0));
  }
  for (int y = -4; y <= -1; ++y) {
    place("wall", ground(-3.5, y, 0), 90.0);
    place("wall", ground(-7.5, y, 0), 90.0);
  }
  place("tree", ground(-5.5, -2.0, 0), 0.0);
  place("tree", ground(-6.6, -3.6, 0), 90.0);
  place("bush", ground(-4.4, -1.3, 0), 0.0);
  place("bush", ground(-4.2, -3.8, 0), 180.0);
  place("bush", ground(-6.8, -1.2, 0), 270.0);
  // On the meadow.
  place("tree", ground(4.6, 0.7, 1), 180.0);
  place("bush", ground(3.3, 0.9, 1), 90.0);
  place("crate", ground(5.2, -1.6, 1), 10.0);
  place("barrel", ground(5.3, -0.9, 1));
  // Trees round the edge of the village.
  const double trees[][3] = {{-4.5, 5.0, 0},  {-6.0, 2.5, 90}, {3.5, 5.5, 180}, {5.5, 3.8, 270}, {-2.5, -6.5, 90},
                             {4.5, -6.0, 0},  {7.5, 1.0, 180}, {-9.0, 0.5, 270}, {1.5, 7.5, 90},  {-1.0, -8.5, 0},
                             {7.0, -3.5, 90}, {-8.0, 5.5, 0}, {2.5, -5.5, 270}};
  for (const auto& t : trees) place("tree", ground(t[0], t[1], 0), t[2]);
  const double bushes[][3] = {{2.6, 3.2, 0}, {-3.4, 4.6, 90}, {1.8, -4.4, 180}, {6.2, 0.2, 270}, {-1.8, -5.2, 0}};
  for (const auto& b : bushes) place("bush", ground(b[0], b[1], 0), b[2]);

  // Light sources: torches by the door, along the lane and on the meadow; lamps at the yard's corners.
  struct Flame {
    double x, y, l;
    bool lamp;
  };
  const Flame flames[] = {{0.55, 2.35, 0, false}, {-1.55, 2.35, 0, false}, {-0.45, -1.6, 0, false},
                          {1.6, -1.55, 0, false}, {3.4, -1.6, 1, false},   {2.6, 2.6, 0, true},
                          {-3.4, -0.35, 0, true}};

  // The villager: out of the door, across the yard, down the lane, up the ramp onto the meadow and back.
  scene::SceneObject walker{"walker", {}, 0.0, std::nullopt};
  walker.path = scene::ObjectPath{{ground(-0.5, 2.2, 0), ground(-0.2, 0.3, 0), ground(0.6, -1.0, 0),
                                   ground(1.5, -0.6, 0), ground(2.5, -0.6, 1), ground(3.6, -0.4, 1),
                                   ground(4.2, -1.4, 1)},
                                  55.0,
                                  false,
                                  0.0,
                                  true};
  walker.position = scene::path_placement(*walker.path, 0.0).position;
  walker.animation = scene::SceneAnimation{prerender::kDemoCharacterWalk, 1.0, true, 0.0};
  s.objects.push_back(walker);

  // The sky: one directional light whose keys turn dusk into night, dawn and day, casting shadows;
  // the ambient follows it. Flames are lit at dusk, burn through the night and go out in the morning.
  s.lights.ambient = {0.10, 0.12, 0.17};
  s.lights.ambient_timeline = scene::LightTimeline{
      kDayS,
      {{0.0, 0.6, glm::dvec3(1.0, 0.75, 0.7), std::nullopt},
       {2.0, 0.55, glm::dvec3(0.9, 0.7, 0.8), std::nullopt},
       {3.2, 0.3, glm::dvec3(0.55, 0.7, 1.0), std::nullopt},
       {7.0, 0.3, glm::dvec3(0.55, 0.7, 1.0), std::nullopt},
       {8.5, 0.7, glm::dvec3(1.0, 0.8, 0.8), std::nullopt},
       {10.0, 1.1, glm::dvec3(1.0, 1.0, 1.0), std::nullopt}}};
  scene::SceneDirectionalLight sky;
  sky.color = {1.0, 1.0, 1.0};
  sky.shadow = scene::SceneShadow{3.0};
  sky.timeline = scene::LightTimeline{
      kDayS,
      {{0.0, 1.05, glm::dvec3(1.0, 0.5, 0.24), glm::dvec3(-0.85, -0.25, 0.55)},
       {2.0, 0.7, glm::dvec3(1.0, 0.36, 0.16), glm::dvec3(-0.95, -0.1, 0.12)},
       {3.2, 0.32, glm::dvec3(0.45, 0.6, 1.0), glm::dvec3(0.3, -0.6, 0.8)},
       {7.0, 0.32, glm::dvec3(0.45, 0.6, 1.0), glm::dvec3(0.5, -0.4, 0.8)},
       {8.5, 0.8, glm::dvec3(1.0, 0.6, 0.5), glm::dvec3(0.9, 0.2, 0.2)},
       {10.0, 1.7, glm::dvec3(1.0, 0.96, 0.9), glm::dvec3(0.35, -0.55, 1.0)}}};
  sky.direction = *scene::timeline_at(*sky.timeline, 0.0).direction;
  s.lights.directional.push_back(sky);
  const scene::LightTimeline lit_at_night{
      kDayS,
      {{0.0, 1.0, std::nullopt, std::nullopt},
       {2.0, 1.0, std::nullopt, std::nullopt},
       {7.5, 1.0, std::nullopt, std::nullopt},
       {9.0, 0.0, std::nullopt, std::nullopt},
       {11.0, 0.0, std::nullopt, std::nullopt}}};
  uint32_t seed = 1;
  for (const Flame& f : flames) {
    place(f.lamp ? "lamp" : "torch", ground(f.x, f.y, f.l));
    scene::ScenePointLight l;
    // A torch's light sits in front of its flame (toward the viewer, who looks along -x +y), so the
    // flame's visible side is the lit one; a lamp's is at the lantern's centre, inside the glass.
    const double toward_viewer = f.lamp ? 0.0 : 0.16 * prerender::kDemoPixelsPerUnit;
    l.position = ground(f.x, f.y, f.l) + glm::dvec3(toward_viewer, -toward_viewer,
                                                   (f.lamp ? 2.1 : 1.36) * prerender::kDemoPixelsPerUnit);
    l.color = f.lamp ? glm::dvec3(1.0, 0.78, 0.45) : glm::dvec3(1.0, 0.5, 0.18);
    l.falloff = scene::Falloff::inverse_square;
    l.k = f.lamp ? 0.0002 : 0.0003;
    l.range = f.lamp ? 320.0 : 260.0;
    l.intensity = 2.5;
    l.timeline = lit_at_night;
    l.flicker = scene::LightFlicker{f.lamp ? 0.06 : 0.35, f.lamp ? 2.0 : 5.0, seed++};
    if (f.lamp && f.y > 0.0) l.shadow = scene::SceneShadow{6.0};  // the yard lamp shadows the yard
    s.lights.point.push_back(l);
  }
  // Firelight inside the cottage, spilling out of the doorway.
  scene::ScenePointLight hearth;
  hearth.position = ground(-0.5, 3.4, 0) + glm::dvec3(0.0, 0.0, 40.0);
  hearth.color = {1.0, 0.45, 0.15};
  hearth.falloff = scene::Falloff::inverse_square;
  hearth.k = 0.0015;
  hearth.range = 220.0;
  hearth.intensity = 3.0;
  hearth.timeline = lit_at_night;
  hearth.flicker = scene::LightFlicker{0.25, 3.0, 99};
  s.lights.point.push_back(hearth);
  return s;
}

bool display_present() { return std::getenv("DISPLAY") || std::getenv("WAYLAND_DISPLAY"); }

}  // namespace

void add_demo_command(CLI::App& app, DemoOptions& demo) {
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "Generate a village's models, pre-render them, light it through a day: PNG + frames, and the viewer if there is a display");
  cmd->add_option("--out", demo.out, "PNG file to write; the models, sprites, scene and frames go to demo/ beside it")
      ->capture_default_str();
  cmd->add_option("--width", demo.width, "Image width in pixels")->capture_default_str()->check(CLI::Range(1, 16384));
  cmd->add_option("--height", demo.height, "Image height in pixels")
      ->capture_default_str()
      ->check(CLI::Range(1, 16384));
  cmd->add_flag("--window", demo.window, "Open the viewer afterwards even if DISPLAY is not set");
  cmd->add_flag("--no-window", demo.no_window, "Never open the viewer (headless output only)");
  cmd->add_option("--frames", demo.frames, "Viewer: close after this many frames (0 = when closed)");
  cmd->add_option("--screenshot", demo.screenshot, "Viewer: save the last frame shown to this PNG");
  cmd->add_option("--sequence", demo.sequence, "Frames of moving lights written beside the PNG (demo/frames/)")
      ->capture_default_str();
  add_output_flags(*cmd, demo.flags);
}

int run_demo(const GlobalOptions& global, const DemoOptions& options) {
  const fs::path work = options.out.parent_path() / "demo";
  // Everything the demo writes is checked before anything is: the still, the work folder (which holds
  // the frames) and the viewer's screenshot.
  check_output({.path = options.out, .kind = OutputKind::image_file, .force = options.flags.force});
  check_output({.path = work,
                .kind = OutputKind::demo_folder,
                .force = options.flags.force,
                .option = "--out (its demo/ folder)"});
  if (!options.screenshot.empty())
    check_output({.path = options.screenshot,
                  .kind = OutputKind::image_file,
                  .force = options.flags.force,
                  .option = "--screenshot"});

  gpu::Instance instance({.validation = global.validation, .message_prefix = command_prefix()});
  gpu::Device device(instance, {.request = global.device});
  platform::tune_allocator_for(device);
  runtime::check_frame_extent(gpu::image_limits(device.info()), {options.width, options.height},
                              kTargetTexelBytes, true, "--width/--height");
  ProgressReporter progress(command_prefix(), !options.flags.quiet);

  // 1. The folder's marker first, so a run that stops half way can be repeated; then the scene, as a JSON
  // file anyone can open with `relume render` / `relume view`.
  fs::create_directories(work);
  {
    std::ofstream marker(work / kDemoFolderMarker, std::ios::binary | std::ios::trunc);
    marker << "Written by relume demo: the next run of relume demo replaces what this folder holds.\n";
    if (!marker.flush()) throw Error(ErrorKind::io, (work / kDemoFolderMarker).string() + ": cannot be written");
  }
  const fs::path scene_file = work / "scene.json";
  scene::write_scene_json(demo_scene(options.width, options.height), scene_file);

  // 2. Models, written as glTF files and pre-rendered exactly as `relume prerender` would.
  auto start = std::chrono::steady_clock::now();
  const std::vector<prerender::DemoModel> list = prerender::demo_model_list();
  progress({"writing models", 0, list.size(), "models"});
  const std::vector<fs::path> models = prerender::write_demo_models(work / "models");
  progress({"writing models", list.size(), list.size(), "models"});
  progress({"pre-rendering", 0, list.size(), "models"});
  for (size_t i = 0; i < list.size(); ++i) {
    const prerender::DemoModel& m = list[i];
    prerender::PrerenderOptions p = prerender::demo_prerender_options(m, models[i], work / "sprites" / m.name);
    p.replace_file = options.flags.force;
    for (const std::string& warning : prerender::prerender_sprite(device, p).warnings)
      progress.warn(options.flags.no_warnings, m.name + ": " + warning);
    progress({"pre-rendering", i + 1, list.size(), "models"});
  }
  const double prerender_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // 3. Headless: the first frame to --out, a short sequence of moving lights beside it.
  runtime::SceneRuntime scene(device, scene_file);
  // One renderer for both (its pipelines are compiled once): frame 0 is also the still.
  std::vector<fs::path> frames;
  RenderJob job{
      .out = options.out, .frames = 1, .list_files = false, .statistics = false, .progress = progress.callback()};
  if (options.sequence) {
    job.out = work / "frames" / "frame.png";
    job.frames = options.sequence;
    job.still = options.out;
  }
  frames = render_frames(device, scene, job);
  if (!options.sequence) frames.clear();  // the one frame is the still itself
  progress.finish();
  std::printf("%s\n", options.out.string().c_str());
  if (!options.flags.quiet)
    std::fprintf(
        stderr,
        "%s: %zu models pre-rendered in %.1f s; scene %s (%zu objects, %zu lights); %zu frames in %s; "
        "on %s\n",
        command_prefix().c_str(), models.size(), prerender_s, scene_file.string().c_str(), scene.objects().size(),
        scene.scene().lights.directional.size() + scene.scene().lights.point.size() + scene.scene().lights.spot.size(),
        frames.size(), (work / "frames").string().c_str(), device.info().name.c_str());
  int rc = report_validation(instance);
  if (rc != kOk) return rc;

  // 4. The viewer, when there is a screen to show it on.
  if (options.window || (display_present() && !options.no_window)) {
    ViewOptions view;
    view.scene = scene_file;
    view.frames = options.frames;
    view.screenshot = options.screenshot;
    view.force = true;  // checked above, before anything was written
    return run_view(global, view);
  }
  return kOk;
}

}  // namespace relume::cli
