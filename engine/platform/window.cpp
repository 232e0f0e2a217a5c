#include "engine/platform/window.h"

#include <stdexcept>
#include <utility>

#include <vulkan/vulkan_core.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "engine/gpu/error.h"

namespace relume::platform {

namespace {

std::string glfw_error() {
  const char* description = nullptr;
  int code = glfwGetError(&description);
  return code == GLFW_NO_ERROR ? "no GLFW error reported" : (description ? description : "unknown GLFW error");
}

// GLFW is initialised once per process and terminated after the last window closes.
int g_windows = 0;

void acquire_glfw() {
  if (g_windows == 0 && !glfwInit())
    throw Error(ErrorKind::gpu,
                "initialising GLFW failed (is a display available? set DISPLAY or run under Xvfb): " + glfw_error());
  ++g_windows;
}

void release_glfw() {
  if (--g_windows == 0) glfwTerminate();
}

}  // namespace

std::vector<const char*> Window::required_instance_extensions() {
  acquire_glfw();
  uint32_t count = 0;
  const char** names = glfwGetRequiredInstanceExtensions(&count);
  std::vector<const char*> extensions(names, names + count);
  bool supported = glfwVulkanSupported();
  std::string error = glfw_error();
  release_glfw();
  if (!supported || !names) throw Error(ErrorKind::gpu, "GLFW finds no Vulkan window-system support: " + error);
  return extensions;  // GLFW's strings are static, valid after terminate
}

Window::Window(const WindowDesc& desc) {
  acquire_glfw();
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, desc.resizable ? GLFW_TRUE : GLFW_FALSE);
  window_ = glfwCreateWindow(int(desc.width), int(desc.height), desc.title.c_str(), nullptr, nullptr);
  if (!window_) {
    std::string error = glfw_error();
    release_glfw();
    throw Error(ErrorKind::gpu, "creating a " + std::to_string(desc.width) + "x" + std::to_string(desc.height) +
                                    " window failed: " + error);
  }
  glfwSetWindowUserPointer(window_, this);
  glfwSetFramebufferSizeCallback(window_, on_framebuffer_size);
}

Window::~Window() {
  glfwDestroyWindow(window_);
  release_glfw();
}

void Window::on_framebuffer_size(GLFWwindow* window, int, int) {
  static_cast<Window*>(glfwGetWindowUserPointer(window))->resized_ = true;
}

bool Window::should_close() const { return glfwWindowShouldClose(window_); }
void Window::poll_events() const { glfwPollEvents(); }
void Window::wait_events(double timeout_s) const { glfwWaitEventsTimeout(timeout_s); }

VkExtent2D Window::framebuffer_extent() const {
  int width = 0, height = 0;
  glfwGetFramebufferSize(window_, &width, &height);
  return {uint32_t(width), uint32_t(height)};
}

bool Window::take_resized() { return std::exchange(resized_, false); }

void Window::set_size(uint32_t width, uint32_t height) { glfwSetWindowSize(window_, int(width), int(height)); }
void Window::set_title(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }

Surface::Surface(VkInstance instance, const Window& window) : instance_(instance) {
  gpu::check(glfwCreateWindowSurface(instance, window.handle(), nullptr, &surface_), "creating the window surface");
}

Surface::~Surface() {
  if (surface_) vkDestroySurfaceKHR(instance_, surface_, nullptr);
}

}  // namespace relume::platform
