#include "engine/runtime/renderer.h"

#include "engine/core/limits.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "engine/gpu/context.h"
#include "engine/gpu/error.h"
#include "engine/gpu/target.h"
#include "engine/runtime/set_layouts.h"
#include "engine/view/dimetric.h"
#include "relume/push/sprite.h"
#include "relume/runtime.h"
#include "relume/shading.h"
#include "relume_shaders/lighting_rects_vert.h"
#include "relume_shaders/lighting_resolve_frag.h"
#include "relume_shaders/sprite_forward_frag.h"
#include "relume_shaders/sprite_gbuffer_frag.h"
#include "relume_shaders/sprite_vert.h"

namespace relume::runtime {

namespace {

constexpr VkFormat kGBufferFormats[3] = {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R16G16B16A16_SNORM,
                                         VK_FORMAT_R32G32B32A32_SFLOAT};
constexpr const char* kGBufferNames[3] = {"G-buffer albedo", "G-buffer normal", "G-buffer position"};
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

// A host-visible buffer behind one binding of the frame set; grows (never shrinks) to what a frame needs.
struct FrameBuffer {
  uint32_t binding = 0;
  VkDescriptorType type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  const char* name = "";
  gpu::Buffer buffer;

  template <class T>
  uint64_t upload(const gpu::Device& device, VkDescriptorSet set, std::span<const T> data) {
    const VkDeviceSize bytes = std::max<VkDeviceSize>(data.size_bytes(), 256);
    if (!buffer.buffer || buffer.size < bytes) {
      // Only this slot's frames read the buffer and its previous one has finished (FrameDesc::frame_slot),
      // so the old buffer can go at once: nothing to retire.
      const VkBufferUsageFlags usage = type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER ? VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT
                                                                                 : VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
      buffer = gpu::create_buffer(device, {.size = std::max(bytes, buffer.size * 2),
                                           .usage = usage,
                                           .memory = gpu::MemoryUse::upload,
                                           .debug_name = name});
      gpu::write_buffer_descriptor(device, set, binding, type, buffer.get());
    }
    if (!data.empty()) std::memcpy(buffer.mapped, data.data(), data.size_bytes());
    return data.size_bytes();
  }
};

// A display value as a linear clear colour for an sRGB target (which encodes it back on store).
glm::vec3 srgb_decoded(const glm::vec3& display) {
  return {float(shading::linear_from_srgb(display.r)), float(shading::linear_from_srgb(display.g)),
          float(shading::linear_from_srgb(display.b))};
}

gpu::vec4 v4(const glm::dvec3& v, double w = 0.0) { return {float(v.x), float(v.y), float(v.z), float(w)}; }

// The tile lists as one array: offsets shifted past themselves, then the light indices.
void flatten(const lighting::TileLists& lists, std::vector<uint32_t>& out) {
  const uint32_t n = uint32_t(lists.offsets.size());
  out.resize(n + lists.indices.size());
  for (uint32_t i = 0; i < n; ++i) out[i] = lists.offsets[i] + n;
  std::copy(lists.indices.begin(), lists.indices.end(), out.begin() + n);
}

const lighting::LightSet& lights_of(const FrameDesc& frame) {
  static const lighting::LightSet no_lights;
  return frame.lights ? *frame.lights : no_lights;
}

// Lights as the shaders read them: camera-relative, and with the reference's reading of odd values.
gpu::GpuPointLight to_gpu(const lighting::PointLight& l, const glm::dvec3& centre) {
  // As the reference: a negative k means no falloff, a light of intensity <= 0 adds nothing.
  const double intensity = l.intensity > 0.0f ? double(l.intensity) : 0.0;
  return gpu::GpuPointLight{v4(l.position - centre, double(uint32_t(l.falloff))),
                            v4(lighting::clamp_radiance(glm::dvec3(l.colour) * intensity)),
                            {std::max(l.k, 0.0f), l.range, 0.0f, 0.0f}};
}

gpu::GpuSpotLight to_gpu(const lighting::SpotLight& s, const glm::dvec3& centre) {
  const gpu::GpuPointLight base = to_gpu(s.light, centre);
  const std::optional<glm::dvec3> unit_axis = lighting::unit_direction(s.direction);
  const glm::dvec3 axis = unit_axis.value_or(glm::dvec3(0.0, 0.0, -1.0));
  const double cos_outer = std::cos(double(s.outer_deg) * (M_PI / 180.0));
  const double cos_inner = std::cos(double(s.inner_deg) * (M_PI / 180.0));
  gpu::GpuSpotLight g{base.position,
                      base.radiance,
                      base.falloff,
                      v4(axis, cos_outer),
                      {float(cos_inner), cos_inner <= cos_outer ? 1.0f : 0.0f, 0.0f, 0.0f}};
  if (!unit_axis) g.radiance = {0, 0, 0, 0};  // the reference: a spot without an axis adds nothing
  return g;
}

gpu::GpuShadowLight shadow_to_gpu(const gpu::GpuSpotLight& g, uint32_t kind, float softness) {
  return {g.position, g.radiance, {g.falloff.x, g.falloff.y, float(kind), std::max(softness, 0.0f)}, g.direction, g.cone};
}

// The falloffs in use, one bit each (the shaders contain only their code).
uint32_t falloff_mask(const lighting::LightSet& lights) {
  uint32_t mask = 0;
  for (const lighting::PointLight& l : lights.point) mask |= 1u << uint32_t(l.falloff);
  for (const lighting::SpotLight& s : lights.spot) mask |= 1u << uint32_t(s.light.falloff);
  return mask;
}

// Overlays get a scope of their own, colour only: they know nothing of the G-buffer's depth.
void record_overlay_pass(VkCommandBuffer cmd, const gpu::FrameTarget& target, const FrameDesc& frame) {
  // The lit image's writes land before this scope loads it.
  gpu::transition(cmd, target.color_image, VK_IMAGE_ASPECT_COLOR_BIT,
                  {.from = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                   .to = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                   .src_stage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                   .src_access = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                   .dst_stage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                   .dst_access = VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT});
  const VkRenderingAttachmentInfo color = gpu::attachment(target.color_view, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                                          VK_ATTACHMENT_LOAD_OP_LOAD, VK_ATTACHMENT_STORE_OP_STORE);
  gpu::begin_rendering(cmd, target.extent, {&color, 1}, nullptr);
  frame.overlay(cmd, target);
  vkCmdEndRendering(cmd);
}

// One object of the frame as the sprite passes draw it.
struct PreparedObject {
  gpu::SpriteObject data;  // what the shaders read: push constants or an element of the object buffer
  const PagedFacing* facing = nullptr;
  glm::dvec4 quad{0.0};    // x0, y0, x1, y1: the facing's quad on screen, clipped to the clip box's projection
  glm::dvec2 corner{0.0};  // screen position of the trimmed facing's top-left texel corner
  glm::dvec2 texel_at_origin{0.0};  // page texel coordinate of screen (0, 0); texel = it + screen / zoom
  double zoom = 1.0;
  // The clip box's projection (a convex hexagon, or fewer vertices), interior to the left of every
  // edge (cross(b - a, q - a) > 0); size 0: no clip box. The G-buffer polygon is clipped to it, grown
  // by 1 px as the quad is.
  std::array<glm::dvec2, 8> clip_hull{};
  uint32_t clip_hull_size = 0;
  PageId page;
  double t = 0.0;                           // the origin along the view direction (larger: nearer the camera)
  double box_t_min = 0.0, box_t_max = 0.0;  // the sprite box's corners along it
};

// The forward pass takes screen rows in bands this high, aligned to multiples of it: each rect costs
// llvmpipe about as much as 50 lit pixels: 8-row bands measured best (4: 27.7, 8: 25.1, 16: 28.9 ms).
constexpr int kBandRows = 8;

// The rects of an object's quad that hold translucent texels (FacingCoverage), one band of screen rows
// at a time, with the page texel coordinates of their corners computed in double as the whole quad's
// were. Conservative: a band takes the union of every texel row it touches.
void append_rects(const PreparedObject& p, uint32_t object, const lighting::View& view,
                  std::vector<gpu::SpriteRect>& out, uint64_t& pixels, std::vector<TexelSpan>& runs) {
  const FacingCoverage& c = p.facing->coverage;
  const double top = std::max(p.quad.y, 0.0), bottom = std::min(p.quad.w, double(view.height));
  for (double band = std::floor(top / kBandRows) * kBandRows; band < bottom; band += kBandRows) {
    const double y0 = std::max(band, p.quad.y), y1 = std::min(band + kBandRows, p.quad.w);
    const double row0 = std::floor((y0 - p.corner.y) / p.zoom), row1 = std::ceil((y1 - p.corner.y) / p.zoom);
    if (row1 <= 0.0 || row0 >= double(c.height)) continue;
    translucent_runs(c, uint32_t(std::max(row0, 0.0)), uint32_t(std::min(row1, double(c.height))), runs);
    for (const TexelSpan& s : runs) {
      const double x0 = std::max(p.quad.x, p.corner.x + p.zoom * s.x0);
      const double x1 = std::min(p.quad.z, p.corner.x + p.zoom * s.x1);
      if (x1 <= std::max(x0, 0.0) || x0 >= view.width) continue;
      const glm::dvec2 t0 = p.texel_at_origin + glm::dvec2(x0, y0) / p.zoom;
      const glm::dvec2 t1 = p.texel_at_origin + glm::dvec2(x1, y1) / p.zoom;
      out.push_back({{float(x0), float(y0), float(x1), float(y1)},
                     {float(t0.x), float(t0.y), float(t1.x), float(t1.y)},
                     {object, 0u, 0u, 0u}});
      pixels += uint64_t((std::min(x1, double(view.width)) - std::max(x0, 0.0)) * (std::min(y1, bottom) - y0));
    }
  }
}

// The convex polygon around an object's opaque texels on screen, clipped to its quad (the clip box's
// projection) and the screen, as a triangle fan; texel coordinates in double as for the whole quad.
void append_triangles(const PreparedObject& p, uint32_t object, const lighting::View& view,
                      std::vector<gpu::SpriteVertex>& out, uint64_t& pixels, std::vector<glm::dvec2>& polygon) {
  polygon.clear();
  for (const glm::dvec2& v : p.facing->coverage.opaque_hull) polygon.push_back(p.corner + p.zoom * v);
  const double x0 = std::max(p.quad.x, 0.0), y0 = std::max(p.quad.y, 0.0);
  const double x1 = std::min(p.quad.z, double(view.width)), y1 = std::min(p.quad.w, double(view.height));
  polygon = clip_convex(polygon, {-1.0, 0.0}, -x0);
  polygon = clip_convex(polygon, {1.0, 0.0}, x1);
  polygon = clip_convex(polygon, {0.0, -1.0}, -y0);
  polygon = clip_convex(polygon, {0.0, 1.0}, y1);
  for (uint32_t i = 0; i < p.clip_hull_size && polygon.size() >= 3; ++i) {
    // Keep dot(n, q) <= dot(n, a) + 1 px, with n = -perp(b - a): the interior side of edge a->b.
    const glm::dvec2 a = p.clip_hull[i], b = p.clip_hull[(i + 1) % p.clip_hull_size];
    const glm::dvec2 n = glm::dvec2(b.y - a.y, a.x - b.x);
    const double len = glm::length(n);
    if (!(len > 0.0)) continue;
    polygon = clip_convex(polygon, n / len, glm::dot(n / len, a) + 1.0);
  }
  if (polygon.size() < 3) return;
  auto vertex = [&](const glm::dvec2& s) {
    const glm::dvec2 t = p.texel_at_origin + s / p.zoom;
    return gpu::SpriteVertex{{float(s.x), float(s.y), float(t.x), float(t.y)}, {object, 0u, 0u, 0u}};
  };
  double area = 0.0;
  for (size_t i = 1; i + 1 < polygon.size(); ++i) {
    out.push_back(vertex(polygon[0]));
    out.push_back(vertex(polygon[i]));
    out.push_back(vertex(polygon[i + 1]));
    const glm::dvec2 a = polygon[i] - polygon[0], b = polygon[i + 1] - polygon[0];
    area += std::abs(a.x * b.y - a.y * b.x) / 2.0;
  }
  pixels += uint64_t(area);
}

// Andrew's monotone chain: the convex hull of `points`, every turn cross(b - a, c - b) > 0 (interior
// to the left of each edge); returns its vertex count, 0 when the points span no area.
uint32_t convex_hull(std::array<glm::dvec2, 8> points, std::array<glm::dvec2, 8>& hull) {
  std::sort(points.begin(), points.end(), [](const glm::dvec2& a, const glm::dvec2& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  auto cross = [](glm::dvec2 o, glm::dvec2 a, glm::dvec2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); };
  std::array<glm::dvec2, 16> h{};
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {  // lower chain
    while (k >= 2 && cross(h[k - 2], h[k - 1], points[i]) <= 0.0) --k;
    h[k++] = points[i];
  }
  for (size_t i = points.size() - 1, t = k + 1; i-- > 0;) {  // upper chain
    while (k >= t && cross(h[k - 2], h[k - 1], points[i]) <= 0.0) --k;
    h[k++] = points[i];
  }
  const uint32_t n = k > 1 ? uint32_t(k - 1) : uint32_t(k);
  for (uint32_t i = 0; i < n; ++i) hull[i] = h[i];
  return n >= 3 ? n : 0;  // a degenerate box projects to a segment: the rect clip alone decides
}

const PagedSprite& sprite_to_draw(const SpritePages& pages, const DrawObject& object, double view_angle_deg) {
  if (!pages.contains(object.sprite))
    throw std::invalid_argument("renderer: no sprite " + std::to_string(object.sprite.index));
  const PagedSprite& sprite = pages.sprite(object.sprite);
  if (std::abs(sprite.view_angle_deg - view_angle_deg) > 1e-6)
    throw ViewAngleMismatch(sprite.name + ": pre-rendered at a view angle of " + std::to_string(sprite.view_angle_deg) +
                            " degrees, but the view is at " + std::to_string(view_angle_deg) +
                            " degrees (re-render it with --angle)");
  return sprite;
}

// What one object draws: its facing, the screen quad (clipped to the clip box's projection) and the
// data the shaders read, all in double; nothing when it is culled (an empty facing, off screen,
// clipped away).
// view_dir: lighting::view_direction(view.angle_deg), computed once per frame.
std::optional<PreparedObject> prepare_object(const PagedSprite& sprite, const DrawObject& object,
                                             const lighting::View& view, view::Placement placement,
                                             const glm::dvec3& view_dir) {
  if (sprite.facings.empty()) return std::nullopt;
  const double zoom = view.zoom;
  const PagedFacing& f = sprite.facing(nearest_facing(sprite, object.rotation_deg, object.pose));
  if (f.empty) return std::nullopt;
  // With pixel placement the image's corner is snapped to the pixel grid: at zoom 1 every texel centre
  // then falls on a pixel centre (no texel skipped or doubled, whatever the view centre); positions keep
  // their exact world values, only where the image lands moves, by at most half a pixel.
  const glm::dvec2 o = placed_origin(view, placement, sprite, object.position);
  double x0 = o.x + zoom * (f.trim_x - sprite.origin_x), y0 = o.y + zoom * (f.trim_y - sprite.origin_y);
  double x1 = x0 + zoom * f.rect.w, y1 = y0 + zoom * f.rect.h;
  glm::dvec3 clip_min(-1e30), clip_max(1e30);
  std::array<glm::dvec2, 8> projected{}, clip_hull{};
  uint32_t clip_hull_size = 0;
  if (object.clip) {
    clip_min = object.clip->min;
    clip_max = object.clip->max;
    double cx0 = 1e300, cy0 = 1e300, cx1 = -1e300, cy1 = -1e300;
    for (int c = 0; c < 8; ++c) {
      glm::dvec3 corner{c & 1 ? clip_max.x : clip_min.x, c & 2 ? clip_max.y : clip_min.y,
                        c & 4 ? clip_max.z : clip_min.z};
      glm::dvec2 s = lighting::to_screen(view, object.position + corner);
      projected[size_t(c)] = s;
      cx0 = std::min(cx0, s.x), cy0 = std::min(cy0, s.y), cx1 = std::max(cx1, s.x), cy1 = std::max(cy1, s.y);
    }
    clip_hull_size = convex_hull(projected, clip_hull);
    // Only pixels inside the clip box's projection are rasterized at all (the paper's culling).
    // (1 px of margin: a pixel-placed image may sit up to half a pixel off the projection.)
    x0 = std::max(x0, std::floor(cx0) - 1.0), y0 = std::max(y0, std::floor(cy0) - 1.0);
    x1 = std::min(x1, std::ceil(cx1) + 1.0), y1 = std::min(y1, std::ceil(cy1) + 1.0);
  }
  if (x1 <= std::max(x0, 0.0) || y1 <= std::max(y0, 0.0) || x0 >= view.width || y0 >= view.height) return std::nullopt;
  const glm::dvec3 rel = object.position - view.centre;
  PreparedObject p;
  p.facing = &f;
  p.quad = {x0, y0, x1, y1};
  p.clip_hull = clip_hull;
  p.clip_hull_size = clip_hull_size;
  p.corner = o + zoom * (glm::dvec2(f.trim_x, f.trim_y) - glm::dvec2(sprite.origin_x, sprite.origin_y));
  p.zoom = zoom;
  // Image coordinates of a screen position, then page texels: (rect + origin - trim) + (s - o) / zoom.
  p.texel_at_origin = glm::dvec2(f.rect.x, f.rect.y) + glm::dvec2(sprite.origin_x, sprite.origin_y) -
                      glm::dvec2(f.trim_x, f.trim_y) - o / zoom;
  p.data.position = v4(rel);
  p.data.box_min = v4(sprite.box_min);
  p.data.box_size = v4(sprite.box_max - sprite.box_min);
  // The clip box in the offset texture's own space (0..1 over the sprite's box), computed in double,
  // so texels exactly on a clip plane are decided as the reference decides them.
  const glm::dvec3 box_size = sprite.box_max - sprite.box_min;
  p.data.clip_min = v4(glm::clamp((clip_min - sprite.box_min) / box_size, glm::dvec3(-1e30), glm::dvec3(1e30)));
  p.data.clip_max = v4(glm::clamp((clip_max - sprite.box_min) / box_size, glm::dvec3(-1e30), glm::dvec3(1e30)));
  p.page = f.page;
  p.t = glm::dot(rel, view_dir);
  p.box_t_min = std::numeric_limits<double>::infinity();
  p.box_t_max = -p.box_t_min;
  for (int c = 0; c < 8; ++c) {
    glm::dvec3 corner{c & 1 ? sprite.box_max.x : sprite.box_min.x, c & 2 ? sprite.box_max.y : sprite.box_min.y,
                      c & 4 ? sprite.box_max.z : sprite.box_min.z};
    const double t = glm::dot(rel + corner, view_dir);
    p.box_t_min = std::min(p.box_t_min, t), p.box_t_max = std::max(p.box_t_max, t);
  }
  return p;
}

}  // namespace

uint64_t frame_image_bytes(VkExtent2D extent, uint32_t target_texel_bytes, bool readback) {
  uint64_t per_pixel = gpu::format_texel_size(kDepthFormat) + target_texel_bytes * (readback ? 2u : 1u);
  for (VkFormat format : kGBufferFormats) per_pixel += gpu::format_texel_size(format);
  return uint64_t(extent.width) * extent.height * per_pixel;
}

void check_frame_extent(const FrameLimits& limits, VkExtent2D extent, uint32_t target_texel_bytes, bool readback,
                        const std::string& what) {
  gpu::check_image_extent(limits, extent, frame_image_bytes({1, 1}, target_texel_bytes, readback), what,
                          readback ? "G-buffer, target, readback" : "G-buffer, target");
}

VkExtent2D clamp_frame_extent(const FrameLimits& limits, VkExtent2D wanted, uint32_t target_texel_bytes, bool readback) {
  return gpu::largest_image_extent(limits, wanted, frame_image_bytes({1, 1}, target_texel_bytes, readback));
}

glm::dvec2 placed_origin(const lighting::View& view, view::Placement placement, double origin_x, double origin_y,
                         const glm::dvec3& position) {
  return view::placed_origin(placement, lighting::to_screen(view, position), view.zoom, {origin_x, origin_y});
}

glm::dvec2 placed_origin(const lighting::View& view, view::Placement placement, const PagedSprite& sprite,
                         const glm::dvec3& position) {
  return placed_origin(view, placement, sprite.origin_x, sprite.origin_y, position);
}

struct Renderer::Slot {
  FrameBuffer uniforms{gpu::kBindingFrameUniforms, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, "frame uniforms"};
  FrameBuffer directional{gpu::kBindingDirectional, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "directional lights"};
  FrameBuffer point_lights{gpu::kBindingPointLights, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "point lights"};
  FrameBuffer spot_lights{gpu::kBindingSpotLights, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "spot lights"};
  FrameBuffer point_tiles{gpu::kBindingPointTiles, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "point-light tiles"};
  FrameBuffer spot_tiles{gpu::kBindingSpotTiles, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "spot-light tiles"};
  FrameBuffer objects{gpu::kBindingObjects, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "sprite objects"};
  FrameBuffer light_uniforms{gpu::kBindingLightUniforms, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, "light uniforms"};
  FrameBuffer sprite_vertices{gpu::kBindingSpriteVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "sprite vertices"};
  FrameBuffer sprite_rects{gpu::kBindingSpriteRects, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "sprite rects"};
  FrameBuffer lighting_rects{gpu::kBindingLightingRects, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "lighting rects"};
  VkDescriptorSet set = VK_NULL_HANDLE;
};

// Images of one size and the set the lighting pass reads them through (from a pool of its own, so a
// resize replaces all of it while the frames in flight keep reading the old one).
struct Renderer::GBuffer {
  VkExtent2D extent{};
  gpu::Image color[3];
  gpu::Image depth;
  gpu::UniqueDescriptorPool pool;
  VkDescriptorSet set = VK_NULL_HANDLE;
};

struct Renderer::PreparedFrame {
  // One object drawn in one sprite pass. The members are its sort key, most significant first: the
  // pass; back to front (forward pass; 0 in the G-buffer pass, where the depth test makes the order
  // irrelevant); the page (fewest set binds); the object (a total order: a frame always draws alike).
  struct SpriteDraw {
    Pass pass = Pass::gbuffer;
    double depth = 0.0;
    PageId page;
    uint32_t object = 0;  // into `objects`
    // Its geometry, set after sorting: vertices in `vertices` (G-buffer) or rects in `rects` (forward).
    uint32_t first = 0, count = 0;
    auto operator<=>(const SpriteDraw&) const = default;
  };

