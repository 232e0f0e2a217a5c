// The public API (include/relume/relume.h) over engine/runtime: handles in slot maps, objects and lights
// kept dense so a frame hands the renderer plain arrays, and the two ways to own a device.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <variant>

#include <glm/common.hpp>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "engine/core/limits.h"
#include "engine/gpu/context.h"
#include "engine/gpu/target.h"
#include "engine/lighting/light_binning.h"
#include "engine/lighting/reference.h"
#include "engine/platform/host_memory.h"
#include "engine/platform/swapchain.h"
#include "engine/platform/window.h"
#include "engine/runtime/renderer.h"
#include "engine/runtime/scene_runtime.h"
#include "engine/runtime/sprite_pages.h"
#include "engine/runtime/sprite_source.h"
#include "engine/scene/scene.h"
#include "engine/scene/scene_lights.h"
#include "relume/relume.h"

namespace relume {

namespace {

Error usage(const std::string& message) { return Error(ErrorKind::usage, message); }

glm::dvec3 to_glm(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3 from_glm(const glm::dvec3& v) { return {v.x, v.y, v.z}; }
glm::vec3 to_glm(const Rgb& c) { return {c.r, c.g, c.b}; }

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite_non_negative(const Rgb& c) {
  return std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b) && c.r >= 0 && c.g >= 0 && c.b >= 0;
}

// Handles are (generation << 32) | (slot + 1): slot 0 is free for "no handle", and a slot's generation
// changes every time it is freed, so an old handle stops matching.
class SlotMap {
 public:
  struct Entry {
    uint32_t generation = 0;
    uint8_t kind = 0;
    uint32_t dense = 0;
    bool live = false;
  };

  uint64_t insert(uint8_t kind, uint32_t dense) {
    uint32_t slot;
    if (!free_.empty()) {
      slot = free_.back();
      free_.pop_back();
    } else {
      slot = uint32_t(entries_.size());
      entries_.emplace_back();
    }
    Entry& e = entries_[slot];
    e.kind = kind, e.dense = dense, e.live = true;
    return (uint64_t(e.generation) << 32) | (uint64_t(slot) + 1);
  }
  // The live entry a handle names, or nullptr for 0, a stale or a made-up handle.
  Entry* find(uint64_t id) {
    const uint64_t slot = (id & 0xffffffffu);
    if (slot == 0 || slot > entries_.size()) return nullptr;
    Entry& e = entries_[slot - 1];
    return e.live && e.generation == uint32_t(id >> 32) ? &e : nullptr;
  }
  const Entry* find(uint64_t id) const { return const_cast<SlotMap*>(this)->find(id); }
  void erase(uint64_t id) {
    const uint32_t slot = uint32_t(id & 0xffffffffu) - 1;
    Entry& e = entries_[slot];
    e.live = false;
    ++e.generation;
    free_.push_back(slot);
  }
  Entry& at_slot(uint32_t slot) { return entries_[slot]; }
  static uint32_t slot_of(uint64_t id) { return uint32_t(id & 0xffffffffu) - 1; }

 private:
  std::vector<Entry> entries_;
  std::vector<uint32_t> free_;
};

// Items of one kind kept contiguous (what the renderer reads), with the slot of each for swap-and-pop.
template <class T>
void erase_dense(std::vector<T>& items, std::vector<uint32_t>& slots, uint32_t index, SlotMap& map) {
  const uint32_t last = uint32_t(items.size()) - 1;
  if (index != last) {
    items[index] = std::move(items[last]);
    slots[index] = slots[last];
    map.at_slot(slots[index]).dense = index;
  }
  items.pop_back();
  slots.pop_back();
}

enum LightKind : uint8_t { kPoint, kSpot, kDirectional };

lighting::Falloff to_falloff(Falloff f) {
  switch (f) {
    case Falloff::paper_linear: return lighting::Falloff::paper_linear;
    case Falloff::paper_squared: return lighting::Falloff::paper_squared;
    case Falloff::inverse_square: return lighting::Falloff::inverse_square;
  }
  throw usage("light falloff: unknown value " + std::to_string(int(f)));
}

lighting::PointLight to_point(const PointLightDesc& d, const char* what) {
  if (!finite(d.position)) throw usage(std::string(what) + ".position: must be finite");
  if (!finite_non_negative(d.colour)) throw usage(std::string(what) + ".colour: must be finite and >= 0");
  if (!std::isfinite(d.intensity) || d.intensity < 0) throw usage(std::string(what) + ".intensity: must be >= 0");
  if (!std::isfinite(d.k) || d.k < 0) throw usage(std::string(what) + ".k: must be finite and >= 0");
  if (!std::isfinite(d.range)) throw usage(std::string(what) + ".range: must be finite");
  lighting::PointLight p;
  p.position = to_glm(d.position);
  p.colour = to_glm(d.colour);
  p.intensity = d.intensity;
  p.falloff = to_falloff(d.falloff);
  p.k = d.k;
  p.range = d.range;
  if (!std::isfinite(d.shadow_softness) || d.shadow_softness < 0)
    throw usage(std::string(what) + ".shadow_softness: must be finite and >= 0");
  p.shadow = {d.shadows, d.shadow_softness};
  return p;
}

}  // namespace

struct Runtime::Impl {
  // -- Owned device (RuntimeDesc).
  std::unique_ptr<gpu::Instance> instance;
  std::unique_ptr<platform::Window> window;
  std::unique_ptr<platform::Surface> surface;
  // -- Either.
  std::unique_ptr<gpu::Device> device;
  std::unique_ptr<runtime::SpritePages> pages;
  std::unique_ptr<runtime::Renderer> renderer;
  // -- Owned: where draw() draws.
  std::unique_ptr<platform::Swapchain> swapchain;
  std::unique_ptr<gpu::OffscreenTarget> offscreen;
  bool embedded = false;
  uint32_t frames_in_flight = 1;
  VkFormat embedded_format = VK_FORMAT_UNDEFINED;
  VkExtent2D headless_extent{};
  bool vsync = true;
  VkExtent2D last_extent{};

