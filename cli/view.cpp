// `relume view SCENE`: the scene in a GLFW window, rendered by runtime::Renderer into the swapchain
// every frame, with an overlay (frame time, light counts, key help) and interactive edits.
//
// Edits go to the scene::Scene that SceneRuntime::frame_at converts each frame, so they survive the
// per-frame light update without a second copy of the lights: a grabbed light loses its orbit (it
// stays where it is put), an added light is a fixed inverse-square light with a finite range.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <vulkan/vulkan_core.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "cli/output_guard.h"
#include "engine/gpu/context.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/retire_list.h"
#include "engine/gpu/target.h"
#include "engine/lighting/light_binning.h"
#include "engine/lighting/reference.h"
#include "engine/overlay/text_overlay.h"
#include "engine/platform/host_memory.h"
#include "engine/platform/swapchain.h"
#include "engine/platform/window.h"
#include "engine/runtime/renderer.h"
#include "engine/runtime/scene_runtime.h"
#include "engine/scene/scene.h"

namespace relume::cli {

namespace {

using Clock = std::chrono::steady_clock;

constexpr double kPanSpeedPx = 600.0;  // screen px per second with a pan key held
constexpr double kZoomStep = 1.1;      // per wheel notch or +/- press
constexpr double kMinZoom = 0.05, kMaxZoom = 32.0;
constexpr double kGrabRadiusPx = 24.0;  // a left press this close to a light's projection grabs it
constexpr double kDoubleClickS = 0.35, kDoubleClickPx = 6.0;
constexpr double kNewLightHeight = 64.0;  // world px above the scene's ground for an added light
constexpr uint32_t kSwapchainTexelBytes = 4;  // every format the swapchain picks (8-bit BGRA/RGBA)

const char* const kHelp[] = {"arrows/WASD/right-drag: pan",
                             "wheel/+-: zoom",
                             "left-drag: move light",
                             "L/double-click: add light",
                             "Del: remove light",
                             "M: model",
                             "T: tone map",
                             "G: specular",
                             "P: pause",
                             "O: object path",
                             "H: hide overlay",
                             "Q: quit"};

// ---- Input: GLFW callbacks queue events; the frame loop handles them. The window's user pointer
// belongs to platform::Window (resize tracking), so the queue is reached through a file-static.
struct KeyEvent {
  int key = 0, action = 0;
};
struct ButtonEvent {
  int button = 0, action = 0;
  glm::dvec2 at{0.0};  // framebuffer px, y down
};
struct InputQueue {
  std::vector<KeyEvent> keys;
  std::vector<ButtonEvent> buttons;
  double scroll = 0.0;  // wheel notches, + = away from the user
};
InputQueue* g_input = nullptr;

// The cursor in framebuffer pixels: GLFW reports window coordinates, which differ on HiDPI screens.
glm::dvec2 cursor_px(GLFWwindow* window) {
  double x = 0, y = 0;
  glfwGetCursorPos(window, &x, &y);
  int ww = 0, wh = 0, fw = 0, fh = 0;
  glfwGetWindowSize(window, &ww, &wh);
  glfwGetFramebufferSize(window, &fw, &fh);
  if (ww > 0 && wh > 0) x *= double(fw) / ww, y *= double(fh) / wh;
  return {x, y};
}

void on_key(GLFWwindow*, int key, int, int action, int) {
  if (g_input && action != GLFW_RELEASE) g_input->keys.push_back({key, action});
}
void on_button(GLFWwindow* window, int button, int action, int) {
  if (g_input) g_input->buttons.push_back({button, action, cursor_px(window)});
}
void on_scroll(GLFWwindow*, double, double y) {
  if (g_input) g_input->scroll += y;
}

// ---- The window's size: never past what the device can draw.

// A window resized past the device's limits (an image side, or a G-buffer beyond its memory) is shrunk
// back to the largest size of its shape that fits, and not drawn until it is: true while it waits.
struct WindowFit {
  bool told = false;  // the note is printed once
  int waits = 0;      // in a row: a window manager that keeps the size must not stall the viewer silently
};

bool fit_window_to_device(platform::Window& window, const runtime::FrameLimits& limits, WindowFit& fit_state) {
  const VkExtent2D size = window.framebuffer_extent();
  const VkExtent2D fit = runtime::clamp_frame_extent(limits, size, kSwapchainTexelBytes, false);
  if (fit.width == size.width && fit.height == size.height) {
    fit_state.waits = 0;
    return false;
  }
  if (!std::exchange(fit_state.told, true))
    std::fprintf(stderr, "%s: note: the window was made %ux%u, larger than %s can draw: shrinking it to %ux%u\n",
                 command_prefix().c_str(), size.width, size.height, limits.device_name.c_str(), fit.width, fit.height);
  if (++fit_state.waits > 100)  // five seconds
    throw Error(ErrorKind::gpu, "the window stays " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                                    " pixels, larger than " + limits.device_name + " can draw; make it smaller");
  // The window's size is in screen coordinates, its framebuffer's in pixels (they differ on HiDPI).
  const VkExtent2D screen = window.size();
  const double scale_x = size.width ? double(screen.width) / size.width : 1.0;
  const double scale_y = size.height ? double(screen.height) / size.height : 1.0;
  window.set_size(std::max(1u, uint32_t(fit.width * scale_x)), std::max(1u, uint32_t(fit.height * scale_y)));
  window.wait_events(0.05);
  return true;
}

// ---- The view: lighting::to_screen and its inverse at a given height.
lighting::View screen_view(const scene::Scene& s, VkExtent2D extent) {
  return {
      s.view.angle_deg, {s.view.center_x, s.view.center_y, 0.0}, s.view.zoom, int(extent.width), int(extent.height)};
}

// Moves the view so the ground point under `from` ends up under `to` (drag) or, with from/to swapped,
// so the view travels by to - from (keys).
void pan(scene::Scene& s, VkExtent2D extent, glm::dvec2 from, glm::dvec2 to) {
  lighting::View v = screen_view(s, extent);
  std::optional<glm::dvec3> a = lighting::from_screen(v, from, 0.0), b = lighting::from_screen(v, to, 0.0);
  if (!a || !b) return;
  s.view.center_x += a->x - b->x;
  s.view.center_y += a->y - b->y;
}

// Zoom by `factor` keeping the ground point under `about` where it is.
void zoom(scene::Scene& s, VkExtent2D extent, glm::dvec2 about, double factor) {
  std::optional<glm::dvec3> before = lighting::from_screen(screen_view(s, extent), about, 0.0);
  s.view.zoom = std::clamp(s.view.zoom * factor, kMinZoom, kMaxZoom);
  std::optional<glm::dvec3> after = lighting::from_screen(screen_view(s, extent), about, 0.0);
  if (!before || !after) return;
  s.view.center_x += before->x - after->x;
  s.view.center_y += before->y - after->y;
}

// ---- Lights, addressed in the scene (index i of point/spot is index i of the frame's LightSet).
struct LightRef {
  bool spot = false;
  size_t index = 0;
};

template <class L>
glm::dvec3 position_at(const L& light, double time_s) {
  return light.orbit ? scene::orbit_position(*light.orbit, time_s) : light.position;
}

// The point or spot light whose projection is nearest `screen`, if any is within max_px.
std::optional<LightRef> nearest_light(const scene::Scene& s, VkExtent2D extent, double time_s, glm::dvec2 screen,
                                      double max_px) {
  lighting::View v = screen_view(s, extent);
  std::optional<LightRef> best;
  double best_d = max_px;
  auto consider = [&](const glm::dvec3& p, LightRef ref) {
    glm::dvec2 d = lighting::to_screen(v, p) - screen;
    double dist = std::sqrt(d.x * d.x + d.y * d.y);
    if (dist <= best_d) best_d = dist, best = ref;
  };
  for (size_t i = 0; i < s.lights.point.size(); ++i) consider(position_at(s.lights.point[i], time_s), {false, i});
  for (size_t i = 0; i < s.lights.spot.size(); ++i) consider(position_at(s.lights.spot[i], time_s), {true, i});
  return best;
}

glm::dvec3& light_position(scene::Scene& s, LightRef ref) {
  return ref.spot ? s.lights.spot[ref.index].position : s.lights.point[ref.index].position;
}

// Grabbing a light stops its orbit where it is now, so it stays where it is dropped.
void freeze(scene::Scene& s, LightRef ref, double time_s) {
  auto stop = [&](auto& light) {
    light.position = position_at(light, time_s);
    light.orbit.reset();
  };
  ref.spot ? stop(s.lights.spot[ref.index]) : stop(s.lights.point[ref.index]);
}

void remove_light(scene::Scene& s, LightRef ref) {
  if (ref.spot)
    s.lights.spot.erase(s.lights.spot.begin() + std::ptrdiff_t(ref.index));
  else
    s.lights.point.erase(s.lights.point.begin() + std::ptrdiff_t(ref.index));
}

// Mean height of the objects' origins: where "the ground" is for a light added at the cursor.
double ground_height(const scene::Scene& s) {
  if (s.objects.empty()) return 0.0;
  double sum = 0.0;
  for (const scene::SceneObject& o : s.objects) sum += o.position.z;
  return sum / double(s.objects.size());
}

// A fixed point light with a finite range, so the tile binning can cull it like the scene's own.
scene::ScenePointLight new_light(const glm::dvec3& position, size_t n) {
  static const glm::dvec3 colours[] = {{1.0, 0.85, 0.6}, {0.45, 0.75, 1.0}, {0.55, 1.0, 0.5}, {1.0, 0.5, 0.9}};
  scene::ScenePointLight l;
  l.position = position;
  l.color = colours[n % std::size(colours)];
  l.falloff = scene::Falloff::inverse_square;
  l.k = 2e-4;  // al = 1/(1 + k d^2): about 0.55 straight below at 64 px
  l.range = 320.0;
  l.intensity = 2.0;
  return l;
}

const char* object_path_name(runtime::ObjectPath p) {
  return p == runtime::ObjectPath::push_constants ? "push constants" : "instance buffer";
}

// ---- What input changes between frames (the scene's own edits go to the scene itself).
struct ViewState {
  bool paused = false;
  bool show_overlay = true;
  runtime::ObjectPath object_path = runtime::ObjectPath::push_constants;
  double light_time = 0.0;  // seconds of light motion shown (stops while paused)
  std::optional<LightRef> grabbed;
  double grabbed_z = 0.0;  // a dragged light keeps its height
  bool panning = false;
  glm::dvec2 last_cursor{0.0};
  double last_click_s = -1.0;
  glm::dvec2 last_click{0.0};
  size_t lights_added = 0;
  double ground_z = 0.0;  // ground_height(scene) at start
};

// ---- Light editing.
void add_light_at(scene::Scene& s, ViewState& v, VkExtent2D extent, glm::dvec2 at) {
  if (std::optional<glm::dvec3> p = lighting::from_screen(screen_view(s, extent), at, v.ground_z + kNewLightHeight))
    s.lights.point.push_back(new_light(*p, v.lights_added++));
}

void remove_light_nearest(scene::Scene& s, ViewState& v, VkExtent2D extent, glm::dvec2 at) {
  if (std::optional<LightRef> r = nearest_light(s, extent, v.light_time, at, HUGE_VAL)) {
    remove_light(s, *r);
    v.grabbed.reset();  // indices moved
  }
}

// True when a light was near enough to grab.
bool grab_light_at(scene::Scene& s, ViewState& v, VkExtent2D extent, glm::dvec2 at) {
  v.grabbed = nearest_light(s, extent, v.light_time, at, kGrabRadiusPx);
  if (!v.grabbed) return false;
  freeze(s, *v.grabbed, v.light_time);
  v.grabbed_z = light_position(s, *v.grabbed).z;
  return true;
}

void drag_grabbed_light(scene::Scene& s, const ViewState& v, VkExtent2D extent, glm::dvec2 cursor) {
  if (!v.grabbed) return;
  if (std::optional<glm::dvec3> p = lighting::from_screen(screen_view(s, extent), cursor, v.grabbed_z))
    light_position(s, *v.grabbed) = *p;
}

// ---- Input handling.
// Toggles act on the press only; zoom and remove also on auto-repeat.
void handle_key(GLFWwindow* w, const KeyEvent& k, scene::Scene& s, ViewState& v, VkExtent2D extent, glm::dvec2 cursor) {
  const bool press = k.action == GLFW_PRESS;
  const glm::dvec2 middle{0.5 * extent.width, 0.5 * extent.height};
  switch (k.key) {
    case GLFW_KEY_ESCAPE:
    case GLFW_KEY_Q: glfwSetWindowShouldClose(w, GLFW_TRUE); break;
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD: zoom(s, extent, middle, kZoomStep); break;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT: zoom(s, extent, middle, 1.0 / kZoomStep); break;
    case GLFW_KEY_DELETE:
    case GLFW_KEY_BACKSPACE: remove_light_nearest(s, v, extent, cursor); break;
    case GLFW_KEY_L:
      if (press) add_light_at(s, v, extent, cursor);
      break;
    case GLFW_KEY_M:
      if (press)
        s.lighting.model = s.lighting.model == scene::LightingModel::paper ? scene::LightingModel::extended
                                                                           : scene::LightingModel::paper;
      break;
    case GLFW_KEY_T:
      if (press) s.lighting.tonemap = lighting::ToneMap((int(s.lighting.tonemap) + 1) % 3);
      break;
    case GLFW_KEY_G:
      if (press) s.lighting.specular = !s.lighting.specular;
      break;
    case GLFW_KEY_P:
      if (press) v.paused = !v.paused;
      break;
    case GLFW_KEY_H:
      if (press) v.show_overlay = !v.show_overlay;
      break;
    case GLFW_KEY_O:  // the next frame draws with a renderer for this path (FrameDrawers)
      if (press)
        v.object_path = v.object_path == runtime::ObjectPath::push_constants ? runtime::ObjectPath::instance_buffer
                                                                             : runtime::ObjectPath::push_constants;
      break;
    default: break;
  }
}

// Left grabs the nearest light (or adds one on a double-click), right/middle pans.
void handle_button(const ButtonEvent& b, scene::Scene& s, ViewState& v, VkExtent2D extent, double now_s) {
  if (b.button == GLFW_MOUSE_BUTTON_LEFT && b.action == GLFW_PRESS) {
    const glm::dvec2 d = b.at - v.last_click;
    const bool double_click =
        now_s - v.last_click_s < kDoubleClickS && std::sqrt(d.x * d.x + d.y * d.y) < kDoubleClickPx;
    v.last_click_s = double_click ? -1.0 : now_s;  // a third click starts a new pair
    v.last_click = b.at;
    if (!grab_light_at(s, v, extent, b.at) && double_click) add_light_at(s, v, extent, b.at);
  } else if (b.button == GLFW_MOUSE_BUTTON_LEFT && b.action == GLFW_RELEASE) {
    v.grabbed.reset();
  } else if (b.button == GLFW_MOUSE_BUTTON_RIGHT || b.button == GLFW_MOUSE_BUTTON_MIDDLE) {
    v.panning = b.action == GLFW_PRESS;
  }
}

// The pan keys held now, as a screen direction (y down).
glm::dvec2 held_pan_direction(GLFWwindow* w) {
  auto held = [&](int a, int b) { return glfwGetKey(w, a) == GLFW_PRESS || glfwGetKey(w, b) == GLFW_PRESS; };
  glm::dvec2 step{0.0};
  if (held(GLFW_KEY_LEFT, GLFW_KEY_A)) step.x -= 1;
  if (held(GLFW_KEY_RIGHT, GLFW_KEY_D)) step.x += 1;
  if (held(GLFW_KEY_UP, GLFW_KEY_W)) step.y -= 1;
  if (held(GLFW_KEY_DOWN, GLFW_KEY_S)) step.y += 1;
  return step;
}

// Everything queued since the last frame, then what is held or dragged now; dt: seconds since then.
void handle_input(GLFWwindow* w, InputQueue& input, scene::Scene& s, ViewState& v, VkExtent2D extent, double now_s,
                  double dt) {
  const glm::dvec2 cursor = cursor_px(w);
  for (const KeyEvent& k : input.keys) handle_key(w, k, s, v, extent, cursor);
  input.keys.clear();
  for (const ButtonEvent& b : input.buttons) handle_button(b, s, v, extent, now_s);
  input.buttons.clear();
  drag_grabbed_light(s, v, extent, cursor);
  if (v.panning) pan(s, extent, v.last_cursor, cursor);
  v.last_cursor = cursor;
  if (input.scroll != 0.0) zoom(s, extent, cursor, std::pow(kZoomStep, input.scroll));
  input.scroll = 0.0;
  // Held keys pan at a steady screen speed whatever the frame rate.
  if (glm::dvec2 step = held_pan_direction(w); step != glm::dvec2(0.0)) {
    const glm::dvec2 c{0.5 * extent.width, 0.5 * extent.height};
    pan(s, extent, c + step * (kPanSpeedPx * dt), c);
  }
}

// The callbacks feed `input` while this lives, and no longer.
struct InputHook {
  GLFWwindow* window;
  InputHook(GLFWwindow* w, InputQueue& input) : window(w) {
    g_input = &input;
    glfwSetKeyCallback(w, on_key);
    glfwSetMouseButtonCallback(w, on_button);
    glfwSetScrollCallback(w, on_scroll);
  }
  ~InputHook() {
    glfwSetKeyCallback(window, nullptr);
    glfwSetMouseButtonCallback(window, nullptr);
    glfwSetScrollCallback(window, nullptr);
    g_input = nullptr;
  }
  InputHook(const InputHook&) = delete;
  InputHook& operator=(const InputHook&) = delete;
};

// ---- Drawing.
// The overlay: a marker on each point ('+') and spot ('v') light, so there is something to grab, then
// the smoothed frame time and the previous frame's draw counts (this frame's are known only after
// recording), and the key help along the bottom, wrapped to the window's width.
std::vector<overlay::TextLine> overlay_lines(const scene::Scene& s, const ViewState& v,
                                             const lighting::LightSet& lights, VkExtent2D extent,
                                             const runtime::FrameStats& stats, double smoothed_ms,
                                             const std::string& device_name) {
  const lighting::View view = screen_view(s, extent);
  std::vector<overlay::TextLine> lines;
  auto marker = [&](const lighting::PointLight& l, const char* glyph) {
    glm::dvec2 p = lighting::to_screen(view, l.position);
    float peak = std::max({l.colour.r, l.colour.g, l.colour.b, 1e-6f});  // full brightness, the light's hue
    lines.push_back({.text = glyph,
                     .x = int(std::lround(p.x)) - int(overlay::line_width(glyph, 2) / 2),
                     .y = int(std::lround(p.y)) - int(overlay::line_height(2) / 2),
                     .color = {l.colour.r / peak, l.colour.g / peak, l.colour.b / peak, 1.0f}});
  };
  for (const lighting::PointLight& l : lights.point) marker(l, "+");
  for (const lighting::SpotLight& l : lights.spot) marker(l.light, "v");

  const int row = int(overlay::line_height(2));
  char buf[256];
  auto status = [&](int index) { lines.push_back({.text = buf, .x = 8, .y = 8 + index * row}); };
  std::snprintf(buf, sizeof buf, "%.1f ms  %.0f fps  %ux%u  %s", smoothed_ms,
                smoothed_ms > 0 ? 1000.0 / smoothed_ms : 0.0, extent.width, extent.height, device_name.c_str());
  status(0);
  std::snprintf(buf, sizeof buf, "lights: %zu directional, %zu point, %zu spot", lights.directional.size(),
                lights.point.size(), lights.spot.size());
  status(1);
  std::snprintf(buf, sizeof buf, "objects: %u drawn, %u culled, via %s", stats.objects_drawn, stats.objects_culled,
                object_path_name(v.object_path));
  status(2);
  std::snprintf(buf, sizeof buf, "model %s  tone map %s  specular %s%s", scene::to_string(s.lighting.model),
                scene::to_string(s.lighting.tonemap), s.lighting.specular ? "on" : "off", v.paused ? "  PAUSED" : "");
  status(3);

  std::vector<std::string> help_lines{""};
  for (const char* item : kHelp) {
    std::string joined = help_lines.back().empty() ? item : help_lines.back() + "  " + item;
    if (help_lines.back().empty() || overlay::line_width(joined, 2) + 16 <= extent.width)
      help_lines.back() = joined;
    else
      help_lines.push_back(item);
  }
  for (size_t i = 0; i < help_lines.size(); ++i)
    lines.push_back({.text = help_lines[i], .x = 8, .y = int(extent.height) - 8 - int(help_lines.size() - i) * row});
  return lines;
}

// The renderer and the text overlay, built for one target format and object path. A change of either
// (the O key; a swapchain rebuilt with another format) builds new ones and retires the old ones, which
// frames in flight may still read, instead of waiting for the device.
struct FrameDrawers {
  std::unique_ptr<runtime::Renderer> renderer;
  std::unique_ptr<overlay::TextOverlay> text;
};

// Called while recording a frame (after the retire list's begin_frame for its slot).
void match_drawers(FrameDrawers& d, const gpu::Device& device, const runtime::SpritePages& pages, VkFormat format,
                   runtime::ObjectPath object_path, gpu::RetireList& retired) {
  const bool same_format = d.renderer && d.renderer->desc().color_format == format;
  if (same_format && d.renderer->desc().object_path == object_path) return;
  if (d.renderer) retired.retire(std::move(d.renderer));
  d.renderer = std::make_unique<runtime::Renderer>(
      device, pages,
      runtime::RendererDesc{
          .color_format = format, .object_path = object_path, .frames_in_flight = gpu::kFramesInFlight});
  if (same_format && d.text) return;  // the overlay's pipeline depends on the format only
  if (d.text) retired.retire(std::move(d.text));
  d.text = std::make_unique<overlay::TextOverlay>(device, format);
}

// Frame times between presents; frame 0 pays for pipeline creation, so it is left out of the means.
struct FrameTimes {
  uint64_t frames = 0;
  double smoothed_ms = 0.0;
  Clock::time_point first_present{}, last_present{};

