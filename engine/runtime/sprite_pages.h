// Sprite pages: the layers of many sprites packed into a few GPU textures with the paper's packer
// (engine/atlas), one descriptor set per page, so a frame binds a set only when the page changes.
// All textures of a page share one layout: a facing's colour, normal and offset texels sit in the
// same rectangle of each texture, with a ring of padding (transparent texels) around it.
#pragma once

#include <compare>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan_core.h>

#include "engine/atlas/binary_tree_packer.h"
#include "engine/gpu/handle.h"
#include "engine/gpu/resources.h"
#include "engine/runtime/facing_coverage.h"
#include "engine/runtime/sprite_source.h"

namespace relume::gpu {
class Device;
}

namespace relume::runtime {

struct PageDesc {
  uint32_t size = 1024;  // square pages, clamped to the device's maxImageDimension2D
  uint32_t padding = 1;  // texels kept free around every facing (bilinear needs 1)
};

// Handles (sokol-style): an index in a struct of its own, so passing a page where a sprite or a facing
// is meant does not compile.
struct SpriteId {
  uint32_t index = 0;  // into SpritePages' sprites, in the order they were added
  auto operator<=>(const SpriteId&) const = default;
};
struct PageId {
  uint32_t index = 0;  // into SpritePages' pages, in the order they were opened
  auto operator<=>(const PageId&) const = default;
};
struct FacingId {
  uint32_t index = 0;  // into PagedSprite::facings of one sprite
  auto operator<=>(const FacingId&) const = default;
};

// Where one facing lives.
struct PagedFacing {
  double facing_deg = 0.0;
  PageId page;
  atlas::Rect rect;                 // content rect on the page (the trimmed facing)
  uint32_t trim_x = 0, trim_y = 0;  // the rect's corner in the sprite's image coordinates
  bool empty = false;               // nothing covered: never drawn
  bool has_opaque = false;          // some texel has alpha 255 (G-buffer pass)
  bool has_translucent = false;     // some texel has 0 < alpha < 255 (forward pass)
  FacingCoverage coverage;          // where its opaque and translucent texels lie, row by row
};

// What the renderer needs of a sprite once its texels are on the GPU.
struct PagedSprite {
  std::string name;
  double view_angle_deg = 30.0;
  double origin_x = 0.0, origin_y = 0.0;
  uint32_t width = 0, height = 0;
  glm::dvec3 box_min{0.0}, box_max{0.0};
  bool glossy = false;
  std::vector<PagedFacing> facings;     // every view, as SpriteTexels::facings
  std::vector<Pose> poses;              // never empty: poses[0] the rest pose
  std::vector<AnimationClip> animations;

  const PagedFacing& facing(FacingId id) const { return facings.at(id.index); }
};

class SpritePages {
 public:
  SpritePages(const gpu::Device& device, const PageDesc& desc = {});
  ~SpritePages();
  SpritePages(const SpritePages&) = delete;
  SpritePages& operator=(const SpritePages&) = delete;

  // Packs and uploads every facing; a full page opens a new one. May be called between frames while
  // rendering: the upload orders itself after earlier reads of the page (queue-order barrier), and its
  // one-shot submit waits on a fence, which also waits for the frames in flight before it. Throws relume::Error (input) when a facing is larger than a page.
  SpriteId add(const std::string& name, const SpriteTexels& texels);

  // Frees the sprite's place: a page left with nothing of a loaded sprite is packed anew by later adds
  // (and cleared first, on the queue like an upload: frames submitted before finish reading it), so
  // loading and removing over and over stays within the pages the peak needed. The id may later name
  // another sprite. Nothing is submitted here.
  void remove(SpriteId id);
  bool contains(SpriteId id) const { return id.index < sprites_.size() && loaded_[id.index]; }
  const PagedSprite& sprite(SpriteId id) const { return sprites_.at(id.index); }
  size_t sprite_count() const { return sprites_.size() - free_slots_.size(); }
  uint32_t page_count() const { return uint32_t(pages_.size()); }  // opened so far (GPU memory held)
  uint32_t live_page_count() const;                                  // holding a loaded sprite's texels
  VkDescriptorSet page_set(PageId page) const;
  double occupancy(PageId page) const;  // content texels / page texels
  uint32_t page_size() const { return size_; }
  // The page's texels read back (tests): texture 0 colour RGBA8, 1 normal and 2 offset RGBA16.
  CpuImage read_texture(PageId page, uint32_t texture) const;

 private:
  struct Page;
  Page& open_page();
  void clear_page(Page& page, bool reuse);

  const gpu::Device& device_;
  uint32_t size_ = 0;
  uint32_t padding_ = 0;
  gpu::UniqueDescriptorSetLayout set_layout_;
  gpu::UniqueSampler sampler_;
  std::vector<std::unique_ptr<Page>> pages_;
  std::vector<PagedSprite> sprites_;
  std::vector<bool> loaded_;           // beside sprites_: false for a removed sprite's slot
  std::vector<uint32_t> free_slots_;  // removed sprites' slots, reused by add()
};

}  // namespace relume::runtime