  double view_angle_deg = 30.0;
  LightingDesc lighting;
  Camera camera;

  // Loaded sprites, until unload_sprite: handles in a slot map whose entry's `dense` is the sprite's
  // SpriteId in the pages (which reuse unloaded sprites' ids, as the map reuses slots).
  struct SpriteRecord {
    uint64_t handle = 0;
    std::filesystem::path key;  // in sprite_by_folder
    glm::dvec3 texel_min{0.0}, texel_max{0.0};
  };
  SlotMap sprites_map;
  std::vector<SpriteRecord> sprites;  // by SpriteId
  std::map<std::filesystem::path, uint64_t> sprite_by_folder;

  // An object's animation clock; dense beside `objects` (same index).
  struct Playback {
    int32_t clip = -1;  // index into the sprite's animations; -1: the rest pose
    double time_s = 0.0;
    double speed = 1.0;
    bool loop = true;
  };
  SlotMap objects_map;
  std::vector<runtime::DrawObject> objects;
  std::vector<Playback> playback;
  std::vector<uint32_t> object_slots;

  SlotMap lights_map;
  lighting::LightSet lights;
  std::vector<uint32_t> light_slots[3];

  FrameInfo last_info;

  ~Impl() {
    // Owned: nothing may be freed while the device still runs a frame (a lost device returns at once).
    if (device && !embedded && !gpu::gpu_abandoned()) vkDeviceWaitIdle(device->get());
  }

  runtime::SpriteId sprite_id(SpriteHandle s) const {
    const SlotMap::Entry* e = sprites_map.find(s.id);
    if (!e) throw usage("sprite handle " + std::to_string(s.id) + ": no such sprite (unloaded, or never loaded)");
    return runtime::SpriteId{e->dense};
  }
  const runtime::PagedSprite& paged(SpriteHandle s) const { return pages->sprite(sprite_id(s)); }
  uint32_t object_index(ObjectHandle o) const {
    const SlotMap::Entry* e = objects_map.find(o.id);
    if (!e) throw usage("object handle " + std::to_string(o.id) + ": no such object (destroyed, or never created)");
    return e->dense;
  }
  runtime::DrawObject& object(ObjectHandle o) { return objects[object_index(o)]; }
  // The pose object i shows now.
  void pose_object(uint32_t i) {
    runtime::DrawObject& d = objects[i];
    const Playback& p = playback[i];
    if (p.clip < 0) {
      d.pose = 0;
      return;
    }
    const runtime::AnimationClip& clip = pages->sprite(d.sprite).animations[size_t(p.clip)];
    d.pose = clip.first_pose + runtime::animation_frame_at(p.time_s, clip.fps, clip.frames, p.loop);
  }
  SlotMap::Entry& light(LightHandle l) {
    SlotMap::Entry* e = lights_map.find(l.id);
    if (!e) throw usage("light handle " + std::to_string(l.id) + ": no such light (destroyed, or never created)");
    return *e;
  }
  lighting::PointLight& movable_light(LightHandle l, const char* call) {
    SlotMap::Entry& e = light(l);
    if (e.kind == kPoint) return lights.point[e.dense];
    if (e.kind == kSpot) return lights.spot[e.dense].light;
    throw usage(std::string(call) + ": a directional light has no position");
  }
  // Shadow-casting lights now, against the renderer's limit.
  void check_casting(bool adds) const {
    if (adds && lighting::shadow_casters(lights) >= lighting::kMaxShadowedLights)
      throw usage("shadows: " + std::to_string(lighting::kMaxShadowedLights) +
                  " lights cast shadows already, the most one frame can march");
  }
  template <class T>
  LightHandle add_light(std::vector<T>& items, uint8_t kind, T light) {
    const size_t alive = lights.point.size() + lights.spot.size() + lights.directional.size();
    if (alive >= current_limits().lights)
      throw usage("create_light: " + std::to_string(alive) + " lights are alive, " +
                  limit_hint("lights", current_limits().lights));
    items.push_back(std::move(light));
    const uint64_t id = lights_map.insert(kind, uint32_t(items.size() - 1));
    light_slots[kind].push_back(SlotMap::slot_of(id));
    return {id};
  }
  LightHandle add_light(const lighting::PointLight& p) {
    check_casting(p.shadow.enabled);
    return add_light(lights.point, kPoint, p);
  }
  LightHandle add_light(const lighting::SpotLight& s) {
    check_casting(s.light.shadow.enabled);
    return add_light(lights.spot, kSpot, s);
  }
  LightHandle add_light(const lighting::DirectionalLight& d) {
    check_casting(d.shadow.enabled);
    return add_light(lights.directional, kDirectional, d);
  }

