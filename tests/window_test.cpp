// The windowed platform under a real X server (ctest runs this binary under xvfb-run): frames are
// presented, a resize rebuilds the swapchain (a burst of them, against out-of-date swapchains), minimising and
// restoring keeps it going, and a screenshot of the presented image shows the pattern.
#include <gtest/gtest.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "engine/gpu/context.h"
#include "engine/platform/swapchain.h"
#include "engine/platform/window.h"
#include "tests/support/test_pattern.h"

namespace relume::test {
namespace {

TEST(Window, PresentsResizesAndCaptures) {
  gpu::Instance instance({.validation = true, .extensions = platform::Window::required_instance_extensions()});
  {
    platform::Window window({.title = "relume window test", .width = 320, .height = 200});
    platform::Surface surface(instance.get(), window);
    gpu::Device device(instance, {.present_surface = surface.get()});
    platform::Swapchain swapchain(device, surface.get(), window);
    testing::TestPattern pattern(device, swapchain.format());
    auto draw = [&] {
      window.poll_events();
      return swapchain.draw([&](VkCommandBuffer cmd, const gpu::FrameTarget& frame) { pattern.record(cmd, frame, 0); });
    };

    int presented = 0;
    for (int i = 0; i < 5; ++i) presented += draw() == platform::FrameResult::presented;
    EXPECT_EQ(presented, 5);
    EXPECT_EQ(swapchain.extent().width, 320u);
    uint32_t builds = swapchain.rebuild_count();

    window.set_size(400, 240);
    for (int i = 0; i < 200 && swapchain.extent().width != 400; ++i) {
      draw();
      window.wait_events(0.01);
    }
    EXPECT_EQ(swapchain.extent().width, 400u);
    EXPECT_EQ(swapchain.extent().height, 240u);
    EXPECT_GT(swapchain.rebuild_count(), builds);

    // A burst of resizes without waiting for the server: acquires and presents may meet swapchains that are
    // out of date or suboptimal; every frame either presents or is skipped, none fails.
    for (uint32_t i = 0; i < 24; ++i) {
      window.set_size(300 + 7 * i, 200 + 3 * (i % 5));
      EXPECT_NO_THROW(draw()) << "resize " << i;
    }
    window.set_size(400, 240);
    for (int i = 0; i < 200 && swapchain.extent().width != 400; ++i) {
      draw();
      window.wait_events(0.01);
    }
    EXPECT_EQ(swapchain.extent().width, 400u);
    // Minimised (without a window manager the window is unmapped) and restored: frames go on.
    glfwIconifyWindow(window.handle());
    for (int i = 0; i < 5; ++i) EXPECT_NO_THROW(draw()) << "minimised frame " << i;
    glfwRestoreWindow(window.handle());
    int after_restore = 0;
    for (int i = 0; i < 50 && after_restore < 3; ++i) {
      after_restore += draw() == platform::FrameResult::presented;
      window.wait_events(0.01);
    }
    EXPECT_EQ(after_restore, 3);

    swapchain.request_capture();
    for (int i = 0; i < 20 && draw() != platform::FrameResult::presented; ++i) {
    }
    std::optional<CpuImage> shot = swapchain.take_capture();
    ASSERT_TRUE(shot.has_value()) << "the surface should allow TRANSFER_SRC on lavapipe";
    EXPECT_EQ(shot->width, 400u);
    // Top-left is the white bar at 0.75, sRGB-encoded by the swapchain format: about 225.
    EXPECT_NEAR(shot->u8(2, 2, 0), 225, 2);
    EXPECT_NEAR(shot->u8(2, 2, 1), 225, 2);
    // The yellow bar has no blue.
    EXPECT_EQ(shot->u8(400 / 8 + 5, 2, 2), 0);
    device.wait_idle();
  }
  EXPECT_EQ(instance.validation_counts().total(), 0u);
}

}  // namespace
}  // namespace relume::test