  std::vector<PreparedObject> objects;  // FrameDesc::objects in order, less the culled ones
  std::vector<SpriteDraw> draws;        // sorted: the G-buffer draws, then the forward draws; none without rects
  size_t gbuffer_draw_count = 0;
  double t_min = -1.0, t_max = 1.0;     // what the G-buffer's depth spans along the view direction
  bool any_glossy = false;
  uint32_t light_loop = gpu::kLightLoopTiles;  // a kLightLoop* code
  bool all_lights() const { return light_loop != gpu::kLightLoopTiles; }
  glm::dvec3 view_dir{0.0};  // lighting::view_direction of the view's angle
  std::span<const SpriteDraw> gbuffer_draws() const { return std::span(draws).first(gbuffer_draw_count); }
  std::span<const SpriteDraw> forward_draws() const { return std::span(draws).subspan(gbuffer_draw_count); }

  // What the frame set's buffers receive.
  gpu::FrameUniforms uniforms{};
  std::vector<gpu::GpuDirectionalLight> directional;
  std::vector<gpu::GpuPointLight> point_lights;
  std::vector<gpu::GpuSpotLight> spot_lights;
  std::vector<uint32_t> point_tiles, spot_tiles;
  std::vector<gpu::SpriteObject> instances;  // the object buffer (instance path), `objects` order
  std::vector<gpu::SpriteVertex> vertices;   // what the G-buffer pass rasterizes, in draw order
  std::vector<gpu::SpriteRect> rects;        // what the forward pass rasterizes, in draw order
  // Where the lighting pass draws (LightingBounds::covered): the screen tiles some opaque quad
  // touches, merged into one rect per run of tiles in a row.
  std::vector<gpu::uvec4> lighting_rects;