  VkExtent2D current_extent() const {
    if (embedded) return last_extent;
    if (offscreen) return headless_extent;
    if (swapchain && swapchain->extent().width) return swapchain->extent();
    return window ? window->framebuffer_extent() : VkExtent2D{};
  }
  lighting::View screen_view() const {
    VkExtent2D e = current_extent();
    return {view_angle_deg, to_glm(camera.centre), camera.zoom, int(e.width), int(e.height)};
  }

  runtime::FrameDesc frame_desc(uint32_t slot) {
    runtime::FrameDesc f;
    f.view = {view_angle_deg, to_glm(camera.centre), camera.zoom,
              camera.placement == Placement::exact ? view::Placement::exact : view::Placement::pixel};
    f.lights = &lights;
    f.options.mode = lighting.model == LightingModel::extended ? lighting::Mode::extended : lighting::Mode::paper;
    f.options.view_angle_deg = view_angle_deg;
    f.options.exposure = lighting.exposure;
    f.options.tone_map = lighting.tone_map == ToneMap::reinhard      ? lighting::ToneMap::reinhard
                         : lighting.tone_map == ToneMap::aces_fitted ? lighting::ToneMap::aces_fitted
                                                                     : lighting::ToneMap::clamp;
    f.specular = lighting.specular;
    f.background = runtime::display_background(glm::dvec3(to_glm(lighting.background)),
                                               lighting.model == LightingModel::extended);
    f.objects = objects;
    f.frame_slot = slot;
    return f;
  }

  void ensure_renderer(VkFormat format) {
    if (renderer && renderer->desc().color_format == format) return;
    if (renderer) device->wait_idle();  // a new swapchain format: rare, and the old pipelines may be in use
    renderer = std::make_unique<runtime::Renderer>(
        *device, *pages, runtime::RendererDesc{.color_format = format, .frames_in_flight = frames_in_flight});
  }

  FrameInfo to_info(const runtime::FrameStats& s) const {
    FrameInfo i;
    i.objects_drawn = s.objects_drawn;
    i.objects_culled = s.objects_culled;
    i.point_lights = s.point_lights, i.spot_lights = s.spot_lights, i.directional_lights = s.directional_lights;
    i.shadowed_lights = s.shadowed_lights;
    i.draws = s.draws;
    i.cpu_ms = s.cpu_ms;
    return i;
  }

  void require_owned(const char* call) const {
    if (embedded)
      throw usage(std::string(call) + ": this Runtime draws into the game's device (EmbeddedDesc); use record()");
  }
};

Runtime::Runtime(const RuntimeDesc& desc) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (!(desc.view_angle_deg >= 0.0 && desc.view_angle_deg <= 90.0))
    throw usage("RuntimeDesc.view_angle_deg: must be in [0, 90]");
  if (desc.width == 0 || desc.height == 0) throw usage("RuntimeDesc.width/height: must be > 0");
  m.view_angle_deg = desc.view_angle_deg;
  m.vsync = desc.vsync;
  gpu::InstanceDesc instance_desc;
  instance_desc.app_name = desc.title.c_str();
  instance_desc.validation = desc.validation;
  instance_desc.message_prefix = desc.title;
  if (!desc.headless) instance_desc.extensions = platform::Window::required_instance_extensions();
  m.instance = std::make_unique<gpu::Instance>(instance_desc);
  if (desc.headless) {
    m.device = std::make_unique<gpu::Device>(*m.instance, gpu::DeviceDesc{.request = desc.device});
    m.headless_extent = {desc.width, desc.height};
    runtime::check_frame_extent(gpu::image_limits(m.device->info()), m.headless_extent,
                                gpu::format_texel_size(VK_FORMAT_R8G8B8A8_UNORM), true, "RuntimeDesc.width/height");
    m.offscreen = std::make_unique<gpu::OffscreenTarget>(
        *m.device, gpu::OffscreenDesc{.width = desc.width, .height = desc.height, .color_format = VK_FORMAT_R8G8B8A8_UNORM});
    m.frames_in_flight = 1;  // the offscreen frame is waited for before draw() returns
  } else {
    m.window = std::make_unique<platform::Window>(
        platform::WindowDesc{.title = desc.title, .width = desc.width, .height = desc.height});
    m.surface = std::make_unique<platform::Surface>(m.instance->get(), *m.window);
    m.device =
        std::make_unique<gpu::Device>(*m.instance, gpu::DeviceDesc{.request = desc.device, .present_surface = m.surface->get()});
    m.frames_in_flight = gpu::kFramesInFlight;
  }
  platform::tune_allocator_for(*m.device);
  m.pages = std::make_unique<runtime::SpritePages>(*m.device);
  if (m.window)
    // UNORM where offered: the renderer writes display values itself (as the PNGs of `relume render`).
    m.swapchain = std::make_unique<platform::Swapchain>(*m.device, m.surface->get(), *m.window,
                                                        platform::SwapchainDesc{.vsync = desc.vsync, .prefer_unorm = true});
}

