#include "engine/runtime/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "engine/gpu/context.h"
#include "engine/gpu/error.h"
#include "engine/runtime/set_layouts.h"
#include "relume/push/sprite.h"
#include "relume/runtime.h"
#include "relume_shaders/fullscreen_vert.h"
#include "relume_shaders/lighting_resolve_frag.h"
#include "relume_shaders/sprite_forward_frag.h"
#include "relume_shaders/sprite_gbuffer_frag.h"
#include "relume_shaders/sprite_vert.h"

namespace relume::runtime {

namespace {

constexpr VkFormat kGBufferFormats[3] = {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R16G16B16A16_SNORM,
                                         VK_FORMAT_R32G32B32A32_SFLOAT};
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
enum PipelineKind { kGBufferPipeline = 0, kResolvePipeline = 1, kForwardPipeline = 2 };

bool is_srgb(VkFormat f) {
  return f == VK_FORMAT_R8G8B8A8_SRGB || f == VK_FORMAT_B8G8R8A8_SRGB || f == VK_FORMAT_A8B8G8R8_SRGB_PACK32;
}

// A host-visible buffer that grows (never shrinks) to what a frame needs.
struct GrowBuffer {
  gpu::Buffer buffer;
  VkBufferUsageFlags usage = 0;
  const char* name = "";
  // True when the buffer was (re)created, so its descriptor must be written again.
  bool reserve(const gpu::Device& device, VkDeviceSize bytes) {
    bytes = std::max<VkDeviceSize>(bytes, 256);
    if (buffer.buffer && buffer.size >= bytes) return false;
    VkDeviceSize size = std::max(bytes, buffer.size * 2);
    buffer = gpu::create_buffer(device, {.size = size, .usage = usage, .memory = gpu::MemoryUse::upload, .debug_name = name});
    return true;
  }
  template <class T>
  void write(std::span<const T> data) {
    if (!data.empty()) std::memcpy(buffer.mapped, data.data(), data.size_bytes());
  }
};

gpu::vec4 v4(const glm::dvec3& v, double w = 0.0) { return {float(v.x), float(v.y), float(v.z), float(w)}; }

// The tile lists as one array: offsets shifted past themselves, then the light indices.
void flatten(const lighting::TileLists& lists, std::vector<uint32_t>& out) {
  const uint32_t n = uint32_t(lists.offsets.size());
  out.resize(n + lists.indices.size());
  for (uint32_t i = 0; i < n; ++i) out[i] = lists.offsets[i] + n;
  std::copy(lists.indices.begin(), lists.indices.end(), out.begin() + n);
}

}  // namespace

glm::dvec2 snapped_origin(const lighting::View& view, double origin_x, double origin_y, const glm::dvec3& position) {
  const glm::dvec2 origin = view.zoom * glm::dvec2(origin_x, origin_y);
  return glm::round(lighting::to_screen(view, position) - origin) + origin;
}

glm::dvec2 snapped_origin(const lighting::View& view, const PagedSprite& sprite, const glm::dvec3& position) {
  return snapped_origin(view, sprite.origin_x, sprite.origin_y, position);
}

uint32_t nearest_facing(const PagedSprite& sprite, double rotation_deg) {
  uint32_t best = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  for (uint32_t i = 0; i < sprite.facings.size(); ++i) {
    double d = std::fmod(std::abs(sprite.facings[i].facing_deg - rotation_deg), 360.0);
    d = std::min(d, 360.0 - d);
    if (d < best_distance - 1e-9) best_distance = d, best = i;
  }
  return best;
}

struct Renderer::Slot {
  GrowBuffer uniforms{{}, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, "frame uniforms"};
  GrowBuffer buffers[6] = {{{}, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "directional lights"},
                           {{}, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "point lights"},
                           {{}, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "spot lights"},
                           {{}, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "point-light tiles"},
                           {{}, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "spot-light tiles"},
                           {{}, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "sprite objects"}};
  VkDescriptorSet set = VK_NULL_HANDLE;
};

struct Renderer::GBuffer {
  VkExtent2D extent{};
  gpu::Image color[3];
  gpu::Image depth;
  VkDescriptorSet set = VK_NULL_HANDLE;
};

Renderer::Renderer(const gpu::Device& device, const SpritePages& pages, const RendererDesc& desc)
    : device_(device), pages_(pages), desc_(desc) {
  if (desc_.frames_in_flight == 0) desc_.frames_in_flight = 1;
  if (desc_.tile_size <= 0) desc_.tile_size = 16;
  frame_bindings_ = frame_set_bindings();
  texture_bindings_ = texture_set_bindings();
  frame_layout_ = create_set_layout(device.get(), frame_bindings_, "frame set");
  gbuffer_layout_ = create_set_layout(device.get(), texture_bindings_, "G-buffer set");
  const uint32_t n = desc_.frames_in_flight;
  VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, n},
                                  {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 6 * n},
                                  {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, gpu::kPageTextureCount}};
  pool_ = gpu::create_descriptor_pool(device, {.max_sets = n + 1, .sizes = sizes});
  sampler_ = gpu::create_sampler(device, {.filter = VK_FILTER_NEAREST});
  for (uint32_t i = 0; i < n; ++i) {
    auto slot = std::make_unique<Slot>();
    slot->set = gpu::allocate_descriptor_set(device, pool_.get(), frame_layout_.get());
    slots_.push_back(std::move(slot));
  }
  gbuffer_ = std::make_unique<GBuffer>();
  gbuffer_->set = gpu::allocate_descriptor_set(device, pool_.get(), gbuffer_layout_.get());
}