  // Pipeline variants: what this frame's lighting needs; the G-buffer pass does no lighting, only the
  // object path matters to it (fewer variants).
  gpu::LightUniforms light_uniforms{};  // kLightLoopAllUniforms, and the shadow-casting lights
  uint32_t shadow_lights = 0;           // in light_uniforms.shadow
  std::array<gpu::SpecValue, 13> lighting_spec{};
  std::array<gpu::SpecValue, 2> gbuffer_spec{};
};

// The binds and draws of one frame's passes: a page's set is bound only when the page changes.
struct Renderer::SpriteBinder {
  VkCommandBuffer cmd;
  const SpritePages& pages;
  VkDescriptorSet frame_set;
  bool from_buffer;  // ObjectPath::instance_buffer
  FrameStats& stats;
  const gpu::Pipeline* bound = nullptr;
  std::optional<PageId> bound_page;

  void bind(const gpu::Pipeline& p) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.layout.get(), gpu::kSetFrame, 1, &frame_set, 0,
                            nullptr);
    bound = &p;
    bound_page.reset();
    if (from_buffer && p.push_constant_size) {  // declared but unread on this path: defined anyway
      const gpu::SpritePush zero{};
      vkCmdPushConstants(cmd, p.layout.get(), p.push_constant_stages, 0, sizeof(zero), &zero);
    }
  }
  void bind_page(PageId page) {
    if (page == bound_page) return;
    VkDescriptorSet set = pages.page_set(page);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, bound->layout.get(), gpu::kSetPage, 1, &set, 0,
                            nullptr);
    bound_page = page;
    ++stats.page_binds;
  }
  // The push path pushes the object first (the instance path's vertices and rects name it).
  void push(const PreparedObject* object) {
    if (from_buffer) return;
    vkCmdPushConstants(cmd, bound->layout.get(), bound->push_constant_stages, 0, sizeof(gpu::SpritePush),
                       &object->data);
    stats.bytes_uploaded += sizeof(gpu::SpritePush);
  }
  void draw_triangles(const PreparedObject* object, uint32_t first_vertex, uint32_t vertex_count) {
    push(object);
    vkCmdDraw(cmd, vertex_count, 1, first_vertex, 0);
    ++stats.draws;
  }
  void draw_rects(const PreparedObject* object, uint32_t first_rect, uint32_t rect_count) {  // one instance each
    push(object);
    vkCmdDraw(cmd, 6, rect_count, 0, first_rect);
    ++stats.draws;
  }
};

