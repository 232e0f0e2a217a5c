#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "engine/gpu/error.h"
#include "engine/image/cpu_image.h"
#include "engine/scene/scene.h"
#include "engine/sprite/sprite_meta.h"

int main(int argc, char** argv) {
  using namespace relume::cli;
  CLI::App app{"Relume: real 3D lighting for 2D games (pre-rendered sprites lit on the GPU)", "relume"};
  app.set_version_flag("--version", std::string("relume ") + RELUME_VERSION);
  app.require_subcommand(1);

  GlobalOptions global;
  app.add_flag("--validation", global.validation,
               "Enable the Khronos validation layers (also RELUME_VALIDATION=1); a missing layer is an error");
  app.add_option("--device", global.device,
                 "Vulkan device to use: its index in `relume info` or part of its name (also RELUME_DEVICE)");

  app.add_subcommand("info", "List the Vulkan devices, the one chosen and why, its driver and limits");

  DemoOptions demo;
  CLI::App* demo_cmd = app.add_subcommand(
      "demo", "Generate models, pre-render them, light an isometric scene: PNG + frames, and the viewer if there is a display");
  demo_cmd->add_option("--out", demo.out, "PNG file to write")->capture_default_str();
  demo_cmd->add_option("--width", demo.width, "Image width in pixels")->capture_default_str()->check(CLI::Range(1, 16384));
  demo_cmd->add_option("--height", demo.height, "Image height in pixels")->capture_default_str()->check(CLI::Range(1, 16384));
  demo_cmd->add_flag("--window", demo.window, "Open the viewer afterwards even if DISPLAY is not set");
  demo_cmd->add_flag("--no-window", demo.no_window, "Never open the viewer (headless output only)");
  demo_cmd->add_option("--frames", demo.frames, "Viewer: close after this many frames (0 = when closed)");
  demo_cmd->add_option("--screenshot", demo.screenshot, "Viewer: save the last frame shown to this PNG");
  demo_cmd->add_option("--sequence", demo.sequence, "Frames of moving lights written beside the PNG (demo/frames/)")
      ->capture_default_str();

  RenderOptions render;
  CLI::App* render_cmd = app.add_subcommand(
      "render", "Render a scene (JSON, or the paper's map .yaml) headless to PNG files, on lavapipe or a GPU");
  render_cmd->add_option("scene", render.scene, "Scene file (docs/SCENE_FORMAT.md) or the paper's testMap.yaml")
      ->required();
  render_cmd->add_option("--out", render.out, "PNG file; with --frames N > 1, frames go to <stem>-NNNN.png")
      ->capture_default_str();
  render_cmd->add_option("--frames", render.frames, "Number of frames (lights move with time = frame / fps)")
      ->capture_default_str()->check(CLI::Range(1u, 100000u));
  render_cmd->add_option("--first-frame", render.first_frame, "Number of the first frame")->capture_default_str();
  render_cmd->add_option("--object-path", render.object_path,
                         "Per-object data: push (push constants) or instance (an instance buffer)")
      ->capture_default_str()->check(CLI::IsMember({"push", "instance"}));
  render_cmd->add_option("--width", render.width, "Override the scene's output width")->check(CLI::Range(1, 16384));
  render_cmd->add_option("--height", render.height, "Override the scene's output height")->check(CLI::Range(1, 16384));

  ViewOptions view;
  CLI::App* view_cmd = app.add_subcommand(
      "view", "Show a scene in a window: pan, zoom, drag/add/remove lights, toggle features (keys: see the window)");
  view_cmd->add_option("scene", view.scene, "Scene file (docs/SCENE_FORMAT.md) or the paper's testMap.yaml")
      ->required();
  view_cmd->add_option("--width", view.width, "Window width (default: the scene's output width)")
      ->check(CLI::Range(1, 16384));
  view_cmd->add_option("--height", view.height, "Window height (default: the scene's output height)")
      ->check(CLI::Range(1, 16384));
  view_cmd->add_option("--frames", view.frames, "Close after this many frames (0 = when the window is closed)")
      ->capture_default_str();
  view_cmd->add_option("--screenshot", view.screenshot, "Save the last frame shown to this PNG (needs --frames)");
  view_cmd->add_option("--object-path", view.object_path, "Per-object data at start: push or instance (O toggles)")
      ->capture_default_str()->check(CLI::IsMember({"push", "instance"}));
  view_cmd->add_flag("--paused", view.paused, "Start with the lights stopped at t = 0 (P toggles)");

  PrerenderCommand prerender;
  add_prerender_command(app, prerender);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? kOk : kUsage;
  }

  try {
    if (app.got_subcommand("info")) return run_info(global);
    if (app.got_subcommand("demo")) return run_demo(global, demo);
    if (app.got_subcommand("prerender")) return run_prerender(global, prerender);
    if (app.got_subcommand("render")) return run_render(global, render);
    if (app.got_subcommand("view")) return run_view(global, view);
  } catch (const relume::prerender::UsageError& e) {
    std::fprintf(stderr, "relume: %s\n", e.what());
    return kUsage;
  } catch (const relume::prerender::ModelError& e) {
    std::fprintf(stderr, "relume: %s\n", e.what());
    return kBadInput;
  } catch (const relume::scene::SceneFormatError& e) {
    std::fprintf(stderr, "relume: %s\n", e.what());
    return kBadInput;
  } catch (const relume::sprite::SpriteFormatError& e) {
    std::fprintf(stderr, "relume: %s\n", e.what());
    return kBadInput;
  } catch (const relume::runtime::ViewAngleMismatch& e) {
    std::fprintf(stderr, "relume: %s\n", e.what());
    return kBadInput;
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "relume: %s\n", e.what());
    return kBadInput;
  } catch (const relume::gpu::VulkanError& e) {
    std::fprintf(stderr, "relume: GPU error: %s\n", e.what());
    return kGpuError;
  } catch (const relume::ImageFileError& e) {
    std::fprintf(stderr, "relume: %s\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "relume: %s\n", e.what());
    return kGpuError;
  }
  return kUsage;
}
