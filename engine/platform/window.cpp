#include "engine/platform/window.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <utility>

#include <dlfcn.h>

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

void (*g_display_lost)() = nullptr;

// Xlib calls this when the connection to the X server breaks (the server quit or was killed); it may
// not return (Xlib would exit(1), with a message of its own). Reached through the symbol GLFW's libX11
// already provides, so nothing links X11 for it.
int on_x_io_error(void*) {
  if (g_display_lost)
    g_display_lost();
  else
    std::fputs("relume: the connection to the display was lost (the X server quit); exiting\n", stderr);
  std::fflush(nullptr);
  std::_Exit(3);  // the process cannot go on: Xlib is unusable and the surface is gone
}

void install_x_io_error_handler() {
  using Handler = int (*)(void*);
  using SetHandler = Handler (*)(Handler);
  void* set = dlsym(RTLD_DEFAULT, "XSetIOErrorHandler");
  if (!set) {  // a GLFW that loads libX11 privately (3.4 does): find it among the loaded libraries
    if (void* x11 = dlopen("libX11.so.6", RTLD_LAZY | RTLD_NOLOAD)) set = dlsym(x11, "XSetIOErrorHandler");
  }
  if (set) reinterpret_cast<SetHandler>(set)(on_x_io_error);
}

void acquire_glfw() {
  if (g_windows == 0) {
    if (!glfwInit())
      throw Error(ErrorKind::gpu,
                  "initialising GLFW failed (is a display available? set DISPLAY or run under Xvfb): " + glfw_error());
    install_x_io_error_handler();
  }
  ++g_windows;
}

void release_glfw() {
  if (--g_windows == 0) glfwTerminate();
}

}  // namespace

void set_display_lost_handler(void (*handler)()) { g_display_lost = handler; }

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

namespace {
// X11 window sizes are 16-bit on the wire, and no screen is larger: a bound that holds without a monitor.
constexpr uint32_t kMaxWindowSide = 16384;

VkExtent2D fit_inside(VkExtent2D wanted, uint32_t max_width, uint32_t max_height) {
  if (wanted.width <= max_width && wanted.height <= max_height) return wanted;
  const double scale = std::min(double(max_width) / wanted.width, double(max_height) / wanted.height);
  return {std::max(1u, uint32_t(wanted.width * scale)), std::max(1u, uint32_t(wanted.height * scale))};
}
}  // namespace

Window::Window(const WindowDesc& desc) {
  if (desc.width == 0 || desc.height == 0)
    throw Error(ErrorKind::usage, "a window needs a size above 0x0 (asked for " + std::to_string(desc.width) + "x" +
                                      std::to_string(desc.height) + ")");
  acquire_glfw();
  requested_ = {desc.width, desc.height};
  VkExtent2D size = fit_inside(requested_, kMaxWindowSide, kMaxWindowSide);
  if (desc.fit_to_screen) {
    int x = 0, y = 0, width = 0, height = 0;
    if (GLFWmonitor* monitor = glfwGetPrimaryMonitor()) glfwGetMonitorWorkarea(monitor, &x, &y, &width, &height);
    if (width > 0 && height > 0) size = fit_inside(size, uint32_t(width), uint32_t(height));
  }
  opened_ = size;
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, desc.resizable ? GLFW_TRUE : GLFW_FALSE);
  window_ = glfwCreateWindow(int(size.width), int(size.height), desc.title.c_str(), nullptr, nullptr);
  if (!window_) {
    std::string error = glfw_error();
    release_glfw();
    throw Error(ErrorKind::gpu, "creating a " + std::to_string(size.width) + "x" + std::to_string(size.height) +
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

VkExtent2D Window::size() const {
  int width = 0, height = 0;
  glfwGetWindowSize(window_, &width, &height);
  return {uint32_t(std::max(width, 0)), uint32_t(std::max(height, 0))};
}

bool Window::take_resized() { return std::exchange(resized_, false); }

void Window::set_size(uint32_t width, uint32_t height) { glfwSetWindowSize(window_, int(width), int(height)); }
void Window::set_max_size(uint32_t width, uint32_t height) {
  glfwSetWindowSizeLimits(window_, GLFW_DONT_CARE, GLFW_DONT_CARE, int(std::min(width, kMaxWindowSide)),
                          int(std::min(height, kMaxWindowSide)));
}
void Window::set_title(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }

Surface::Surface(VkInstance instance, const Window& window) : instance_(instance) {
  gpu::check(glfwCreateWindowSurface(instance, window.handle(), nullptr, &surface_), "creating the window surface");
}

Surface::~Surface() {
  if (surface_) vkDestroySurfaceKHR(instance_, surface_, nullptr);
}

}  // namespace relume::platform