Renderer::Renderer(const gpu::Device& device, const SpritePages& pages, const RendererDesc& desc)
    : device_(device), pages_(pages), desc_(desc), retired_(desc.frames_in_flight) {
  if (desc_.frames_in_flight == 0) desc_.frames_in_flight = 1;
  if (desc_.tile_size <= 0) desc_.tile_size = 16;
  frame_bindings_ = frame_set_bindings();
  texture_bindings_ = texture_set_bindings();
  frame_layout_ = gpu::create_set_layout(device, frame_bindings_, "the frame set layout");
  gbuffer_layout_ = gpu::create_set_layout(device, texture_bindings_, "the G-buffer set layout");
  const uint32_t n = desc_.frames_in_flight;
  std::vector<VkDescriptorPoolSize> sizes;  // one frame set per slot
  for (const VkDescriptorSetLayoutBinding& b : frame_bindings_.bindings) {
    auto it = std::find_if(sizes.begin(), sizes.end(),
                           [&](const VkDescriptorPoolSize& s) { return s.type == b.descriptorType; });
    if (it == sizes.end())
      sizes.push_back({b.descriptorType, b.descriptorCount * n});
    else
      it->descriptorCount += b.descriptorCount * n;
  }
  pool_ = gpu::create_descriptor_pool(device, {.max_sets = n, .sizes = sizes});
  sampler_ = gpu::create_sampler(device, {.filter = VK_FILTER_NEAREST});
  for (uint32_t i = 0; i < n; ++i) {
    auto slot = std::make_unique<Slot>();
    slot->set = gpu::allocate_descriptor_set(device, pool_.get(), frame_layout_.get());
    slots_.push_back(std::move(slot));
  }
}

Renderer::~Renderer() = default;

void check_pose(const std::string& sprite_name, size_t pose_count, uint32_t pose) {
  if (pose >= pose_count)
    throw std::invalid_argument("renderer: sprite \"" + sprite_name + "\" has " + std::to_string(pose_count) +
                                " poses, an object asks for pose " + std::to_string(pose));
}

void Renderer::check_frame(const gpu::FrameTarget& target, const FrameDesc& frame) const {
  if (frame.frame_slot >= slots_.size())
    throw std::invalid_argument("renderer: frame slot " + std::to_string(frame.frame_slot) + " >= frames in flight");
  if (!(frame.view.zoom > 0.0) || !std::isfinite(frame.view.zoom))
    throw std::invalid_argument("renderer: the view's zoom must be > 0");
  if (target.extent.width == 0 || target.extent.height == 0)
    throw std::invalid_argument("renderer: the target has no area (a minimised window draws no frame)");
  if (target.color_format != VK_FORMAT_UNDEFINED && target.color_format != desc_.color_format)
    throw std::invalid_argument(
        "renderer: the target's format differs from RendererDesc::color_format (pipelines "
        "and the sRGB handling are built for the latter)");
}