Runtime::Runtime(const EmbeddedDesc& desc) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (!(desc.view_angle_deg >= 0.0 && desc.view_angle_deg <= 90.0))
    throw usage("EmbeddedDesc.view_angle_deg: must be in [0, 90]");
  if (desc.frames_in_flight == 0 || desc.frames_in_flight > 16)
    throw usage("EmbeddedDesc.frames_in_flight: must be 1 to 16");
  if (desc.color_format == VK_FORMAT_UNDEFINED) throw usage("EmbeddedDesc.color_format: must be the target's format");
  if (!desc.instance) throw usage("EmbeddedDesc.instance: the game's VkInstance is required");
  m.embedded = true;
  m.view_angle_deg = desc.view_angle_deg;
  m.frames_in_flight = desc.frames_in_flight;
  m.embedded_format = desc.color_format;
  m.device = std::make_unique<gpu::Device>(
      gpu::ExternalDevice{desc.physical_device, desc.device, desc.queue, desc.queue_family});
  VkFormatProperties props{};
  vkGetPhysicalDeviceFormatProperties(desc.physical_device, desc.color_format, &props);
  if (!(props.optimalTilingFeatures & VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT))
    throw usage("EmbeddedDesc.color_format: the device cannot blend into this format as a colour attachment");
  m.pages = std::make_unique<runtime::SpritePages>(*m.device);
  m.ensure_renderer(desc.color_format);
}

Runtime::~Runtime() = default;
Runtime::Runtime(Runtime&&) noexcept = default;
Runtime& Runtime::operator=(Runtime&&) noexcept = default;

SpriteHandle Runtime::load_sprite(const std::filesystem::path& folder) {
  Impl& m = *impl_;
  std::error_code ec;
  std::filesystem::path key = std::filesystem::weakly_canonical(folder, ec);
  if (ec) key = folder;
  if (auto it = m.sprite_by_folder.find(key); it != m.sprite_by_folder.end()) return {it->second};
  runtime::SpriteTexels texels = runtime::load_sprite_texels(folder);
  if (std::abs(texels.view_angle_deg - m.view_angle_deg) > 1e-6)
    throw Error(ErrorKind::input, folder.string() + ": view_angle_deg: the sprite was pre-rendered at " +
                                      std::to_string(texels.view_angle_deg) + " degrees, this Runtime draws at " +
                                      std::to_string(m.view_angle_deg) + " (re-render it with --angle)");
  const runtime::SpriteId id = m.pages->add(folder.filename().string(), texels);
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (const runtime::FacingTexels& f : texels.facings)
    for (uint32_t y = 0; y < f.height; ++y)
      for (uint32_t x = 0; x < f.width; ++x) {
        const runtime::DecodedTexel t = runtime::decode_texel(texels, f, x, y);
        if (t.covered) lo = glm::min(lo, t.offset), hi = glm::max(hi, t.offset);
      }
  if (!(hi.x >= lo.x)) lo = hi = glm::dvec3(0.0);
  const uint64_t handle = m.sprites_map.insert(0, id.index);
  if (m.sprites.size() <= id.index) m.sprites.resize(id.index + 1);
  m.sprites[id.index] = {handle, key, lo, hi};
  m.sprite_by_folder[key] = handle;
  return {handle};
}

void Runtime::unload_sprite(SpriteHandle sprite) {
  Impl& m = *impl_;
  const runtime::SpriteId id = m.sprite_id(sprite);
  size_t users = 0;
  for (const runtime::DrawObject& d : m.objects) users += d.sprite == id;
  if (users)
    throw usage("unload_sprite: " + std::to_string(users) + " object(s) still show sprite \"" +
                m.pages->sprite(id).name + "\": destroy them first");
  m.pages->remove(id);
  m.sprite_by_folder.erase(m.sprites[id.index].key);
  m.sprites[id.index] = {};
  m.sprites_map.erase(sprite.id);
}

size_t Runtime::sprite_count() const { return impl_->pages->sprite_count(); }
uint32_t Runtime::sprite_page_count() const { return impl_->pages->page_count(); }

SpriteInfo Runtime::sprite_info(SpriteHandle sprite) const {
  const runtime::PagedSprite& s = impl_->paged(sprite);
  SpriteInfo i;
  i.name = s.name;
  i.width = s.width, i.height = s.height;
  const runtime::Pose rest = s.poses.front();
  i.facings = rest.facing_count;
  for (uint32_t f = 0; f < rest.facing_count; ++f) i.facing_degrees.push_back(s.facings[rest.first_facing + f].facing_deg);
  for (const runtime::AnimationClip& clip : s.animations)
    i.animations.push_back({clip.name, clip.fps, clip.frames, clip.duration_s});
  i.box_min = from_glm(s.box_min), i.box_max = from_glm(s.box_max);
  const Impl::SpriteRecord& record = impl_->sprites[impl_->sprite_id(sprite).index];
  i.texel_min = from_glm(record.texel_min), i.texel_max = from_glm(record.texel_max);
  i.view_angle_deg = s.view_angle_deg;
  return i;
}