  // `loop_start`: when this frame's loop iteration began (frame 0 has no earlier present).
  void presented(Clock::time_point loop_start, Clock::time_point at) {
    const double ms = std::chrono::duration<double, std::milli>(at - (frames ? last_present : loop_start)).count();
    smoothed_ms = frames <= 1 ? ms : 0.9 * smoothed_ms + 0.1 * ms;  // restarted at frame 1: no pipeline creation
    if (frames == 0) first_present = at;
    last_present = at;
    ++frames;
  }
  double mean_ms() const {
    const double steady_s = std::chrono::duration<double>(last_present - first_present).count();
    return frames > 1 ? 1000.0 * steady_s / double(frames - 1) : smoothed_ms;
  }
};

// Writes the captured frame to --screenshot; kGpuError when none was captured.
int save_screenshot(platform::Swapchain& swapchain, const ViewOptions& options) {
  std::optional<CpuImage> shot = swapchain.take_capture();
  if (!shot) {
    std::fprintf(stderr,
                 "%s: no screenshot was captured (the window closed before frame %u, or the surface "
                 "does not allow copies)\n",
                 command_prefix().c_str(), options.frames);
    return kGpuError;
  }
  if (options.screenshot.has_parent_path()) std::filesystem::create_directories(options.screenshot.parent_path());
  write_image_file(options.screenshot, *shot);
  std::printf("%s\n", options.screenshot.string().c_str());
  return kOk;
}

}  // namespace

void add_view_command(CLI::App& app, ViewOptions& view) {
  CLI::App* cmd = app.add_subcommand(
      "view", "Show a scene in a window: pan, zoom, drag/add/remove lights, toggle features (keys: see the window)");
  cmd->add_option("scene", view.scene, "Scene file (docs/SCENE_FORMAT.md) or the paper's testMap.yaml")->required();
  cmd->add_option("--width", view.width, "Window width (default: the scene's output width)")
      ->check(CLI::Range(1, 16384));
  cmd->add_option("--height", view.height, "Window height (default: the scene's output height)")
      ->check(CLI::Range(1, 16384));
  cmd->add_option("--frames", view.frames, "Close after this many frames (0 = when the window is closed)")
      ->capture_default_str();
  cmd->add_option("--screenshot", view.screenshot, "Save the last frame shown to this PNG (needs --frames)");
  cmd->add_flag("--force", view.force, "Replace --screenshot even when Relume did not write it");
  cmd->add_option("--object-path", view.object_path, "Per-object data at start: push or instance (O toggles)")
      ->capture_default_str()
      ->check(CLI::IsMember({"push", "instance"}));
  cmd->add_option("--placement", view.placement, kPlacementHelp)->check(CLI::IsMember({"pixel", "exact"}));
  cmd->add_flag("--paused", view.paused, "Start with the lights stopped at t = 0 (P toggles)");
}

int run_view(const GlobalOptions& global, const ViewOptions& options) {
  if (!options.screenshot.empty() && options.frames == 0)
    throw Error(ErrorKind::usage, "--screenshot needs --frames N (the screenshot is of frame N)");
  if (!options.screenshot.empty())
    check_output({.path = options.screenshot,
                  .kind = OutputKind::image_file,
                  .force = options.force,
                  .inputs = {options.scene},
                  .option = "--screenshot"});
  // Parse the scene before any window exists, so a bad file is reported as such even without a display.
  scene::Scene parsed = runtime::read_scene_file(options.scene);
  if (options.width) parsed.output.width = options.width;
  if (options.height) parsed.output.height = options.height;
  parsed.view.placement = placement_option(options.placement, parsed.view.placement);

  gpu::Instance instance({.validation = global.validation,
                          .extensions = platform::Window::required_instance_extensions(),
                          .message_prefix = command_prefix()});
  platform::set_display_lost_handler([] {
    std::fprintf(stderr, "%s: GPU or driver error: the connection to the display was lost (the X server quit)\n", command_prefix().c_str());
  });
  platform::Window window({.title = "relume view: " + options.scene.filename().string(),
                           .width = parsed.output.width,
                           .height = parsed.output.height});
  platform::Surface surface(instance.get(), window);
  gpu::Device device(instance, {.request = global.device, .present_surface = surface.get()});
  platform::tune_allocator_for(device);
  if (window.opened_size().width != window.requested_size().width)
    std::fprintf(stderr, "%s: note: the window opened at %ux%u: %ux%u is larger than the screen\n",
                 command_prefix().c_str(), window.opened_size().width, window.opened_size().height,
                 window.requested_size().width, window.requested_size().height);
  // The window may never grow past what the device can draw (a larger one is shrunk back below).
  const runtime::FrameLimits frame_limits = gpu::image_limits(device.info());
  window.set_max_size(frame_limits.max_dimension, frame_limits.max_dimension);
  runtime::SceneRuntime scene_runtime(device, std::move(parsed), options.scene);
  scene::Scene& scene = scene_runtime.scene();
  // UNORM where offered: the renderer writes display values itself, so the window shows (and the
  // screenshot holds) the bytes `relume render` writes, translucent edges blended the same way too.
  WindowFit window_fit;
  fit_window_to_device(window, frame_limits, window_fit);  // before the swapchain's images are made at its size
  platform::Swapchain swapchain(device, surface.get(), window, {.prefer_unorm = true});

  ViewState state;
  state.paused = options.paused;
  state.object_path =
      options.object_path == "instance" ? runtime::ObjectPath::instance_buffer : runtime::ObjectPath::push_constants;
  state.last_cursor = cursor_px(window.handle());
  state.ground_z = ground_height(scene);

  gpu::RetireList retired(gpu::kFramesInFlight);
  FrameDrawers drawers;  // built by the first frame, for the swapchain's format
  // Declared after the drawers and the retire list, so destroyed before them: an exception out of the
  // loop must not free what frames in flight still read.
  struct IdleOnExit {
    VkDevice device;
    ~IdleOnExit() {
      if (!gpu::gpu_abandoned()) vkDeviceWaitIdle(device);  // after a timeout it would never return
    }
  } idle_on_exit{device.get()};
  InputQueue input;
  InputHook hook(window.handle(), input);

  runtime::FrameStats stats;
  FrameTimes times;
  const Clock::time_point start = Clock::now();
  Clock::time_point last = start;
  while (!window.should_close() && (options.frames == 0 || times.frames < options.frames)) {
    window.poll_events();
    if (fit_window_to_device(window, frame_limits, window_fit)) continue;  // not drawn at a size the device cannot hold
    const Clock::time_point now = Clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    last = now;
    const VkExtent2D extent = swapchain.extent();
    handle_input(window.handle(), input, scene, state, extent, std::chrono::duration<double>(now - start).count(), dt);

    if (!state.paused && times.frames > 0) state.light_time += dt;  // frame 0 is t = 0, like `relume render`
    runtime::FrameDesc frame = scene_runtime.frame_at(state.light_time);
    frame.frame_slot = swapchain.frame_slot();
    std::vector<overlay::TextLine> lines;  // hidden (H): none, and no overlay pass at all
    if (state.show_overlay)
      lines = overlay_lines(scene, state, *frame.lights, extent, stats, times.smoothed_ms, device.info().name);

    if (!options.screenshot.empty() && times.frames + 1 == options.frames) swapchain.request_capture();
    platform::FrameResult result = swapchain.draw([&](VkCommandBuffer cmd, const gpu::FrameTarget& target) {
      retired.begin_frame(swapchain.frame_slot());  // the slot's fence has been waited on
      match_drawers(drawers, device, scene_runtime.pages(), target.color_format, state.object_path, retired);
      if (!lines.empty())
        frame.overlay = [&](VkCommandBuffer c, const gpu::FrameTarget& t) { drawers.text->draw(c, t, lines); };
      stats = drawers.renderer->record(cmd, target, frame);
    });
    if (result == platform::FrameResult::skipped) {
      window.wait_events(0.05);  // minimised: sleep instead of spinning
      continue;
    }
    times.presented(now, Clock::now());
  }
  device.wait_idle();

  const int rc = options.screenshot.empty() ? kOk : save_screenshot(swapchain, options);
  const double mean_ms = times.mean_ms();
  std::fprintf(stderr,
               "%s: presented %llu frames of %ux%u on %s: mean frame time %.2f ms (%.1f fps, after the first); "
               "last frame: %u objects drawn, lights %u directional, %u point, %u spot\n",
               command_prefix().c_str(), (unsigned long long)swapchain.frames_presented(), swapchain.extent().width,
               swapchain.extent().height, device.info().name.c_str(), mean_ms, mean_ms > 0 ? 1000.0 / mean_ms : 0.0,
               stats.objects_drawn, stats.directional_lights, stats.point_lights, stats.spot_lights);
  int validation = report_validation(instance);
  return rc != kOk ? rc : validation;
}

}  // namespace relume::cli