void Renderer::ensure_gbuffer(VkExtent2D extent) {
  if (gbuffer_ && gbuffer_->extent.width == extent.width && gbuffer_->extent.height == extent.height) return;
  // A window or a game's image past what the device holds: refused here rather than failing inside
  // the allocations below (callers that can, clamp first: clamp_frame_extent).
  check_frame_extent(gpu::image_limits(device_.info()), extent, gpu::format_texel_size(desc_.color_format), false,
                     "renderer: the target");
  if (gbuffer_) retired_.retire(std::move(gbuffer_));  // frames in flight may still read the old one
  auto g = std::make_unique<GBuffer>();
  g->extent = extent;
  for (int i = 0; i < 3; ++i)
    g->color[i] = gpu::create_image(device_, {.width = extent.width,
                                              .height = extent.height,
                                              .format = kGBufferFormats[i],
                                              .usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                                              .debug_name = kGBufferNames[i]});
  g->depth = gpu::create_image(device_, {.width = extent.width,
                                         .height = extent.height,
                                         .format = kDepthFormat,
                                         .usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                                         .debug_name = "G-buffer depth"});
  const VkDescriptorPoolSize pool_size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, gpu::kPageTextureCount};
  g->pool = gpu::create_descriptor_pool(device_, {.max_sets = 1, .sizes = {&pool_size, 1}});
  g->set = gpu::allocate_descriptor_set(device_, g->pool.get(), gbuffer_layout_.get());
  for (uint32_t i = 0; i < 3; ++i)
    gpu::write_combined_image_sampler(device_, g->set, i, g->color[i].view.get(), sampler_.get());
  gbuffer_ = std::move(g);
}

const gpu::Pipeline& Renderer::pipeline(Pass pass, std::span<const gpu::SpecValue> spec) {
  std::vector<uint32_t> key{uint32_t(pass)};
  for (const gpu::SpecValue& s : spec) key.push_back(s.value);
  auto it = pipelines_.find(key);
  if (it != pipelines_.end()) return it->second;

  gpu::SetBindings sets[3] = {frame_bindings_, texture_bindings_, texture_bindings_};
  gpu::GraphicsPipelineDesc d;
  d.specialization = spec;
  d.declared_sets = sets;
  d.depth_format = kDepthFormat;
  switch (pass) {
    case Pass::gbuffer:
      d.vertex = &shaders::sprite_vert;
      d.fragment = &shaders::sprite_gbuffer_frag;
      d.color_formats = kGBufferFormats;
      d.depth_test = true;
      d.depth_write = true;
      d.depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
      d.debug_name = "sprite G-buffer pipeline";
      break;
    case Pass::lighting:  // only where the G-buffer holds a texel: nearer than the far plane it draws at
      d.vertex = &shaders::lighting_rects_vert;
      d.fragment = &shaders::lighting_resolve_frag;
      d.color_format = desc_.color_format;
      d.depth_test = true;
      d.depth_write = false;
      d.depth_compare = VK_COMPARE_OP_GREATER;
      d.debug_name = "lighting pipeline";
      break;
    case Pass::lighting_full_screen:  // one rect over the target, no depth test: it writes the background too
      d.vertex = &shaders::lighting_rects_vert;
      d.fragment = &shaders::lighting_resolve_frag;
      d.color_format = desc_.color_format;
      d.debug_name = "full-screen lighting pipeline";
      break;
    case Pass::forward:
      d.vertex = &shaders::sprite_vert;
      d.fragment = &shaders::sprite_forward_frag;
      d.color_format = desc_.color_format;
      d.depth_test = true;
      d.depth_write = false;
      d.depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
      d.blend = gpu::Blend::straight_alpha;
      d.debug_name = "sprite forward pipeline";
      break;
  }
  return pipelines_.emplace(key, gpu::create_graphics_pipeline(device_, d)).first->second;
}

// ---- frame preparation ----

void Renderer::prepare_objects(const lighting::View& view, const FrameDesc& frame, PreparedFrame& out,
                               FrameStats& stats) const {
  out.view_dir = lighting::view_direction(view.angle_deg);
  const glm::dvec3& view_dir = out.view_dir;
  out.objects.reserve(frame.objects.size());
  for (const DrawObject& object : frame.objects) {
    const PagedSprite& sprite = sprite_to_draw(pages_, object, view.angle_deg);
    std::optional<PreparedObject> p = prepare_object(sprite, object, view, frame.view.placement, view_dir);
    if (!p) {
      ++stats.objects_culled;
      continue;
    }
    out.any_glossy |= sprite.glossy;
    out.objects.push_back(*p);
  }
  stats.objects_drawn = uint32_t(out.objects.size());

  // The G-buffer's depth spans every drawn box, with a margin.
  double t_min = std::numeric_limits<double>::infinity(), t_max = -t_min;
  for (const PreparedObject& p : out.objects)
    t_min = std::min(t_min, p.box_t_min), t_max = std::max(t_max, p.box_t_max);
  if (!(t_max > t_min)) t_min = -1.0, t_max = 1.0;
  out.t_min = t_min - 1.0, out.t_max = t_max + 1.0;

  // One sort for both sprite passes (SpriteDraw's key), then each draw's rects in that order, so the
  // instance path draws a page's run of G-buffer draws as one instanced draw.
  for (uint32_t i = 0; i < out.objects.size(); ++i) {
    const PreparedObject& p = out.objects[i];
    if (p.facing->has_opaque) out.draws.push_back({Pass::gbuffer, 0.0, p.page, i});
    if (p.facing->has_translucent) out.draws.push_back({Pass::forward, p.t, p.page, i});
  }
  std::sort(out.draws.begin(), out.draws.end());
  size_t kept = 0;
  for (PreparedFrame::SpriteDraw d : out.draws) {
    const PreparedObject& p = out.objects[d.object];
    if (d.pass == Pass::gbuffer) {
      d.first = uint32_t(out.vertices.size());
      append_triangles(p, d.object, view, out.vertices, stats.gbuffer_pixels, polygon_scratch_);
      d.count = uint32_t(out.vertices.size()) - d.first;
    } else {
      d.first = uint32_t(out.rects.size());
      append_rects(p, d.object, view, out.rects, stats.forward_pixels, span_scratch_);
      d.count = uint32_t(out.rects.size()) - d.first;
    }
    // Draws index these arrays with 32 bits (firstVertex, firstInstance): a frame past that is refused,
    // not wrapped into wrong geometry.
    if (out.vertices.size() > std::numeric_limits<uint32_t>::max() || out.rects.size() > std::numeric_limits<uint32_t>::max())
      throw Error(ErrorKind::input, "renderer: the frame's geometry passes 2^32 vertices or rects (" +
                                        std::to_string(out.objects.size()) + " objects drawn): draw fewer at once");
    if (d.count == 0) continue;  // all clipped away
    out.gbuffer_draw_count += d.pass == Pass::gbuffer;
    out.draws[kept++] = d;
  }
  out.draws.resize(kept);
  if (desc_.lighting_bounds == LightingBounds::covered) {
    lighting_rects(view, out, stats);
  } else {
    out.lighting_rects.push_back({0u, 0u, uint32_t(view.width), uint32_t(view.height)});
    stats.lighting_pixels = uint64_t(view.width) * uint64_t(view.height);
  }
  if (desc_.object_path != ObjectPath::instance_buffer) return;  // push constants carry the data instead
  out.instances.reserve(out.objects.size());
  for (const PreparedObject& p : out.objects) out.instances.push_back(p.data);
}