Renderer::~Renderer() = default;

void Renderer::ensure_gbuffer(VkExtent2D extent) {
  if (gbuffer_->extent.width == extent.width && gbuffer_->extent.height == extent.height) return;
  if (gbuffer_->extent.width != 0) device_.wait_idle();  // the old images may still be read
  const char* names[3] = {"G-buffer albedo", "G-buffer normal", "G-buffer position"};
  for (int i = 0; i < 3; ++i)
    gbuffer_->color[i] = gpu::create_image(device_, {.width = extent.width, .height = extent.height,
                                                     .format = kGBufferFormats[i],
                                                     .usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                                                     .debug_name = names[i]});
  gbuffer_->depth = gpu::create_image(device_, {.width = extent.width, .height = extent.height, .format = kDepthFormat,
                                                .usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                                                .debug_name = "G-buffer depth"});
  for (uint32_t i = 0; i < 3; ++i)
    gpu::write_combined_image_sampler(device_, gbuffer_->set, i, gbuffer_->color[i].view.get(), sampler_.get());
  gbuffer_->extent = extent;
}

const gpu::Pipeline& Renderer::pipeline(int kind, std::span<const gpu::SpecValue> spec) {
  std::vector<uint32_t> key{uint32_t(kind)};
  for (const gpu::SpecValue& s : spec) key.push_back(s.value);
  auto it = pipelines_.find(key);
  if (it != pipelines_.end()) return it->second;

  gpu::SetBindings sets[2] = {frame_bindings_, texture_bindings_};
  gpu::GraphicsPipelineDesc d;
  d.specialization = spec;
  d.declared_sets = sets;
  d.depth_format = kDepthFormat;
  if (kind == kGBufferPipeline) {
    d.vertex = &shaders::sprite_vert;
    d.fragment = &shaders::sprite_gbuffer_frag;
    d.color_formats = kGBufferFormats;
    d.depth_test = true;
    d.depth_write = true;
    d.depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
    d.debug_name = "sprite G-buffer pipeline";
  } else if (kind == kResolvePipeline) {
    d.vertex = &shaders::fullscreen_vert;
    d.fragment = &shaders::lighting_resolve_frag;
    d.color_format = desc_.color_format;
    d.debug_name = "lighting pipeline";
  } else {
    d.vertex = &shaders::sprite_vert;
    d.fragment = &shaders::sprite_forward_frag;
    d.color_format = desc_.color_format;
    d.depth_test = true;
    d.depth_write = false;
    d.depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
    d.blend = gpu::Blend::straight_alpha;
    d.debug_name = "sprite forward pipeline";
  }
  return pipelines_.emplace(key, gpu::create_graphics_pipeline(device_, d)).first->second;
}

