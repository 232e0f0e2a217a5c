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
};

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
  VkExtent2D framebuffer_extent() const;
  // True once after the framebuffer changed size (the swapchain must be rebuilt).
  bool take_resized();
  void set_size(uint32_t width, uint32_t height);
  void set_title(const std::string& title);

 private:
  static void on_framebuffer_size(GLFWwindow* window, int width, int height);
  GLFWwindow* window_ = nullptr;
  bool resized_ = false;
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