// The tiles some G-buffer rect touches, each row's runs of them merged into one rect: the lighting
// pass rasterizes nothing else (the rest of the target keeps the cleared background). The tile edge
// is the light lists' (any size would do).
void Renderer::lighting_rects(const lighting::View& view, PreparedFrame& out, FrameStats& stats) const {
  const int tile = desc_.tile_size;
  const int tiles_x = (view.width + tile - 1) / tile, tiles_y = (view.height + tile - 1) / tile;
  covered_tiles_.assign(size_t(tiles_x) * size_t(tiles_y), 0);
  for (const PreparedFrame::SpriteDraw& d : out.gbuffer_draws()) {
    glm::vec2 lo(std::numeric_limits<float>::infinity()), hi(-lo);  // the polygon's bounds
    for (uint32_t i = d.first; i < d.first + d.count; ++i) {
      const glm::vec2 v(out.vertices[i].screen_texel.x, out.vertices[i].screen_texel.y);
      lo = glm::min(lo, v), hi = glm::max(hi, v);
    }
    const int x0 = std::max(0, int(std::floor(lo.x)) / tile), y0 = std::max(0, int(std::floor(lo.y)) / tile);
    const int x1 = std::min(tiles_x, (int(std::ceil(hi.x)) + tile - 1) / tile);
    const int y1 = std::min(tiles_y, (int(std::ceil(hi.y)) + tile - 1) / tile);
    for (int y = y0; y < y1; ++y) std::fill_n(covered_tiles_.begin() + y * tiles_x + x0, std::max(0, x1 - x0), 1);
  }
  for (int y = 0; y < tiles_y; ++y)
    for (int x = 0; x < tiles_x;) {
      if (!covered_tiles_[size_t(y) * tiles_x + x]) {
        ++x;
        continue;
      }
      const int start = x;
      while (x < tiles_x && covered_tiles_[size_t(y) * tiles_x + x]) ++x;
      const gpu::uvec4 rect{uint32_t(start * tile), uint32_t(y * tile), uint32_t(std::min(x * tile, view.width)),
                            uint32_t(std::min((y + 1) * tile, view.height))};
      out.lighting_rects.push_back(rect);
      stats.lighting_pixels += uint64_t(rect.z - rect.x) * (rect.w - rect.y);
    }
}

double Renderer::binning_threshold(const lighting::Options& options, bool specular) {
  double threshold = lighting::kDefaultThreshold;
  if (options.mode == lighting::Mode::extended) {
    auto key = std::make_pair(int(options.tone_map), options.exposure);
    auto it = display_slopes_.find(key);
    if (it == display_slopes_.end()) it = display_slopes_.emplace(key, lighting::display_slope(options)).first;
    if (it->second > 0.0) threshold /= it->second;
  }
  // Specular can add more than the diffuse bound the binning radius assumes (albedo, N.L <= 1): up to
  // f0 (n + 8)/8 with f0 <= 1 and n <= 2^11, i.e. 257 times more. Glossy frames bin with that margin.
  if (specular) threshold /= 1.0 + (shading::kShininessMax + 8.0) / 8.0;
  return threshold;
}

void Renderer::prepare_lights(const lighting::View& view, const FrameDesc& frame, bool specular, PreparedFrame& out,
                              FrameStats& stats) {
  const lighting::LightSet& frame_lights = lights_of(frame);
  // Shadow-casting lights go to their own array (LightUniforms::shadow): every lit pixel marches their
  // rays, so they are neither binned nor in the other loops.
  const lighting::LightSet* lights = &frame_lights;
  if (lighting::shadow_casters(frame_lights) > 0) {
    unshadowed_.ambient = frame_lights.ambient;
    unshadowed_.directional.clear(), unshadowed_.point.clear(), unshadowed_.spot.clear();
    std::vector<gpu::GpuShadowLight> shadowed;
    for (const lighting::DirectionalLight& d : frame_lights.directional) {
      const std::optional<glm::dvec3> toward = lighting::unit_direction(d.toward);
      if (!d.shadow.enabled) {
        unshadowed_.directional.push_back(d);
      } else if (toward) {
        gpu::GpuSpotLight g{};
        g.radiance = v4(lighting::clamp_radiance(glm::dvec3(d.colour) * double(d.intensity)));
        g.direction = v4(*toward);
        shadowed.push_back(shadow_to_gpu(g, gpu::kShadowKindDirectional, d.shadow.softness));
      }
    }
    for (const lighting::PointLight& l : frame_lights.point) {
      if (!l.shadow.enabled) {
        unshadowed_.point.push_back(l);
        continue;
      }
      const gpu::GpuPointLight g = to_gpu(l, frame.view.centre);
      shadowed.push_back(shadow_to_gpu({g.position, g.radiance, g.falloff, {}, {}}, gpu::kShadowKindPoint, l.shadow.softness));
    }
    for (const lighting::SpotLight& l : frame_lights.spot) {
      if (!l.light.shadow.enabled) {
        unshadowed_.spot.push_back(l);
        continue;
      }
      shadowed.push_back(shadow_to_gpu(to_gpu(l, frame.view.centre), gpu::kShadowKindSpot, l.light.shadow.softness));
    }
    if (shadowed.size() > gpu::kMaxShadowLights)
      throw std::invalid_argument("renderer: " + std::to_string(shadowed.size()) +
                                  " shadow-casting lights in one frame; at most " +
                                  std::to_string(gpu::kMaxShadowLights));
    std::copy(shadowed.begin(), shadowed.end(), out.light_uniforms.shadow);
    out.shadow_lights = uint32_t(shadowed.size());
    lights = &unshadowed_;
  }
  for (const lighting::DirectionalLight& d : lights->directional) {
    const std::optional<glm::dvec3> toward = lighting::unit_direction(d.toward);
    if (!toward) continue;
    out.directional.push_back({v4(*toward), v4(lighting::clamp_radiance(glm::dvec3(d.colour) * double(d.intensity)))});
  }
  for (const lighting::PointLight& l : lights->point) out.point_lights.push_back(to_gpu(l, frame.view.centre));
  for (const lighting::SpotLight& s : lights->spot) out.spot_lights.push_back(to_gpu(s, frame.view.centre));

  const double threshold = binning_threshold(frame.options, specular);
  // The two kinds share the bound: each gets the share of the threshold its lights of unbounded reach
  // hold, so what a pixel's tile leaves out of both lists stays below it together.
  size_t unbounded_points = 0, unbounded_spots = 0;
  for (const lighting::PointLight& l : lights->point) unbounded_points += !lighting::has_finite_range(l);
  for (const lighting::SpotLight& l : lights->spot) unbounded_spots += !lighting::has_finite_range(l.light);
  const double unbounded = double(std::max<size_t>(1, unbounded_points + unbounded_spots));
  const double point_share = unbounded_spots ? double(unbounded_points) / unbounded : 1.0;
  const double spot_share = unbounded_points ? double(unbounded_spots) / unbounded : 1.0;
  lighting::bin_point_lights(lights->point, view, point_tiles_, desc_.tile_size, threshold * std::max(point_share, 1e-9));
  lighting::bin_spot_lights(lights->spot, view, spot_tiles_, desc_.tile_size, threshold * std::max(spot_share, 1e-9));
  flatten(point_tiles_, out.point_tiles);
  flatten(spot_tiles_, out.spot_tiles);

  const lighting::BinStats ps = lighting::stats(point_tiles_), ss = lighting::stats(spot_tiles_);
  // Lists that hold every light in every tile cull nothing: one loop over all lights is the same sum
  // without the per-pixel list reads.
  const size_t tiles = point_tiles_.offsets.empty() ? 0 : point_tiles_.offsets.size() - 1;
  const bool nothing_culled =
      ps.total == tiles * out.point_lights.size() && ss.total == tiles * out.spot_lights.size();
  const bool all = desc_.light_loop == LightLoop::all_lights ||
                   (desc_.light_loop == LightLoop::automatic && nothing_culled);
  const bool fit = out.directional.size() <= gpu::kMaxUniformDirectional &&
                   out.point_lights.size() <= gpu::kMaxUniformPointLights &&
                   out.spot_lights.size() <= gpu::kMaxUniformSpotLights;
  out.light_loop = !all ? gpu::kLightLoopTiles : fit ? gpu::kLightLoopAllUniforms : gpu::kLightLoopAllBuffers;
  stats.light_lists_used = !all;
  if (out.light_loop == gpu::kLightLoopAllUniforms) {
    std::copy(out.directional.begin(), out.directional.end(), out.light_uniforms.directional);
    std::copy(out.point_lights.begin(), out.point_lights.end(), out.light_uniforms.point);
    std::copy(out.spot_lights.begin(), out.spot_lights.end(), out.light_uniforms.spot);
  }
  stats.max_lights_per_tile = ps.max_per_tile + ss.max_per_tile;
  stats.mean_lights_per_tile = ps.mean_per_tile + ss.mean_per_tile;
  stats.point_lights = uint32_t(out.point_lights.size());
  stats.spot_lights = uint32_t(out.spot_lights.size());
  stats.directional_lights = uint32_t(out.directional.size());
  stats.shadowed_lights = out.shadow_lights;
}