FrameStats Renderer::record(VkCommandBuffer cmd, const gpu::FrameTarget& target, const FrameDesc& frame) {
  const auto start = std::chrono::steady_clock::now();
  FrameStats stats;
  if (frame.frame_slot >= slots_.size())
    throw std::invalid_argument("renderer: frame slot " + std::to_string(frame.frame_slot) + " >= frames in flight");
  if (!(frame.view.zoom > 0.0) || !std::isfinite(frame.view.zoom))
    throw std::invalid_argument("renderer: the view's zoom must be > 0");
  if (target.extent.width == 0 || target.extent.height == 0)
    throw std::invalid_argument("renderer: the target has no area (a minimised window draws no frame)");
  if (target.color_format != VK_FORMAT_UNDEFINED && target.color_format != desc_.color_format)
    throw std::invalid_argument("renderer: the target's format differs from RendererDesc::color_format (pipelines "
                                "and the sRGB handling are built for the latter)");
  ensure_gbuffer(target.extent);
  Slot& slot = *slots_[frame.frame_slot];
  static const lighting::LightSet no_lights;
  const lighting::LightSet& lights = frame.lights ? *frame.lights : no_lights;
  const double width = target.extent.width, height = target.extent.height;
  const double zoom = frame.view.zoom;
  const lighting::View lv{frame.view.angle_deg, frame.view.centre, zoom, int(target.extent.width),
                          int(target.extent.height)};
  const glm::dvec3 view_dir = lighting::view_direction(frame.view.angle_deg);
  const bool extended = frame.options.mode == lighting::Mode::extended;

  // ---- objects: facing, screen quad, clip box, camera-relative position (all in double) ----
  struct Prepared {
    gpu::SpriteObject data;
    uint32_t page;
    double t_origin;
    bool opaque, translucent;
  };
  std::vector<Prepared> prepared;
  prepared.reserve(frame.objects.size());
  double t_min = std::numeric_limits<double>::infinity(), t_max = -t_min;
  bool any_glossy = false;
  for (const DrawObject& object : frame.objects) {
    if (object.sprite >= pages_.sprite_count())
      throw std::invalid_argument("renderer: no sprite " + std::to_string(object.sprite));
    const PagedSprite& sprite = pages_.sprite(object.sprite);
    if (std::abs(sprite.view_angle_deg - frame.view.angle_deg) > 1e-6)
      throw ViewAngleMismatch(sprite.name + ": pre-rendered at a view angle of " + std::to_string(sprite.view_angle_deg) +
                              " degrees, but the view is at " + std::to_string(frame.view.angle_deg) +
                              " degrees (re-render it with --angle)");
    if (sprite.facings.empty()) {
      ++stats.objects_culled;
      continue;
    }
    const PagedFacing& f = sprite.facings[nearest_facing(sprite, object.rotation_deg)];
    if (f.empty) {
      ++stats.objects_culled;
      continue;
    }
    // The image's corner snapped to the pixel grid: at zoom 1 every texel centre then falls on a pixel
    // centre (no texel skipped or doubled, whatever the view centre); positions keep their exact world
    // values, only where the image lands moves, by less than half a pixel.
    const glm::dvec2 o = snapped_origin(lv, sprite, object.position);
    double x0 = o.x + zoom * (f.trim_x - sprite.origin_x), y0 = o.y + zoom * (f.trim_y - sprite.origin_y);
    double x1 = x0 + zoom * f.rect.w, y1 = y0 + zoom * f.rect.h;
    glm::dvec3 clip_min(-1e30), clip_max(1e30);
    if (object.clip) {
      clip_min = object.clip->min;
      clip_max = object.clip->max;
      double cx0 = 1e300, cy0 = 1e300, cx1 = -1e300, cy1 = -1e300;
      for (int c = 0; c < 8; ++c) {
        glm::dvec3 corner{c & 1 ? clip_max.x : clip_min.x, c & 2 ? clip_max.y : clip_min.y, c & 4 ? clip_max.z : clip_min.z};
        glm::dvec2 s = lighting::to_screen(lv, object.position + corner);
        cx0 = std::min(cx0, s.x), cy0 = std::min(cy0, s.y), cx1 = std::max(cx1, s.x), cy1 = std::max(cy1, s.y);
      }
      // Only pixels inside the clip box's projection are rasterized at all (the paper's culling).
      // (1 px of margin: the snapped image may sit up to half a pixel off the projection.)
      x0 = std::max(x0, std::floor(cx0) - 1.0), y0 = std::max(y0, std::floor(cy0) - 1.0);
      x1 = std::min(x1, std::ceil(cx1) + 1.0), y1 = std::min(y1, std::ceil(cy1) + 1.0);
    }
    if (x1 <= std::max(x0, 0.0) || y1 <= std::max(y0, 0.0) || x0 >= width || y0 >= height) {
      ++stats.objects_culled;
      continue;
    }
    // Image coordinates of a screen position, then page texels.
    auto u = [&](double sx) { return f.rect.x + (sprite.origin_x + (sx - o.x) / zoom - f.trim_x); };
    auto v = [&](double sy) { return f.rect.y + (sprite.origin_y + (sy - o.y) / zoom - f.trim_y); };
    const glm::dvec3 rel = object.position - frame.view.centre;
    Prepared p;
    p.data.screen_rect = {float(x0), float(y0), float(x1), float(y1)};
    p.data.texel_rect = {float(u(x0)), float(v(y0)), float(u(x1)), float(v(y1))};
    p.data.position = v4(rel);
    p.data.box_min = v4(sprite.box_min);
    p.data.box_size = v4(sprite.box_max - sprite.box_min);
    // The clip box in the offset texture's own space (0..1 over the sprite's box), computed in double,
    // so texels exactly on a clip plane are decided as the reference decides them.
    const glm::dvec3 box_size = sprite.box_max - sprite.box_min;
    p.data.clip_min = v4(glm::clamp((clip_min - sprite.box_min) / box_size, glm::dvec3(-1e30), glm::dvec3(1e30)));
    p.data.clip_max = v4(glm::clamp((clip_max - sprite.box_min) / box_size, glm::dvec3(-1e30), glm::dvec3(1e30)));
    p.page = f.page;
    p.t_origin = glm::dot(rel, view_dir);
    p.opaque = f.has_opaque;
    p.translucent = f.has_translucent;
    for (int c = 0; c < 8; ++c) {
      glm::dvec3 corner{c & 1 ? sprite.box_max.x : sprite.box_min.x, c & 2 ? sprite.box_max.y : sprite.box_min.y,
                        c & 4 ? sprite.box_max.z : sprite.box_min.z};
      double t = glm::dot(rel + corner, view_dir);
      t_min = std::min(t_min, t), t_max = std::max(t_max, t);
    }
    any_glossy |= sprite.glossy;
    prepared.push_back(p);
  }
  stats.objects_drawn = uint32_t(prepared.size());
  if (!(t_max > t_min)) t_min = -1.0, t_max = 1.0;
  t_min -= 1.0, t_max += 1.0;

  // Opaque pass in page order (fewest set binds; depth testing makes order irrelevant); forward pass
  // back to front, for blending.
  std::vector<uint32_t> order(prepared.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return prepared[a].page < prepared[b].page; });
  std::vector<gpu::SpriteObject> objects;
  objects.reserve(order.size());
  std::vector<uint32_t> buffer_index(prepared.size());
  for (uint32_t i = 0; i < order.size(); ++i) {
    buffer_index[order[i]] = i;
    objects.push_back(prepared[order[i]].data);
  }
  std::vector<uint32_t> back_to_front;
  for (uint32_t i : order)
    if (prepared[i].translucent) back_to_front.push_back(i);
  std::stable_sort(back_to_front.begin(), back_to_front.end(),
                   [&](uint32_t a, uint32_t b) { return prepared[a].t_origin < prepared[b].t_origin; });

  // ---- lights: camera-relative, binned per screen tile ----
  double threshold = lighting::kDefaultThreshold;
  if (extended) {
    auto key = std::make_pair(int(frame.options.tone_map), frame.options.exposure);
    auto it = display_slopes_.find(key);
    if (it == display_slopes_.end()) {
      lighting::Options o = frame.options;
      it = display_slopes_.emplace(key, lighting::display_slope(o)).first;
    }
    if (it->second > 0.0) threshold /= it->second;
  }
  // Specular can add more than the diffuse bound the binning radius assumes (albedo, N.L <= 1): up to
  // f0 (n + 8)/8 with f0 <= 1 and n <= 2^11, i.e. 257 times more. Glossy frames bin with that margin.
  const bool specular = extended && frame.specular && any_glossy;
  if (specular) threshold /= 1.0 + (std::exp2(11.0) + 8.0) / 8.0;
  std::vector<gpu::GpuDirectionalLight> directional;
  for (const lighting::DirectionalLight& d : lights.directional) {
    double len = glm::length(d.toward);
    if (!(len > 0.0)) continue;
    directional.push_back({v4(d.toward / len), v4(glm::dvec3(d.colour) * double(d.intensity))});
  }
  uint32_t falloffs = 0;
  auto gpu_point = [&](const lighting::PointLight& l) {
    falloffs |= 1u << uint32_t(l.falloff);
    // As the reference: a negative k means no falloff, a light of intensity <= 0 adds nothing.
    const double intensity = l.intensity > 0.0f ? double(l.intensity) : 0.0;
    return gpu::GpuPointLight{v4(l.position - frame.view.centre, double(uint32_t(l.falloff))),
                              v4(glm::dvec3(l.colour) * intensity), {std::max(l.k, 0.0f), l.range, 0.0f, 0.0f}};
  };
  std::vector<gpu::GpuPointLight> points;
  for (const lighting::PointLight& l : lights.point) points.push_back(gpu_point(l));
  std::vector<gpu::GpuSpotLight> spots;
  for (const lighting::SpotLight& s : lights.spot) {
    gpu::GpuPointLight base = gpu_point(s.light);
    double len = glm::length(s.direction);
    glm::dvec3 axis = len > 0.0 ? s.direction / len : glm::dvec3(0.0, 0.0, -1.0);
    double cos_outer = std::cos(double(s.outer_deg) * (M_PI / 180.0));
    double cos_inner = std::cos(double(s.inner_deg) * (M_PI / 180.0));
    gpu::GpuSpotLight g{base.position, base.radiance, base.falloff, v4(axis, cos_outer),
                        {float(cos_inner), cos_inner <= cos_outer ? 1.0f : 0.0f, 0.0f, 0.0f}};
    if (!(len > 0.0)) g.radiance = {0, 0, 0, 0};  // the reference: a spot without an axis adds nothing
    spots.push_back(g);
  }
  lighting::bin_point_lights(lights.point, lv, point_tiles_, desc_.tile_size, threshold);
  lighting::bin_spot_lights(lights.spot, lv, spot_tiles_, desc_.tile_size, threshold);
  lighting::BinStats ps = lighting::stats(point_tiles_), ss = lighting::stats(spot_tiles_);
  stats.max_lights_per_tile = ps.max_per_tile + ss.max_per_tile;
  stats.mean_lights_per_tile = ps.mean_per_tile + ss.mean_per_tile;
  stats.point_lights = uint32_t(points.size());
  stats.spot_lights = uint32_t(spots.size());
  stats.directional_lights = uint32_t(directional.size());
  std::vector<uint32_t> point_flat, spot_flat;
  flatten(point_tiles_, point_flat);
  flatten(spot_tiles_, spot_flat);

  gpu::FrameUniforms u{};
  u.screen = {float(width), float(height), float(1.0 / width), float(1.0 / height)};
  u.view_dir = v4(view_dir, frame.options.exposure);
  u.depth = {float(-1.0 / (t_max - t_min)), float(t_max / (t_max - t_min)), 0.0f, 0.0f};
  u.ambient = {lights.ambient.colour.r, lights.ambient.colour.g, lights.ambient.colour.b, 0.0f};
  u.background = {frame.background.r, frame.background.g, frame.background.b, 1.0f};
  u.tiles = {uint32_t(point_tiles_.tile_size), uint32_t(point_tiles_.tiles_x), uint32_t(point_tiles_.tiles_y), 0u};
  u.counts = {uint32_t(directional.size()), uint32_t(points.size()), uint32_t(spots.size()), uint32_t(objects.size())};

  // ---- per-frame buffers of this slot ----
  const VkDeviceSize sizes[6] = {directional.size() * sizeof(gpu::GpuDirectionalLight),
                                 points.size() * sizeof(gpu::GpuPointLight),
                                 spots.size() * sizeof(gpu::GpuSpotLight),
                                 point_flat.size() * sizeof(uint32_t),
                                 spot_flat.size() * sizeof(uint32_t),
                                 objects.size() * sizeof(gpu::SpriteObject)};
  if (slot.uniforms.reserve(device_, sizeof(u)))
    gpu::write_buffer_descriptor(device_, slot.set, gpu::kBindingFrameUniforms, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
                                 slot.uniforms.buffer.get());
  const uint32_t bindings[6] = {gpu::kBindingDirectional, gpu::kBindingPointLights, gpu::kBindingSpotLights,
                                gpu::kBindingPointTiles, gpu::kBindingSpotTiles, gpu::kBindingObjects};
  for (int i = 0; i < 6; ++i)
    if (slot.buffers[i].reserve(device_, sizes[i]))
      gpu::write_buffer_descriptor(device_, slot.set, bindings[i], VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                   slot.buffers[i].buffer.get());
  slot.uniforms.write(std::span<const gpu::FrameUniforms>(&u, 1));
  slot.buffers[0].write(std::span<const gpu::GpuDirectionalLight>(directional));
  slot.buffers[1].write(std::span<const gpu::GpuPointLight>(points));
  slot.buffers[2].write(std::span<const gpu::GpuSpotLight>(spots));
  slot.buffers[3].write(std::span<const uint32_t>(point_flat));
  slot.buffers[4].write(std::span<const uint32_t>(spot_flat));
  slot.buffers[5].write(std::span<const gpu::SpriteObject>(objects));

  // ---- pipelines for what this frame uses ----
  const bool from_buffer = desc_.object_path == ObjectPath::instance_buffer;
  const gpu::SpecValue spec[] = {
      {gpu::kSpecLightingMode, extended ? 1u : 0u},
      {gpu::kSpecDirectionalCount, uint32_t(directional.size())},
      {gpu::kSpecPointLights, points.empty() ? 0u : 1u},
      {gpu::kSpecSpotLights, spots.empty() ? 0u : 1u},
      {gpu::kSpecSpecular, specular ? 1u : 0u},
      {gpu::kSpecToneMap, uint32_t(frame.options.tone_map)},
      {gpu::kSpecFalloffs, falloffs ? falloffs : 1u},
      {gpu::kSpecObjectsFromBuffer, from_buffer ? 1u : 0u},
      {gpu::kSpecTargetSrgb, is_srgb(desc_.color_format) ? 1u : 0u},
  };
  // The G-buffer pass does no lighting: only the object path matters to it (fewer variants).
  const gpu::SpecValue gbuffer_spec[] = {{gpu::kSpecObjectsFromBuffer, from_buffer ? 1u : 0u}};
  const gpu::Pipeline& gbuffer_pipeline = pipeline(kGBufferPipeline, gbuffer_spec);
  const gpu::Pipeline& resolve_pipeline = pipeline(kResolvePipeline, spec);
  const gpu::Pipeline* forward_pipeline = back_to_front.empty() ? nullptr : &pipeline(kForwardPipeline, spec);

  // ---- recording ----
  const VkViewport viewport{0.0f, 0.0f, float(width), float(height), 0.0f, 1.0f};
  const VkRect2D scissor{{0, 0}, target.extent};
  for (const gpu::Image& image : gbuffer_->color)
    gpu::transition(cmd, image.get(), image.aspect,
                    {.from = VK_IMAGE_LAYOUT_UNDEFINED, .to = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                     .src_stage = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, .src_access = VK_ACCESS_2_NONE,
                     .dst_stage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     .dst_access = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT});
  const VkPipelineStageFlags2 depth_stages =
      VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
  const VkAccessFlags2 depth_access =
      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  gpu::transition(cmd, gbuffer_->depth.get(), gbuffer_->depth.aspect,
                  {.from = VK_IMAGE_LAYOUT_UNDEFINED, .to = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                   .src_stage = depth_stages, .src_access = depth_access,
                   .dst_stage = depth_stages, .dst_access = depth_access});

  VkRenderingAttachmentInfo color_attachments[3];
  for (int i = 0; i < 3; ++i) {
    color_attachments[i] = {VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    color_attachments[i].imageView = gbuffer_->color[i].view.get();
    color_attachments[i].imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color_attachments[i].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    color_attachments[i].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  }
  VkRenderingAttachmentInfo depth_attachment{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  depth_attachment.imageView = gbuffer_->depth.view.get();
  depth_attachment.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  depth_attachment.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  depth_attachment.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  depth_attachment.clearValue.depthStencil = {1.0f, 0};
  VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
  rendering.renderArea = scissor;
  rendering.layerCount = 1;
  rendering.colorAttachmentCount = 3;
  rendering.pColorAttachments = color_attachments;
  rendering.pDepthAttachment = &depth_attachment;
  vkCmdBeginRendering(cmd, &rendering);
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);

  uint32_t bound_page = UINT32_MAX;
  auto bind_pipeline = [&](const gpu::Pipeline& p) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.layout.get(), gpu::kSetFrame, 1, &slot.set, 0, nullptr);
    bound_page = UINT32_MAX;
    if (from_buffer && p.push_constant_size) {  // declared but unread on this path: defined anyway
      const gpu::SpritePush zero{};
      vkCmdPushConstants(cmd, p.layout.get(), p.push_constant_stages, 0, sizeof(zero), &zero);
    }
  };
  auto bind_page = [&](const gpu::Pipeline& p, uint32_t page) {
    if (page == bound_page) return;
    VkDescriptorSet set = pages_.page_set(page);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.layout.get(), gpu::kSetPage, 1, &set, 0, nullptr);
    bound_page = page;
    ++stats.page_binds;
  };
  auto draw_one = [&](const gpu::Pipeline& p, uint32_t index) {
    if (from_buffer) {
      vkCmdDraw(cmd, 6, 1, 0, buffer_index[index]);
    } else {
      vkCmdPushConstants(cmd, p.layout.get(), p.push_constant_stages, 0, sizeof(gpu::SpritePush),
                         &prepared[index].data);
      vkCmdDraw(cmd, 6, 1, 0, 0);
    }
    ++stats.draws;
  };

  if (!prepared.empty()) {
    bind_pipeline(gbuffer_pipeline);
    for (uint32_t i = 0; i < order.size();) {
      const uint32_t page = prepared[order[i]].page;
      bind_page(gbuffer_pipeline, page);
      if (from_buffer) {  // one instanced draw per run of objects on the same page
        uint32_t end = i;
        while (end < order.size() && prepared[order[end]].page == page) ++end;
        vkCmdDraw(cmd, 6, end - i, 0, i);
        ++stats.draws;
        i = end;
      } else {
        if (prepared[order[i]].opaque) draw_one(gbuffer_pipeline, order[i]);
        ++i;
      }
    }
  }
  vkCmdEndRendering(cmd);

  for (const gpu::Image& image : gbuffer_->color)
    gpu::transition(cmd, image.get(), image.aspect,
                    {.from = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, .to = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                     .src_stage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     .src_access = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                     .dst_stage = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                     .dst_access = VK_ACCESS_2_SHADER_SAMPLED_READ_BIT});
  gpu::transition(cmd, gbuffer_->depth.get(), gbuffer_->depth.aspect,
                  {.from = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, .to = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                   .src_stage = depth_stages, .src_access = depth_access,
                   .dst_stage = depth_stages, .dst_access = depth_access});

  VkRenderingAttachmentInfo target_attachment{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  target_attachment.imageView = target.color_view;
  target_attachment.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  target_attachment.loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;  // the lighting pass writes every pixel
  target_attachment.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  depth_attachment.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
  depth_attachment.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  rendering.colorAttachmentCount = 1;
  rendering.pColorAttachments = &target_attachment;
  vkCmdBeginRendering(cmd, &rendering);
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
  bind_pipeline(resolve_pipeline);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, resolve_pipeline.layout.get(), gpu::kSetGBuffer, 1,
                          &gbuffer_->set, 0, nullptr);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  if (forward_pipeline) {
    bind_pipeline(*forward_pipeline);
    for (uint32_t i : back_to_front) {
      bind_page(*forward_pipeline, prepared[i].page);
      draw_one(*forward_pipeline, i);
    }
  }
  vkCmdEndRendering(cmd);
  if (frame.overlay) {  // its own pass, colour only: overlays know nothing of the G-buffer's depth
    // The lit image's writes land before this scope loads it.
    gpu::transition(cmd, target.color_image, VK_IMAGE_ASPECT_COLOR_BIT,
                    {.from = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, .to = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                     .src_stage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     .src_access = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                     .dst_stage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     .dst_access = VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT});
    VkRenderingAttachmentInfo overlay_attachment = target_attachment;
    overlay_attachment.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
    VkRenderingInfo overlay_rendering = rendering;
    overlay_rendering.pDepthAttachment = nullptr;
    overlay_rendering.pColorAttachments = &overlay_attachment;
    vkCmdBeginRendering(cmd, &overlay_rendering);
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    frame.overlay(cmd, target);
    vkCmdEndRendering(cmd);
  }

  stats.cpu_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

}  // namespace relume::runtime
