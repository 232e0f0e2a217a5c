// A GLFW window and its Vulkan surface: the interactive platform (headless is OffscreenTarget).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <vulkan/vulkan_core.h>

struct GLFWwindow;

namespace relume::platform {

struct WindowDesc {
  std::string title = "relume";
  uint32_t width = 1024;
  uint32_t height = 768;
  bool resizable = true;
  // A size larger than the monitor's work area (or than any window system takes: X11 sizes are
  // 16-bit, and a 65536-wide window dies in Xlib) opens at the largest size of the same aspect that fits.
  bool fit_to_screen = true;
};

// Losing the display (the X server quits) ends the process with exit code 3 and a message, not with
// Xlib's exit(1): `handler` (say, a prefixed message) runs first and must return. Process-wide.
void set_display_lost_handler(void (*handler)());

class Window {
 public:
  explicit Window(const WindowDesc& desc);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  // Instance extensions the window system needs (VK_KHR_surface and its platform extension).
  static std::vector<const char*> required_instance_extensions();

  GLFWwindow* handle() const { return window_; }
  bool should_close() const;
  void poll_events() const;
  void wait_events(double timeout_s) const;
  VkExtent2D framebuffer_extent() const;  // pixels
  VkExtent2D size() const;                // screen coordinates (set_size's units)
  // True once after the framebuffer changed size (the swapchain must be rebuilt).
  bool take_resized();
  void set_size(uint32_t width, uint32_t height);
  // Tells the window manager the largest size the window may take (what the device can draw).
  void set_max_size(uint32_t width, uint32_t height);
  // The size asked for when it was larger than the screen (fit_to_screen), else the size it opened at.
  VkExtent2D requested_size() const { return requested_; }
  VkExtent2D opened_size() const { return opened_; }
  void set_title(const std::string& title);

 private:
  static void on_framebuffer_size(GLFWwindow* window, int width, int height);
  GLFWwindow* window_ = nullptr;
  bool resized_ = false;
  VkExtent2D requested_{}, opened_{};
};

// The surface of a window, owned and destroyed with its instance.
class Surface {
 public:
  Surface(VkInstance instance, const Window& window);
  ~Surface();
  Surface(const Surface&) = delete;
  Surface& operator=(const Surface&) = delete;
  VkSurfaceKHR get() const { return surface_; }

 private:
  VkInstance instance_ = VK_NULL_HANDLE;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
};

}  // namespace relume::platform