Renderer::PreparedFrame Renderer::prepare(VkExtent2D extent, const FrameDesc& frame, FrameStats& stats) {
  const lighting::View view{frame.view.angle_deg, frame.view.centre, frame.view.zoom, int(extent.width),
                            int(extent.height)};
  PreparedFrame out;
  prepare_objects(view, frame, out, stats);
  const bool extended = frame.options.mode == lighting::Mode::extended;
  const bool specular = extended && frame.specular && out.any_glossy;
  prepare_lights(view, frame, specular, out, stats);

  const double width = extent.width, height = extent.height;
  const double t_min = out.t_min, t_max = out.t_max;
  const glm::dvec3 ambient = lighting::clamp_radiance(glm::dvec3(lights_of(frame).ambient.colour));
  gpu::FrameUniforms& u = out.uniforms;
  u.screen = {float(width), float(height), float(1.0 / width), float(1.0 / height)};
  u.view_dir = v4(out.view_dir, frame.options.exposure);
  u.depth = {float(-1.0 / (t_max - t_min)), float(t_max / (t_max - t_min)), 0.0f, 0.0f};
  u.ambient = v4(ambient);
  u.background = {frame.background.r, frame.background.g, frame.background.b, 1.0f};
  u.tiles = {uint32_t(point_tiles_.tile_size), uint32_t(point_tiles_.tiles_x), uint32_t(point_tiles_.tiles_y), 0u};
  u.counts = {uint32_t(out.directional.size()), uint32_t(out.point_lights.size()), uint32_t(out.spot_lights.size()),
              0u};
  // Screen px of a camera-relative point: view::project's rows scaled by the zoom (y down), about the centre.
  const glm::dvec2 px = view::project(frame.view.angle_deg, {1, 0, 0}) * frame.view.zoom;
  const glm::dvec2 py = view::project(frame.view.angle_deg, {0, 1, 0}) * frame.view.zoom;
  const glm::dvec2 pz = view::project(frame.view.angle_deg, {0, 0, 1}) * frame.view.zoom;
  u.project_x = v4({px.x, py.x, pz.x}, 0.5 * width);
  u.project_y = v4({-px.y, -py.y, -pz.y}, 0.5 * height);
  const lighting::ShadowSettings& shadows = lights_of(frame).shadows;
  u.shadow = {float(shadows.thickness), float(shadows.reach), 0.0f, 0.0f};

  const uint32_t falloffs = falloff_mask(lights_of(frame));
  const uint32_t from_buffer = desc_.object_path == ObjectPath::instance_buffer ? 1u : 0u;
  out.lighting_spec = {{
      {gpu::kSpecLightingMode, extended ? 1u : 0u},
      {gpu::kSpecDirectionalCount, uint32_t(out.directional.size())},
      {gpu::kSpecPointLights, out.point_lights.empty() ? 0u : 1u},
      {gpu::kSpecSpotLights, out.spot_lights.empty() ? 0u : 1u},
      {gpu::kSpecSpecular, specular ? 1u : 0u},
      {gpu::kSpecToneMap, uint32_t(frame.options.tone_map)},
      {gpu::kSpecFalloffs, falloffs ? falloffs : 1u},
      {gpu::kSpecObjectsFromBuffer, from_buffer},
      {gpu::kSpecTargetSrgb, gpu::is_srgb_format(desc_.color_format) ? 1u : 0u},
      {gpu::kSpecLightLoop, out.light_loop},
      {gpu::kSpecUniformPointCount, out.light_loop == gpu::kLightLoopAllUniforms ? uint32_t(out.point_lights.size()) : 0u},
      {gpu::kSpecUniformSpotCount, out.light_loop == gpu::kLightLoopAllUniforms ? uint32_t(out.spot_lights.size()) : 0u},
      {gpu::kSpecShadowLights, out.shadow_lights},
  }};
  out.gbuffer_spec = {{{gpu::kSpecObjectsFromBuffer, from_buffer}, {gpu::kSpecSpriteTriangles, 1u}}};
  return out;
}

uint64_t Renderer::upload(Slot& slot, const PreparedFrame& frame) const {
  const std::span<const uint32_t> no_lists;  // the all-lights loop reads no lists
  return slot.uniforms.upload(device_, slot.set, std::span(&frame.uniforms, 1)) +
         slot.directional.upload(device_, slot.set, std::span(frame.directional)) +
         slot.point_lights.upload(device_, slot.set, std::span(frame.point_lights)) +
         slot.spot_lights.upload(device_, slot.set, std::span(frame.spot_lights)) +
         slot.point_tiles.upload(device_, slot.set, frame.all_lights() ? no_lists : std::span(frame.point_tiles)) +
         slot.spot_tiles.upload(device_, slot.set, frame.all_lights() ? no_lists : std::span(frame.spot_tiles)) +
         // Whole even when unused: every pipeline declares the block at its full size.
         slot.light_uniforms.upload(device_, slot.set, std::span(&frame.light_uniforms, 1)) +
         slot.objects.upload(device_, slot.set, std::span(frame.instances)) +
         slot.lighting_rects.upload(device_, slot.set, std::span(frame.lighting_rects)) +
         slot.sprite_rects.upload(device_, slot.set, std::span(frame.rects)) +
         slot.sprite_vertices.upload(device_, slot.set, std::span(frame.vertices));
}

// ---- pass recording ----

// The G-buffer as the shadow march reads it (set kSetShadow; both shading passes declare it).
void Renderer::bind_shadow_set(VkCommandBuffer cmd, const gpu::Pipeline& p) const {
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.layout.get(), gpu::kSetShadow, 1, &gbuffer_->set, 0,
                          nullptr);
}

