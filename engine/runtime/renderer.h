// The runtime's frame: sprites whose texels carry 3D positions, lit by any number of lights. Three
// passes (relume/runtime.h has the picture): G-buffer of the opaque texels with depth from each texel's
// reconstructed position (no painter's sorting), one lighting pass over the covered pixels with every
// light or per-tile light lists, and a forward pass for translucent texels blended over the result.
// Each pass rasterizes only where its texels are (facing_coverage.h): on llvmpipe every pixel costs.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <vulkan/vulkan_core.h>
#include <glm/vec3.hpp>

#include "relume/error.h"
#include "engine/gpu/context.h"
#include "engine/gpu/handle.h"
#include "engine/gpu/image_limits.h"
#include "engine/gpu/pipeline.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/retire_list.h"
#include "engine/gpu/target.h"
#include "engine/lighting/light_binning.h"
#include "engine/lighting/lights.h"
#include "engine/lighting/reference.h"
#include "engine/runtime/sprite_pages.h"
#include "engine/view/placement.h"

namespace relume::runtime {

// How per-object data reaches the sprite shaders: push constants (the default) or a storage buffer read
// as objects[gl_InstanceIndex]. Both stay: with the object read in the vertex stage only, the two are
// within 7% on lavapipe as the CLI runs it, and the buffer suits GPU culling later (docs/PERFORMANCE.md).
enum class ObjectPath { push_constants, instance_buffer };

// Which pixels the lighting pass shades. Both give the same image (tested); relume-bench times them.
enum class LightingBounds {
  covered,      // only screen tiles a sprite quad touches, and in them only pixels with a G-buffer texel
  full_screen,  // every pixel of the target (the first renderer's frame)
};

// How a pixel finds its point and spot lights.
enum class LightLoop {
  automatic,   // all lights in one loop when every tile lists every light (nothing to cull), else tiles
  tile_lists,  // always the per-tile lists
  all_lights,  // always every light (no culling: exact for any falloff)
};

struct RendererDesc {
  VkFormat color_format = VK_FORMAT_R8G8B8A8_UNORM;  // the target's; an sRGB format is handled
  ObjectPath object_path = ObjectPath::push_constants;
  LightingBounds lighting_bounds = LightingBounds::covered;
  LightLoop light_loop = LightLoop::automatic;
  int tile_size = 16;  // screen px per light-list tile
  uint32_t frames_in_flight = 2;
};

struct ClipBox {
  glm::dvec3 min{0.0}, max{0.0};  // world px relative to the object's position
};

struct DrawObject {
  SpriteId sprite;
  glm::dvec3 position{0.0};   // world px of the sprite's origin
  double rotation_deg = 0.0;  // the nearest facing is drawn
  std::optional<ClipBox> clip;
  uint32_t pose = 0;  // PagedSprite::poses: 0 the rest pose, then animation frames (animation_frame_at)
};

struct FrameView {
  double angle_deg = 30.0;
  glm::dvec3 centre{0.0};  // world point at the centre of the target
  double zoom = 1.0;       // screen px per world px
  view::Placement placement = view::Placement::pixel;  // where sprite images land (engine/view/placement.h)
};

struct FrameDesc {
  FrameView view;
  const lighting::LightSet* lights = nullptr;  // world space, double precision
  lighting::Options options;                   // mode, exposure, tone map (view angle comes from `view`)
  bool specular = true;                        // extended mode: Blinn-Phong for glossy sprites
  glm::vec3 background{0.0f};                  // display-encoded colour where no sprite is
  std::span<const DrawObject> objects;
  // < frames_in_flight; the slot's previous frame must have finished (its fence waited on). What the
  // renderer replaces while recording a slot (a resized G-buffer) lives until the slot comes round again.
  uint32_t frame_slot = 0;
  // Recorded after the forward pass in a rendering scope of its own with the target's colour attachment
  // only (loaded, no depth): overlays, debug drawing.
  std::function<void(VkCommandBuffer, const gpu::FrameTarget&)> overlay;
};

struct FrameStats {
  uint32_t objects_drawn = 0;
  uint32_t objects_culled = 0;  // off screen, clipped away or empty facings
  uint32_t draws = 0;           // draw calls of the frame (sprite passes and lighting)
  uint32_t page_binds = 0;
  uint32_t point_lights = 0, spot_lights = 0, directional_lights = 0;  // without the shadow-casting ones
  uint32_t shadowed_lights = 0;  // shadow-casting lights of any kind (each marches a ray per lit pixel)
  uint32_t max_lights_per_tile = 0;
  double mean_lights_per_tile = 0.0;
  bool light_lists_used = false;  // the lighting read per-tile lists (LightLoop) this frame
  // Pixels rasterized per pass (quad areas on screen; what the fragment shaders run on).
  uint64_t gbuffer_pixels = 0, lighting_pixels = 0, forward_pixels = 0;
  uint64_t bytes_uploaded = 0;  // frame uniforms, lights, tile lists, object buffer, push constants
  double cpu_ms = 0.0;          // recording, binning and buffer writes
};

// A sprite drawn at another view angle than the frame's: an error, never a wrong image.
struct ViewAngleMismatch : Error {
  explicit ViewAngleMismatch(const std::string& message) : Error(ErrorKind::input, message) {}
};

// Device memory a frame of `extent` takes in images of its own: the G-buffer (three colour layers and
// depth), the target (`target_texel_bytes` a pixel) and, when the frame is read back, a buffer of the
// target's size. Sprite pages, light lists and shadow data come on top.
uint64_t frame_image_bytes(VkExtent2D extent, uint32_t target_texel_bytes, bool readback);

// What one device can draw (engine/gpu/image_limits.h), for the frame's images above.
using FrameLimits = gpu::ImageLimits;
// Refuses, before anything is allocated, a frame the device cannot hold: Error kind input naming
// `what` (e.g. "scene.json: output"), the size asked for, the limit it passes and the device.
void check_frame_extent(const FrameLimits& limits, VkExtent2D extent, uint32_t target_texel_bytes, bool readback,
                        const std::string& what);
// The largest extent of `wanted`'s aspect ratio that check_frame_extent accepts (the viewer shrinks a
// window grown past the device's limits to it).
VkExtent2D clamp_frame_extent(const FrameLimits& limits, VkExtent2D wanted, uint32_t target_texel_bytes, bool readback);

class Renderer {
 public:
  Renderer(const gpu::Device& device, const SpritePages& pages, const RendererDesc& desc);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Records the whole frame into `cmd`. The target's colour image is in COLOR_ATTACHMENT_OPTIMAL on
  // entry and left so. A target of a new size gets a new G-buffer; the old one is retired (kept until
  // this frame slot is recorded again), so nothing waits for the device.
  FrameStats record(VkCommandBuffer cmd, const gpu::FrameTarget& target, const FrameDesc& frame);