ObjectHandle Runtime::create_object(const ObjectDesc& desc) {
  Impl& m = *impl_;
  const runtime::SpriteId sprite = m.sprite_id(desc.sprite);
  if (m.objects.size() >= current_limits().objects)
    throw usage("create_object: " + std::to_string(m.objects.size()) + " objects are alive, " +
                limit_hint("objects", current_limits().objects));
  if (!finite(desc.position)) throw usage("ObjectDesc.position: must be finite");
  if (!std::isfinite(desc.rotation_deg)) throw usage("ObjectDesc.rotation_deg: must be finite");
  runtime::DrawObject d{sprite, to_glm(desc.position), desc.rotation_deg, {}};
  if (desc.clipped) {
    if (!finite(desc.clip.min) || !finite(desc.clip.max)) throw usage("ObjectDesc.clip: must be finite");
    if (!(desc.clip.max.x >= desc.clip.min.x && desc.clip.max.y >= desc.clip.min.y && desc.clip.max.z >= desc.clip.min.z))
      throw usage("ObjectDesc.clip: max must be >= min on every axis (as a scene's clip_box)");
    d.clip = runtime::ClipBox{to_glm(desc.clip.min), to_glm(desc.clip.max)};
  }
  m.objects.push_back(d);
  m.playback.emplace_back();
  const uint64_t id = m.objects_map.insert(0, uint32_t(m.objects.size() - 1));
  m.object_slots.push_back(SlotMap::slot_of(id));
  return {id};
}

void Runtime::destroy_object(ObjectHandle object) {
  Impl& m = *impl_;
  SlotMap::Entry* e = m.objects_map.find(object.id);
  if (!e) throw usage("destroy_object: object handle " + std::to_string(object.id) + " names no object");
  const uint32_t dense = e->dense;
  m.objects_map.erase(object.id);
  std::swap(m.playback[dense], m.playback.back());  // the same move erase_dense makes in objects
  m.playback.pop_back();
  erase_dense(m.objects, m.object_slots, dense, m.objects_map);
}

void Runtime::play(ObjectHandle object, const std::string& animation, const PlayDesc& play) {
  Impl& m = *impl_;
  const uint32_t i = m.object_index(object);
  if (!std::isfinite(play.speed)) throw usage("PlayDesc.speed: must be finite");
  if (!std::isfinite(play.start_s)) throw usage("PlayDesc.start_s: must be finite");
  const runtime::PagedSprite& sprite = m.pages->sprite(m.objects[i].sprite);
  const std::optional<uint32_t> clip = runtime::find_animation(sprite.animations, animation);
  if (!clip) {
    const std::string names = runtime::animation_names(sprite.animations);
    throw usage("play: sprite \"" + sprite.name + "\" has no animation \"" + animation + "\" (it has " +
                (names.empty() ? std::string("none: pre-render it with --animation") : names) + ")");
  }
  m.playback[i] = {int32_t(*clip), play.start_s, play.speed, play.loop};
  m.pose_object(i);
}

void Runtime::stop(ObjectHandle object) {
  Impl& m = *impl_;
  const uint32_t i = m.object_index(object);
  m.playback[i] = {};
  m.pose_object(i);
}

void Runtime::set_animation_time(ObjectHandle object, double time_s) {
  Impl& m = *impl_;
  const uint32_t i = m.object_index(object);
  if (!std::isfinite(time_s)) throw usage("set_animation_time: the time must be finite");
  if (m.playback[i].clip < 0) throw usage("set_animation_time: the object plays no animation (play() first)");
  m.playback[i].time_s = time_s;
  m.pose_object(i);
}

void Runtime::update(double dt_s) {
  Impl& m = *impl_;
  if (!std::isfinite(dt_s)) throw usage("update: dt must be finite");
  for (uint32_t i = 0; i < m.objects.size(); ++i) {
    Impl::Playback& p = m.playback[i];
    if (p.clip < 0) continue;
    p.time_s += dt_s * p.speed;
    m.pose_object(i);
  }
}

void Runtime::set_position(ObjectHandle object, const Vec3& position) {
  if (!finite(position)) throw usage("set_position: the position must be finite");
  impl_->object(object).position = to_glm(position);
}

void Runtime::set_rotation(ObjectHandle object, double rotation_deg) {
  if (!std::isfinite(rotation_deg)) throw usage("set_rotation: the rotation must be finite");
  impl_->object(object).rotation_deg = rotation_deg;
}

ObjectDesc Runtime::object(ObjectHandle object) const {
  Impl& m = *impl_;
  const runtime::DrawObject& d = m.object(object);
  ObjectDesc o;
  o.sprite = {m.sprites[d.sprite.index].handle};
  o.position = from_glm(d.position);
  o.rotation_deg = d.rotation_deg;
  if (d.clip) o.clipped = true, o.clip = {from_glm(d.clip->min), from_glm(d.clip->max)};
  return o;
}

size_t Runtime::object_count() const { return impl_->objects.size(); }

LightHandle Runtime::create_light(const PointLightDesc& desc) { return impl_->add_light(to_point(desc, "PointLightDesc")); }

