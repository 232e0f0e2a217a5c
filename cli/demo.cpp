#include <chrono>
#include <cstdio>
#include <filesystem>

#include "cli/commands.h"
#include "engine/demo/test_pattern.h"
#include "engine/gpu/context.h"
#include "engine/gpu/target.h"
#include "engine/platform/swapchain.h"
#include "engine/platform/window.h"

namespace relume::cli {

namespace {

int run_headless(const GlobalOptions& global, const DemoOptions& options) {
  gpu::Instance instance({.validation = global.validation});
  gpu::Device device(instance, {.request = global.device});
  gpu::OffscreenTarget target(device, {.width = options.width, .height = options.height,
                                       .color_format = VK_FORMAT_R8G8B8A8_SRGB});
  demo::TestPattern pattern(device, VK_FORMAT_R8G8B8A8_SRGB);
  target.render([&](VkCommandBuffer cmd, const gpu::FrameTarget& frame) { pattern.record(cmd, frame, 0.0f); });
  CpuImage image = target.read_color();

  if (options.out.has_parent_path()) std::filesystem::create_directories(options.out.parent_path());
  write_image_file(options.out, image);
  std::printf("%s\n", options.out.string().c_str());
  std::fprintf(stderr, "rendered %ux%u on %s\n", options.width, options.height, device.info().name.c_str());
  return report_validation(instance);
}

int run_windowed(const GlobalOptions& global, const DemoOptions& options) {
  gpu::Instance instance({.validation = global.validation,
                          .extensions = platform::Window::required_instance_extensions()});
  platform::Window window({.title = "relume demo", .width = options.width, .height = options.height});
  platform::Surface surface(instance.get(), window);
  gpu::Device device(instance, {.request = global.device, .present_surface = surface.get()});
  platform::Swapchain swapchain(device, surface.get(), window);
  demo::TestPattern pattern(device, swapchain.format());

  auto start = std::chrono::steady_clock::now();
  uint64_t frames = 0;
  while (!window.should_close() && (options.frames == 0 || frames < options.frames)) {
    window.poll_events();
    if (!options.screenshot.empty() && options.frames && frames + 1 == options.frames) swapchain.request_capture();
    float time = std::chrono::duration<float>(std::chrono::steady_clock::now() - start).count();
    auto result = swapchain.draw([&](VkCommandBuffer cmd, const gpu::FrameTarget& frame) {
      pattern.record(cmd, frame, time);
    });
    if (result == platform::FrameResult::skipped) {
      window.wait_events(0.05);  // minimised: sleep instead of spinning
      continue;
    }
    ++frames;
  }
  device.wait_idle();
  if (!options.screenshot.empty()) {
    std::optional<CpuImage> shot = swapchain.take_capture();
    if (!shot) {
      std::fprintf(stderr, "relume: no screenshot was captured (the surface does not allow copies, or --frames is 0)\n");
      return kGpuError;
    }
    if (options.screenshot.has_parent_path()) std::filesystem::create_directories(options.screenshot.parent_path());
    write_image_file(options.screenshot, *shot);
    std::printf("%s\n", options.screenshot.string().c_str());
  }
  std::fprintf(stderr, "presented %llu frames, swapchain built %u times, on %s\n",
               (unsigned long long)swapchain.frames_presented(), swapchain.rebuild_count(), device.info().name.c_str());
  return report_validation(instance);
}

}  // namespace

int run_demo(const GlobalOptions& global, const DemoOptions& options) {
  return options.window ? run_windowed(global, options) : run_headless(global, options);
}

}  // namespace relume::cli