  const RendererDesc& desc() const { return desc_; }

 private:
  // The frame's passes in recording order; each has its pipeline.
  enum class Pass : uint8_t { gbuffer, lighting, lighting_full_screen, forward };
  struct Slot;
  struct GBuffer;
  struct PreparedFrame;
  struct SpriteBinder;

  void check_frame(const gpu::FrameTarget& target, const FrameDesc& frame) const;
  void ensure_gbuffer(VkExtent2D extent);
  // Frame preparation, on the CPU: facings, screen quads and clip boxes (prepare_objects), draw order,
  // light lists per tile (prepare_lights), uniforms and specialization.
  PreparedFrame prepare(VkExtent2D extent, const FrameDesc& frame, FrameStats& stats);
  void prepare_objects(const lighting::View& view, const FrameDesc& frame, PreparedFrame& out, FrameStats& stats) const;
  void prepare_lights(const lighting::View& view, const FrameDesc& frame, bool specular, PreparedFrame& out,
                      FrameStats& stats);
  double binning_threshold(const lighting::Options& options, bool specular);
  void lighting_rects(const lighting::View& view, PreparedFrame& out, FrameStats& stats) const;
  uint64_t upload(Slot& slot, const PreparedFrame& frame) const;  // returns the bytes written
  // Pass recording, one function per pass (the overlay's is a free function: it needs no renderer).
  const gpu::Pipeline& pipeline(Pass pass, std::span<const gpu::SpecValue> spec);
  void record_gbuffer_pass(VkCommandBuffer cmd, const gpu::Pipeline& p, const PreparedFrame& frame,
                           SpriteBinder& binder) const;
  void record_lighting_pass(VkCommandBuffer cmd, const gpu::Pipeline& p, const PreparedFrame& frame,
                            SpriteBinder& binder) const;
  void record_forward_pass(const gpu::Pipeline& p, const PreparedFrame& frame, SpriteBinder& binder) const;
  void bind_shadow_set(VkCommandBuffer cmd, const gpu::Pipeline& p) const;