LightHandle Runtime::create_light(const SpotLightDesc& desc) {
  lighting::SpotLight s;
  s.light = to_point(desc.light, "SpotLightDesc.light");
  if (!finite(desc.direction) || (desc.direction.x == 0 && desc.direction.y == 0 && desc.direction.z == 0))
    throw usage("SpotLightDesc.direction: must be finite and non-zero");
  if (!(desc.outer_deg > 0.0f && desc.outer_deg <= 180.0f)) throw usage("SpotLightDesc.outer_deg: must be in (0, 180]");
  if (!(desc.inner_deg >= 0.0f && desc.inner_deg <= 180.0f)) throw usage("SpotLightDesc.inner_deg: must be in [0, 180]");
  s.direction = to_glm(desc.direction);
  s.inner_deg = desc.inner_deg;
  s.outer_deg = desc.outer_deg;
  return impl_->add_light(s);
}

LightHandle Runtime::create_light(const DirectionalLightDesc& desc) {
  if (!finite(desc.toward) || (desc.toward.x == 0 && desc.toward.y == 0 && desc.toward.z == 0))
    throw usage("DirectionalLightDesc.toward: must be finite and non-zero");
  if (!finite_non_negative(desc.colour)) throw usage("DirectionalLightDesc.colour: must be finite and >= 0");
  if (!std::isfinite(desc.intensity) || desc.intensity < 0) throw usage("DirectionalLightDesc.intensity: must be >= 0");
  if (!std::isfinite(desc.shadow_softness) || desc.shadow_softness < 0)
    throw usage("DirectionalLightDesc.shadow_softness: must be finite and >= 0");
  lighting::DirectionalLight d;
  d.toward = to_glm(desc.toward);
  d.colour = to_glm(desc.colour);
  d.intensity = desc.intensity;
  d.shadow = {desc.shadows, desc.shadow_softness};
  return impl_->add_light(d);
}

void Runtime::destroy_light(LightHandle light) {
  Impl& m = *impl_;
  SlotMap::Entry& e = m.light(light);
  const uint8_t kind = e.kind;
  const uint32_t dense = e.dense;
  m.lights_map.erase(light.id);
  if (kind == kPoint) erase_dense(m.lights.point, m.light_slots[kPoint], dense, m.lights_map);
  if (kind == kSpot) erase_dense(m.lights.spot, m.light_slots[kSpot], dense, m.lights_map);
  if (kind == kDirectional) erase_dense(m.lights.directional, m.light_slots[kDirectional], dense, m.lights_map);
}

void Runtime::set_light_position(LightHandle light, const Vec3& position) {
  if (!finite(position)) throw usage("set_light_position: the position must be finite");
  impl_->movable_light(light, "set_light_position").position = to_glm(position);
}

void Runtime::set_light_intensity(LightHandle light, float intensity) {
  if (!std::isfinite(intensity) || intensity < 0) throw usage("set_light_intensity: must be finite and >= 0");
  Impl& m = *impl_;
  SlotMap::Entry& e = m.light(light);
  if (e.kind == kDirectional)
    m.lights.directional[e.dense].intensity = intensity;
  else
    m.movable_light(light, "set_light_intensity").intensity = intensity;
}

void Runtime::set_light_colour(LightHandle light, const Rgb& colour) {
  if (!finite_non_negative(colour)) throw usage("set_light_colour: must be finite and >= 0");
  Impl& m = *impl_;
  SlotMap::Entry& e = m.light(light);
  if (e.kind == kDirectional)
    m.lights.directional[e.dense].colour = to_glm(colour);
  else
    m.movable_light(light, "set_light_colour").colour = to_glm(colour);
}

void Runtime::set_light_shadows(LightHandle light, bool shadows, float softness) {
  Impl& m = *impl_;
  if (!std::isfinite(softness) || softness < 0) throw usage("set_light_shadows: the softness must be finite and >= 0");
  SlotMap::Entry& e = m.light(light);
  lighting::Shadow& shadow = e.kind == kDirectional ? m.lights.directional[e.dense].shadow
                                                    : m.movable_light(light, "set_light_shadows").shadow;
  m.check_casting(shadows && !shadow.enabled);
  shadow = {shadows, softness};
}

size_t Runtime::light_count() const {
  const lighting::LightSet& l = impl_->lights;
  return l.point.size() + l.spot.size() + l.directional.size();
}

void Runtime::set_lighting(const LightingDesc& lighting) {
  if (!finite_non_negative(lighting.ambient)) throw usage("LightingDesc.ambient: must be finite and >= 0");
  if (!finite_non_negative(lighting.background)) throw usage("LightingDesc.background: must be finite and >= 0");
  if (!(std::isfinite(lighting.exposure) && lighting.exposure > 0)) throw usage("LightingDesc.exposure: must be > 0");
  if (!(std::isfinite(lighting.shadow_thickness) && lighting.shadow_thickness > 0))
    throw usage("LightingDesc.shadow_thickness: must be > 0");
  if (!(std::isfinite(lighting.shadow_reach) && lighting.shadow_reach > 0))
    throw usage("LightingDesc.shadow_reach: must be > 0");
  impl_->lighting = lighting;
  impl_->lights.ambient.colour = to_glm(lighting.ambient);
  impl_->lights.shadows = {lighting.shadow_thickness, lighting.shadow_reach};
}
const LightingDesc& Runtime::lighting() const { return impl_->lighting; }

