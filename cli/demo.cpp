// `relume demo`: everything from nothing. Generates glTF tiles and props in code, pre-renders them with
// the same code as `relume prerender`, lays out an isometric map with props and moving lights, renders
// it headless to out/demo.png plus a short frame sequence, and opens the viewer when a display exists.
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
#include "prerender/procedural/demo_models.h"

namespace relume::cli {

namespace {

namespace fs = std::filesystem;

// The demo's map, laid out on the world grid of map cells (engine/scene/paper_map.h): every cell whose
// projection falls on the screen gets a ground tile; a raised plateau with ramps down one side; props.
scene::Scene demo_scene(uint32_t width, uint32_t height) {
  scene::Scene s;
  s.output = {width, height, {0.015, 0.02, 0.04}, 12.0};
  s.lighting = {scene::LightingModel::extended, 1.1, scene::ToneMap::aces_fitted, true};
  for (const prerender::DemoModel& m : prerender::demo_model_list()) s.sprites.push_back({m.name, "sprites/" + m.name});

  const double cell = scene::kPaperCellWorld, level = scene::kPaperTileHeightWorld, top = scene::kPaperTileTopWorld;
  auto at = [&](int x, int y, int l) { return glm::dvec3(x * cell, y * cell, l * level); };
  // Cells projecting inside the screen (plus a margin), at zoom 1 around the origin.
  const double half_w = width / 2.0 + 128.0, half_h = height / 2.0 + 96.0;
  const int reach = int(std::ceil((half_w + 2.0 * half_h) / cell)) + 2;
  auto plateau = [](int x, int y) { return x >= -2 && x <= 0 && y >= -1 && y <= 2; };
  auto ramp = [](int x, int y) { return x == 1 && y >= -1 && y <= 2; };
  for (int x = -reach; x <= reach; ++x)
    for (int y = -reach; y <= reach; ++y) {
      glm::dvec2 p = view::project(prerender::kDemoViewAngleDeg, at(x, y, 0));
      if (std::abs(p.x) > half_w || std::abs(p.y) > half_h) continue;
      s.objects.push_back({"tile-flat", at(x, y, 0), 0.0, {}});
      if (plateau(x, y)) s.objects.push_back({"tile-flat", at(x, y, 1), 0.0, {}});
      if (ramp(x, y)) s.objects.push_back({"tile-slope-se", at(x, y, 1), 0.0, {}});
    }
  // Props stand on the top face of the tile below them; rotations pick different facings.
  struct Prop {
    const char* sprite;
    int x, y, level;
    double rotation;
  };
  const Prop props[] = {{"pillar", -2, -1, 1, 0.0}, {"pillar", 0, 2, 1, 0.0},  {"sphere", -1, 0, 1, 30.0},
                        {"ring", -1, 2, 1, 45.0},   {"crate", 2, -2, 0, 20.0}, {"crate", 3, -2, 0, 70.0},
                        {"sphere", -3, -3, 0, 0.0}, {"pillar", 3, 3, 0, 0.0},  {"ring", 2, 4, 0, 100.0},
                        {"crate", -4, 1, 0, 135.0}, {"pillar", -3, 4, 0, 0.0}, {"sphere", 4, 0, 0, 0.0}};
  for (const Prop& p : props)
    s.objects.push_back({p.sprite, at(p.x, p.y, p.level) + glm::dvec3(0.0, 0.0, top), p.rotation, {}});

  // Night: a dim blue moon, warm and cool lamps circling the plateau, one sweeping spot light. The spot
  // and the orange lamp cast shadows (props and the plateau shadow the ground), the rest do not: each
  // shadow-casting light marches a ray per lit pixel.
  s.lights.ambient = {0.02, 0.025, 0.045};
  s.lights.directional.push_back({{-0.5, -1.0, 1.4}, {0.45, 0.55, 0.8}, 0.12, {}});
  const glm::dvec3 colours[] = {{1.0, 0.55, 0.25}, {0.3, 0.6, 1.0}, {1.0, 0.85, 0.5},
                                {0.5, 1.0, 0.6},   {1.0, 0.4, 0.7}, {0.9, 0.9, 1.0}};
  for (int i = 0; i < 6; ++i) {
    scene::ScenePointLight l;
    l.color = colours[i];
    l.falloff = scene::Falloff::inverse_square;
    l.k = 0.0004;
    l.range = 300.0;
    l.intensity = 2.2;
    l.orbit =
        scene::LightOrbit{{-0.5 * cell, 0.5 * cell, 70.0 + 12.0 * (i % 3)}, 110.0 + 45.0 * i, 6.0 + 2.0 * i, 60.0 * i};
    l.position = scene::orbit_position(*l.orbit, 0.0);
    if (i == 0) l.shadow = scene::SceneShadow{4.0};
    s.lights.point.push_back(l);
  }
  scene::SceneSpotLight spot;
  spot.color = {1.0, 0.95, 0.85};
  spot.falloff = scene::Falloff::inverse_square;
  spot.k = 0.00002;
  spot.range = 600.0;
  spot.intensity = 3.0;
  spot.inner_deg = 10.0;
  spot.outer_deg = 18.0;
  spot.direction = {0.0, 0.0, -1.0};
  spot.orbit = scene::LightOrbit{{0.0, 0.0, 320.0}, 220.0, 10.0, 0.0};
  spot.position = scene::orbit_position(*spot.orbit, 0.0);
  spot.shadow = scene::SceneShadow{8.0};
  s.lights.spot.push_back(spot);
  return s;
}

bool display_present() { return std::getenv("DISPLAY") || std::getenv("WAYLAND_DISPLAY"); }

}  // namespace

void add_demo_command(CLI::App& app, DemoOptions& demo) {
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "Generate models, pre-render them, light an isometric scene: PNG + frames, and the viewer if there is a display");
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
    // Tiles keep hard edges so neighbours meet without seams; props get smooth (translucent) silhouettes,
    // which the runtime's forward pass blends.
    p.supersample = m.facings > 1 ? 3 : 1;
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