  const gpu::Device& device_;
  const SpritePages& pages_;
  RendererDesc desc_;
  gpu::SetBindings frame_bindings_, texture_bindings_;
  gpu::UniqueDescriptorSetLayout frame_layout_, gbuffer_layout_;
  gpu::UniqueDescriptorPool pool_;
  gpu::UniqueSampler sampler_;
  std::vector<std::unique_ptr<Slot>> slots_;
  std::unique_ptr<GBuffer> gbuffer_;
  std::map<std::vector<uint32_t>, gpu::Pipeline> pipelines_;
  lighting::TileLists point_tiles_, spot_tiles_;
  lighting::LightSet unshadowed_;  // prepare_lights' scratch: the frame's lights less the shadow-casting ones
  mutable std::vector<uint8_t> covered_tiles_;  // lighting_rects' scratch, kept to reuse its memory
  mutable std::vector<TexelSpan> span_scratch_;        // the sprite rects' and polygons' likewise
  mutable std::vector<glm::dvec2> polygon_scratch_;
  std::map<std::pair<int, double>, double> display_slopes_;  // (tone map, exposure) -> slope
  gpu::RetireList retired_;  // last, so destroyed first: before the sampler a retired G-buffer's set names
};

// Where the object origin lands on screen (px, y down): its projection, placed by view::placed_origin
// (with Placement::pixel, moved so the image's top-left corner sits on a whole pixel). What the renderer
// draws; the CPU reference and the GL2 path use it too.
glm::dvec2 placed_origin(const lighting::View& view, view::Placement placement, const PagedSprite& sprite,
                         const glm::dvec3& position);
glm::dvec2 placed_origin(const lighting::View& view, view::Placement placement, double origin_x, double origin_y,
                         const glm::dvec3& position);

// Which of `facings` (anything with a facing_deg: PagedFacing, FacingTexels) an object rotated by
// `rotation_deg` in pose `pose` shows: the nearest of the pose's facings across the 360-degree wrap, ties to
// the first; the pose's first when it has none. The one rule the renderer, the CPU reference and the GL2
// path all place objects by. `pose` must be valid (check_pose).
template <class Facings>
uint32_t nearest_facing_index(const Facings& facings, double rotation_deg, Pose pose) {
  uint32_t best = pose.first_facing;
  double best_distance = std::numeric_limits<double>::infinity();
  for (uint32_t i = pose.first_facing; i < pose.first_facing + pose.facing_count; ++i) {
    double d = std::fmod(std::abs(facings[i].facing_deg - rotation_deg), 360.0);
    d = std::min(d, 360.0 - d);
    if (d < best_distance - 1e-9) best_distance = d, best = i;
  }
  return best;
}
// Throws std::invalid_argument naming the sprite when `pose` is not one of its poses.
void check_pose(const std::string& sprite_name, size_t pose_count, uint32_t pose);
inline FacingId nearest_facing(const PagedSprite& sprite, double rotation_deg, uint32_t pose = 0) {
  check_pose(sprite.name, sprite.poses.size(), pose);
  return FacingId{nearest_facing_index(sprite.facings, rotation_deg, sprite.poses[pose])};
}

}  // namespace relume::runtime