void Runtime::set_camera(const Camera& camera) {
  if (!finite(camera.centre)) throw usage("Camera.centre: must be finite");
  if (!(std::isfinite(camera.zoom) && camera.zoom > 0)) throw usage("Camera.zoom: must be > 0");
  if (camera.placement != Placement::pixel && camera.placement != Placement::exact)
    throw usage("Camera.placement: must be Placement::pixel or Placement::exact");
  impl_->camera = camera;
}
const Camera& Runtime::camera() const { return impl_->camera; }
double Runtime::view_angle_deg() const { return impl_->view_angle_deg; }

void Runtime::world_to_screen(const Vec3& world, double& x, double& y) const {
  glm::dvec2 s = lighting::to_screen(impl_->screen_view(), to_glm(world));
  x = s.x, y = s.y;
}

Vec3 Runtime::screen_to_world(double x, double y, double z) const {
  std::optional<glm::dvec3> p = lighting::from_screen(impl_->screen_view(), {x, y}, z);
  if (!p) throw usage("screen_to_world: a side view (angle 0) shows the ground edge-on");
  return from_glm(*p);
}

Runtime::SceneContents Runtime::load_scene(const std::filesystem::path& scene_file) {
  Impl& m = *impl_;
  scene::Scene s = runtime::read_scene_file(scene_file);
  if (std::abs(s.view.angle_deg - m.view_angle_deg) > 1e-6)
    throw scene::SceneFormatError(scene_file, "view.angle_deg",
                                  std::to_string(s.view.angle_deg) + " degrees, this Runtime draws at " +
                                      std::to_string(m.view_angle_deg));
  std::map<std::string, SpriteHandle> by_name;
  for (size_t i = 0; i < s.sprites.size(); ++i) {
    try {
      by_name[s.sprites[i].name] = load_sprite(scene::sprite_folder(scene_file, s.sprites[i]));
    } catch (const Error& e) {
      throw scene::SceneFormatError(scene_file, "sprites[" + std::to_string(i) + "]",
                                    "sprite \"" + s.sprites[i].name + "\": " + e.what());
    }
  }
  // Every object resolved before any is created: a bad scene adds no objects or lights.
  std::vector<ObjectDesc> descs;
  for (size_t i = 0; i < s.objects.size(); ++i) {
    const scene::SceneObject& o = s.objects[i];
    auto it = by_name.find(o.sprite);
    if (it == by_name.end())
      throw scene::SceneFormatError(scene_file, "objects[" + std::to_string(i) + "].sprite",
                                    "no sprite named \"" + o.sprite + "\"");
    ObjectDesc d;
    d.sprite = it->second;
    d.position = from_glm(o.position);
    d.rotation_deg = o.rotation_deg;
    if (o.clip_box) d.clipped = true, d.clip = {from_glm(o.clip_box->min), from_glm(o.clip_box->max)};
    descs.push_back(d);
  }
  for (size_t i = 0; i < s.objects.size(); ++i) {
    if (!s.objects[i].animation) continue;
    const runtime::PagedSprite& sprite = m.paged(descs[i].sprite);
    if (!runtime::find_animation(sprite.animations, s.objects[i].animation->name))
      throw scene::SceneFormatError(scene_file, "objects[" + std::to_string(i) + "].animation.name",
                                    "sprite \"" + s.objects[i].sprite + "\" has no animation \"" +
                                        s.objects[i].animation->name + "\"");
  }
  SceneContents out;
  for (size_t i = 0; i < descs.size(); ++i) {
    out.objects.push_back(create_object(descs[i]));
    if (const std::optional<scene::SceneAnimation>& a = s.objects[i].animation)
      play(out.objects.back(), a->name, {a->speed, a->loop, a->start_s});
  }
  const lighting::LightSet lights = scene::lights_at(s, 0.0);
  for (const auto& l : lights.point) out.lights.push_back(m.add_light(l));
  for (const auto& l : lights.spot) out.lights.push_back(m.add_light(l));
  for (const auto& l : lights.directional) out.lights.push_back(m.add_light(l));
  const lighting::Options options = scene::lighting_options(s);
  LightingDesc lit;
  lit.model = options.mode == lighting::Mode::extended ? LightingModel::extended : LightingModel::paper;
  lit.ambient = {lights.ambient.colour.r, lights.ambient.colour.g, lights.ambient.colour.b};
  lit.exposure = options.exposure;
  lit.tone_map = options.tone_map == lighting::ToneMap::reinhard      ? ToneMap::reinhard
                 : options.tone_map == lighting::ToneMap::aces_fitted ? ToneMap::aces_fitted
                                                                      : ToneMap::clamp;
  lit.specular = scene::specular_enabled(s);
  lit.background = {float(s.output.background.x), float(s.output.background.y), float(s.output.background.z)};
  lit.shadow_thickness = s.lighting.shadows.thickness;
  lit.shadow_reach = s.lighting.shadows.reach;
  set_lighting(lit);
  m.camera = {{s.view.center_x, s.view.center_y, 0.0},
              s.view.zoom,
              s.view.placement == view::Placement::exact ? Placement::exact : Placement::pixel};
  return out;
}

bool Runtime::poll() {
  Impl& m = *impl_;
  m.require_owned("poll");
  if (!m.window) return true;
  m.window->poll_events();
  return !m.window->should_close();
}