// 1. Opaque texels into the G-buffer, in page order (fewest set binds; the depth test makes the order
// irrelevant), depth from each texel's reconstructed position.
void Renderer::record_gbuffer_pass(VkCommandBuffer cmd, const gpu::Pipeline& p, const PreparedFrame& frame,
                                   SpriteBinder& binder) const {
  for (const gpu::Image& image : gbuffer_->color)
    gpu::transition(cmd, image.get(), image.aspect, gpu::kFreshColorAttachment);
  gpu::transition(cmd, gbuffer_->depth.get(), gbuffer_->depth.aspect, gpu::kFreshDepthAttachment);

  // Bounded lighting reads the colour targets only where this pass wrote depth, so only depth is
  // cleared (28 of the 32 bytes per pixel not touched); full-screen lighting tells background from
  // the cleared albedo's alpha.
  const VkAttachmentLoadOp color_load = desc_.lighting_bounds == LightingBounds::covered
                                            ? VK_ATTACHMENT_LOAD_OP_DONT_CARE
                                            : VK_ATTACHMENT_LOAD_OP_CLEAR;
  VkRenderingAttachmentInfo colors[3];
  for (int i = 0; i < 3; ++i)
    colors[i] = gpu::attachment(gbuffer_->color[i].view.get(), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, color_load,
                                VK_ATTACHMENT_STORE_OP_STORE);
  // The shadow march reads positions at any pixel: where no texel is, one far behind everything
  // (kShadowFarBehind along the view direction), so that one fetch says both "empty" and "not in front".
  if (frame.shadow_lights) {
    colors[2].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    const glm::dvec3 far = -double(gpu::kShadowFarBehind) * frame.view_dir;
    colors[2].clearValue.color = {{float(far.x), float(far.y), float(far.z), 0.0f}};
  }
  VkClearValue farthest{};
  farthest.depthStencil = {1.0f, 0};
  const VkRenderingAttachmentInfo depth =
      gpu::attachment(gbuffer_->depth.view.get(), VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_ATTACHMENT_LOAD_OP_CLEAR,
                      VK_ATTACHMENT_STORE_OP_STORE, farthest);
  gpu::begin_rendering(cmd, gbuffer_->extent, colors, &depth);
  const std::span<const PreparedFrame::SpriteDraw> draws = frame.gbuffer_draws();
  if (!draws.empty()) {
    binder.bind(p);
    for (size_t i = 0; i < draws.size();) {
      const PageId page = draws[i].page;
      binder.bind_page(page);
      if (binder.from_buffer) {  // one draw per run of objects on the same page (their vertices follow on)
        size_t end = i;
        while (end < draws.size() && draws[end].page == page) ++end;
        binder.draw_triangles(nullptr, draws[i].first, draws[end - 1].first + draws[end - 1].count - draws[i].first);
        i = end;
      } else {
        binder.draw_triangles(&frame.objects[draws[i].object], draws[i].first, draws[i].count);
        ++i;
      }
    }
  }
  vkCmdEndRendering(cmd);

  for (const gpu::Image& image : gbuffer_->color)
    gpu::transition(cmd, image.get(), image.aspect,
                    {.from = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                     .to = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                     .src_stage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     .src_access = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                     .dst_stage = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                     .dst_access = VK_ACCESS_2_SHADER_SAMPLED_READ_BIT});
  gpu::transition(cmd, gbuffer_->depth.get(), gbuffer_->depth.aspect,
                  {.from = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                   .to = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                   .src_stage = gpu::kDepthTestStages,
                   .src_access = gpu::kDepthAttachmentAccess,
                   .dst_stage = gpu::kDepthTestStages,
                   .dst_access = gpu::kDepthAttachmentAccess});
}

// 2. Each covered screen pixel lit once from the G-buffer: the rects over covered tiles, depth-tested
// (LightingBounds::covered), or one rect over the target that also writes the background.
void Renderer::record_lighting_pass(VkCommandBuffer cmd, const gpu::Pipeline& p, const PreparedFrame& frame,
                                    SpriteBinder& binder) const {
  if (frame.lighting_rects.empty()) return;
  binder.bind(p);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.layout.get(), gpu::kSetGBuffer, 1, &gbuffer_->set, 0,
                          nullptr);
  bind_shadow_set(cmd, p);
  vkCmdDraw(cmd, 6 * uint32_t(frame.lighting_rects.size()), 1, 0, 0);
  ++binder.stats.draws;
}

// 3. Translucent texels blended over the lit image, back to front, depth-tested against the G-buffer.
void Renderer::record_forward_pass(const gpu::Pipeline& p, const PreparedFrame& frame, SpriteBinder& binder) const {
  binder.bind(p);
  bind_shadow_set(binder.cmd, p);
  for (const PreparedFrame::SpriteDraw& d : frame.forward_draws()) {
    binder.bind_page(d.page);
    binder.draw_rects(&frame.objects[d.object], d.first, d.count);
  }
}

FrameStats Renderer::record(VkCommandBuffer cmd, const gpu::FrameTarget& target, const FrameDesc& frame) {
  const auto start = std::chrono::steady_clock::now();
  check_frame(target, frame);
  retired_.begin_frame(frame.frame_slot);  // the slot's previous frame has finished: its leftovers go
  ensure_gbuffer(target.extent);

  FrameStats stats;
  const PreparedFrame prepared = prepare(target.extent, frame, stats);
  Slot& slot = *slots_[frame.frame_slot];
  stats.bytes_uploaded = upload(slot, prepared);
  // Pipelines before any command: a variant that fails to build throws with nothing half recorded.
  const gpu::Pipeline& gbuffer_pipeline = pipeline(Pass::gbuffer, prepared.gbuffer_spec);
  const bool full_screen = desc_.lighting_bounds == LightingBounds::full_screen;
  const gpu::Pipeline& lighting_pipeline =
      pipeline(full_screen ? Pass::lighting_full_screen : Pass::lighting, prepared.lighting_spec);
  const gpu::Pipeline* forward_pipeline =
      prepared.forward_draws().empty() ? nullptr : &pipeline(Pass::forward, prepared.lighting_spec);

  SpriteBinder binder{cmd, pages_, slot.set, desc_.object_path == ObjectPath::instance_buffer, stats};
  record_gbuffer_pass(cmd, gbuffer_pipeline, prepared, binder);
  // The lighting and forward passes share one scope: the target, and the G-buffer's depth loaded for
  // the forward pass's depth test.
  // Full screen, the lighting writes every pixel; bounded, the pixels it skips show the background.
  VkClearValue background{};
  const glm::vec3 b = gpu::is_srgb_format(desc_.color_format) ? srgb_decoded(frame.background) : frame.background;
  background.color = {{b.r, b.g, b.b, 1.0f}};
  const VkRenderingAttachmentInfo color = gpu::attachment(
      target.color_view, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
      full_screen ? VK_ATTACHMENT_LOAD_OP_DONT_CARE : VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_STORE,
      background);
  const VkRenderingAttachmentInfo depth =
      gpu::attachment(gbuffer_->depth.view.get(), VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_ATTACHMENT_LOAD_OP_LOAD,
                      VK_ATTACHMENT_STORE_OP_DONT_CARE);
  gpu::begin_rendering(cmd, target.extent, {&color, 1}, &depth);
  record_lighting_pass(cmd, lighting_pipeline, prepared, binder);
  if (forward_pipeline) record_forward_pass(*forward_pipeline, prepared, binder);
  vkCmdEndRendering(cmd);
  if (frame.overlay) record_overlay_pass(cmd, target, frame);

  stats.cpu_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

}  // namespace relume::runtime