bool Runtime::key_down(Key key) const {
  Impl& m = *impl_;
  m.require_owned("key_down");
  if (!m.window) return false;
  static constexpr int kGlfw[] = {GLFW_KEY_LEFT, GLFW_KEY_RIGHT, GLFW_KEY_UP,    GLFW_KEY_DOWN,       GLFW_KEY_W,  GLFW_KEY_A,
                                  GLFW_KEY_S,    GLFW_KEY_D,     GLFW_KEY_Q,     GLFW_KEY_E,          GLFW_KEY_SPACE,
                                  GLFW_KEY_ENTER, GLFW_KEY_ESCAPE, GLFW_KEY_LEFT_SHIFT, GLFW_KEY_F1, GLFW_KEY_F2};
  const size_t k = size_t(key);
  if (k >= std::size(kGlfw)) throw usage("key_down: unknown key " + std::to_string(k));
  return glfwGetKey(m.window->handle(), kGlfw[k]) == GLFW_PRESS;
}

FrameInfo Runtime::draw() {
  Impl& m = *impl_;
  m.require_owned("draw");
  if (m.offscreen) {
    m.ensure_renderer(VK_FORMAT_R8G8B8A8_UNORM);
    runtime::FrameDesc frame = m.frame_desc(0);
    runtime::FrameStats stats;
    m.offscreen->render([&](VkCommandBuffer cmd, const gpu::FrameTarget& target) {
      stats = m.renderer->record(cmd, target, frame);
    });
    return m.last_info = m.to_info(stats);
  }
  runtime::FrameStats stats;
  bool drawn = false;
  platform::FrameResult result = m.swapchain->draw([&](VkCommandBuffer cmd, const gpu::FrameTarget& target) {
    m.ensure_renderer(target.color_format);
    runtime::FrameDesc frame = m.frame_desc(m.swapchain->frame_slot());
    stats = m.renderer->record(cmd, target, frame);
    drawn = true;
  });
  if (result == platform::FrameResult::presented && drawn) m.last_info = m.to_info(stats);
  return m.last_info;
}

Image Runtime::read_image() {
  Impl& m = *impl_;
  m.require_owned("read_image");
  CpuImage c;
  if (m.offscreen) {
    c = m.offscreen->read_color();
  } else {
    m.swapchain->request_capture();
    for (int attempt = 0; attempt < 3; ++attempt) {
      draw();
      if (std::optional<CpuImage> shot = m.swapchain->take_capture()) {
        c = std::move(*shot);
        break;
      }
    }
    if (c.pixels.empty())
      throw Error(ErrorKind::gpu, "read_image: the window presented nothing to read back (minimised?)");
  }
  if (c.channels != 4 || c.type != PixelType::u8)
    throw Error(ErrorKind::gpu, "read_image: the target did not read back as 8-bit RGBA");
  Image out;
  out.width = c.width, out.height = c.height;
  out.rgba.resize(c.pixels.size());
  std::transform(c.pixels.begin(), c.pixels.end(), out.rgba.begin(), [](std::byte b) { return uint8_t(b); });
  return out;
}

VkExtent2D Runtime::extent() const { return impl_->current_extent(); }

FrameInfo Runtime::record(VkCommandBuffer cmd, const EmbeddedTarget& target, uint32_t frame_slot) {
  Impl& m = *impl_;
  if (!m.embedded) throw usage("record: this Runtime owns its device (RuntimeDesc); use draw()");
  if (!cmd || !target.image || !target.view) throw usage("record: the command buffer, image and view are required");
  if (target.extent.width == 0 || target.extent.height == 0) throw usage("record: EmbeddedTarget.extent is empty");
  if (frame_slot >= m.frames_in_flight)
    throw usage("record: frame_slot " + std::to_string(frame_slot) + " >= frames_in_flight " +
                std::to_string(m.frames_in_flight));
  gpu::FrameTarget t;
  t.color_image = target.image;
  t.color_view = target.view;
  t.color_format = m.embedded_format;
  t.extent = target.extent;
  m.last_extent = target.extent;
  runtime::FrameDesc frame = m.frame_desc(frame_slot);
  return m.last_info = m.to_info(m.renderer->record(cmd, t, frame));
}

std::string Runtime::device_name() const { return impl_->device->info().name; }

uint32_t Runtime::validation_messages() const {
  return impl_->instance ? impl_->instance->validation_counts().total() : 0;
}

void write_png(const std::filesystem::path& file, const Image& image) {
  if (image.width == 0 || image.height == 0 || image.rgba.size() != size_t(image.width) * image.height * 4)
    throw usage("write_png: " + file.string() + ": the image's size and its pixels disagree");
  CpuImage c = CpuImage::make(image.width, image.height, 4, PixelType::u8);
  std::transform(image.rgba.begin(), image.rgba.end(), c.pixels.begin(), [](uint8_t v) { return std::byte(v); });
  write_image_file(file, c);
}

void set_limits(const Limits& limits) {
  if (!limits.image_side || !limits.file_bytes || !limits.text_file_bytes || !limits.triangles || !limits.lights ||
      !limits.objects || !limits.sprite_pages)
    throw usage("set_limits: every limit must be at least 1 (" + to_string(limits) + ")");
  set_current_limits(limits);
}

Limits limits() { return current_limits(); }

}  // namespace relume
