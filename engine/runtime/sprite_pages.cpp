#include "engine/runtime/sprite_pages.h"

#include "engine/core/limits.h"

#include <algorithm>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "engine/gpu/context.h"
#include "engine/gpu/pipeline.h"
#include "engine/runtime/set_layouts.h"
#include "relume/error.h"

namespace relume::runtime {

namespace {

constexpr VkFormat kPageFormats[gpu::kPageTextureCount] = {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R16G16B16A16_UNORM,
                                                           VK_FORMAT_R16G16B16A16_UNORM};
constexpr const char* kPageNames[gpu::kPageTextureCount] = {"sprite page colour", "sprite page normal",
                                                            "sprite page offset"};

}  // namespace

struct SpritePages::Page {
  atlas::BinaryTreePacker packer;
  uint32_t live_facings = 0;  // placed facings of loaded sprites; at 0 the page is packed anew
  bool stale = false;         // holds texels of sprites no longer on it: cleared before the next upload
  gpu::Image textures[gpu::kPageTextureCount];
  gpu::UniqueDescriptorPool pool;
  VkDescriptorSet set = VK_NULL_HANDLE;
  explicit Page(const atlas::PackerDesc& d) : packer(d) {}
};

SpritePages::SpritePages(const gpu::Device& device, const PageDesc& desc) : device_(device) {
  size_ = std::min(desc.size, device.info().limits.maxImageDimension2D);
  padding_ = desc.padding;
  if (size_ == 0) throw std::invalid_argument("sprite pages: the page size must not be 0");
  set_layout_ = gpu::create_set_layout(device, texture_set_bindings(), "the sprite page set layout");
  sampler_ = gpu::create_sampler(device, {.filter = VK_FILTER_NEAREST});
}

SpritePages::~SpritePages() = default;

// Padding and free space are zero: transparent background wherever a tap may land. A page in use
// (`reuse`) is cleared after earlier frames' reads of it, as an upload is (queue order).
void SpritePages::clear_page(Page& page, bool reuse) {
  device_.submit_once(
      [&](VkCommandBuffer cmd) {
        for (const gpu::Image& image : page.textures) {
          gpu::transition(cmd, image.get(), image.aspect,
                          {.from = reuse ? VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL : VK_IMAGE_LAYOUT_UNDEFINED,
                           .to = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                           .src_stage = reuse ? VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT : VK_PIPELINE_STAGE_2_NONE,
                           .src_access = reuse ? VK_ACCESS_2_SHADER_SAMPLED_READ_BIT : VK_ACCESS_2_NONE,
                           .dst_stage = VK_PIPELINE_STAGE_2_CLEAR_BIT,
                           .dst_access = VK_ACCESS_2_TRANSFER_WRITE_BIT});
          VkClearColorValue zero{};
          VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
          vkCmdClearColorImage(cmd, image.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &zero, 1, &range);
          gpu::transition(cmd, image.get(), image.aspect,
                          {.from = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                           .to = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                           .src_stage = VK_PIPELINE_STAGE_2_CLEAR_BIT,
                           .src_access = VK_ACCESS_2_TRANSFER_WRITE_BIT,
                           .dst_stage = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                           .dst_access = VK_ACCESS_2_SHADER_SAMPLED_READ_BIT});
        }
      },
      reuse ? "clearing an emptied sprite page for reuse" : "clearing a new sprite page");
}

SpritePages::Page& SpritePages::open_page() {
  auto page = std::make_unique<Page>(atlas::PackerDesc{size_, size_, padding_});
  for (uint32_t t = 0; t < gpu::kPageTextureCount; ++t)
    page->textures[t] = gpu::create_image(
        device_,
        {.width = size_,
         .height = size_,
         .format = kPageFormats[t],
         .usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
         .debug_name = kPageNames[t]});
  clear_page(*page, false);
  VkDescriptorPoolSize pool_size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, gpu::kPageTextureCount};
  page->pool = gpu::create_descriptor_pool(device_, {.max_sets = 1, .sizes = {&pool_size, 1}});
  page->set = gpu::allocate_descriptor_set(device_, page->pool.get(), set_layout_.get());
  for (uint32_t t = 0; t < gpu::kPageTextureCount; ++t)
    gpu::write_combined_image_sampler(device_, page->set, t, page->textures[t].view.get(), sampler_.get());
  pages_.push_back(std::move(page));
  return *pages_.back();
}

SpriteId SpritePages::add(const std::string& name, const SpriteTexels& texels) {
  PagedSprite sprite;
  sprite.name = name;
  sprite.view_angle_deg = texels.view_angle_deg;
  sprite.origin_x = texels.origin_x;
  sprite.origin_y = texels.origin_y;
  sprite.width = texels.width;
  sprite.height = texels.height;
  sprite.box_min = texels.box_min;
  sprite.box_max = texels.box_max;
  sprite.glossy = texels.glossy;
  sprite.poses = sprite_poses(texels);
  sprite.animations = texels.animations;

  // Place every facing first (opening pages as needed), then upload per page in one submission.
  struct Upload {
    const FacingTexels* facing;
    PagedFacing placed;
  };
  std::vector<Upload> uploads;
  try {
    for (const FacingTexels& f : texels.facings) {
      PagedFacing placed;
      placed.facing_deg = f.facing_deg;
      placed.trim_x = f.x;
      placed.trim_y = f.y;
      if (f.width == 0 || f.height == 0) {
        placed.empty = true;
        sprite.facings.push_back(placed);
        continue;
      }
      // Hand-built texels (tests, tools) must have the page formats, or the copies would read past them.
      auto fits = [&](const CpuImage& image, PixelType type) {
        return image.width == f.width && image.height == f.height && image.channels == 4 && image.type == type &&
               image.pixels.size() == size_t(f.width) * f.height * 4 * pixel_type_size(type);
      };
      if (!fits(f.color, PixelType::u8) || !fits(f.normal, PixelType::u16) || !fits(f.offset, PixelType::u16))
        throw std::invalid_argument(texels.folder.string() + ": facing " + std::to_string(f.facing_deg) +
                                    ": texels are not in the page formats (RGBA8 colour, RGBA16 normal and offset)");
      placed.coverage = facing_coverage(f.color);
      placed.has_opaque = placed.coverage.any_opaque;
      placed.has_translucent = placed.coverage.any_translucent;
      atlas::BinaryTreePacker probe({size_, size_, padding_});
      if (!probe.fits_empty_page(f.width, f.height))
        throw Error(ErrorKind::input, texels.folder.string() + ": a facing of " + std::to_string(f.width) + "x" +
                                          std::to_string(f.height) + " texels does not fit a " + std::to_string(size_) +
                                          " px sprite page (pre-render it smaller, or use fewer supersampled pixels)");
      // The first page with room, else a new one.
      std::optional<atlas::Rect> rect;
      uint32_t page = 0;
      for (; page < pages_.size(); ++page)
        if ((rect = pages_[page]->packer.insert(f.width, f.height))) break;
      if (!rect) {
        if (pages_.size() >= current_limits().sprite_pages)
          throw Error(ErrorKind::input, texels.folder.string() + ": its texels need sprite page " +
                                            std::to_string(pages_.size() + 1) + ", above " +
                                            limit_hint("sprite_pages", current_limits().sprite_pages));
        rect = open_page().packer.insert(f.width, f.height);
      }
      placed.page = PageId{page};
      placed.rect = *rect;
      sprite.facings.push_back(placed);
      uploads.push_back({&f, placed});
    }

    for (uint32_t page = 0; page < pages_.size(); ++page) {
      std::vector<const Upload*> mine;
      for (const Upload& u : uploads)
        if (u.placed.page.index == page) mine.push_back(&u);
      if (mine.empty()) continue;
      VkDeviceSize bytes = 0;
      // Each region starts on a 16-byte boundary: copies need offsets that are multiples of the texel size.
      auto aligned = [](VkDeviceSize n) { return (n + 15) & ~VkDeviceSize(15); };
      for (const Upload* u : mine)
        bytes += aligned(u->facing->color.pixels.size()) + aligned(u->facing->normal.pixels.size()) +
                 aligned(u->facing->offset.pixels.size());
      gpu::Buffer staging = gpu::create_buffer(device_, {.size = bytes,
                                                         .usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                                         .memory = gpu::MemoryUse::upload,
                                                         .debug_name = "sprite page staging"});
      std::vector<VkBufferImageCopy> regions[gpu::kPageTextureCount];
      VkDeviceSize at = 0;
      for (const Upload* u : mine) {
        const CpuImage* images[gpu::kPageTextureCount] = {&u->facing->color, &u->facing->normal, &u->facing->offset};
        for (uint32_t t = 0; t < gpu::kPageTextureCount; ++t) {
          std::memcpy(static_cast<std::byte*>(staging.mapped) + at, images[t]->pixels.data(), images[t]->pixels.size());
          VkBufferImageCopy r{};
          r.bufferOffset = at;
          r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
          r.imageOffset = {int32_t(u->placed.rect.x), int32_t(u->placed.rect.y), 0};
          r.imageExtent = {u->placed.rect.w, u->placed.rect.h, 1};
          regions[t].push_back(r);
          at += aligned(images[t]->pixels.size());
        }
      }
      Page& p = *pages_[page];
      if (p.stale) {  // free space must be transparent again before anything new lands beside it
        clear_page(p, true);
        p.stale = false;
      }
      device_.submit_once(
          [&](VkCommandBuffer cmd) {
            for (uint32_t t = 0; t < gpu::kPageTextureCount; ++t) {
              const gpu::Image& image = p.textures[t];
              // Earlier frames' reads of this page finish before the copy overwrites free texels.
              gpu::transition(cmd, image.get(), image.aspect,
                              {.from = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                               .to = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                               .src_stage = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                               .src_access = VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                               .dst_stage = VK_PIPELINE_STAGE_2_COPY_BIT,
                               .dst_access = VK_ACCESS_2_TRANSFER_WRITE_BIT});
              vkCmdCopyBufferToImage(cmd, staging.get(), image.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                     uint32_t(regions[t].size()), regions[t].data());
              gpu::transition(cmd, image.get(), image.aspect, gpu::kCopiedToShaderRead);
            }
          },
          "uploading sprite texels to a page");
    }
  } catch (...) {
    // Pages holding nothing loaded are packed anew (and cleared before their next upload, since some of
    // this sprite's texels may have reached them); on the others its rects stay unused.
    for (auto& page : pages_)
      if (page->live_facings == 0) {
        page->packer = atlas::BinaryTreePacker({size_, size_, padding_});
        page->stale = true;
      }
    throw;
  }
  for (const PagedFacing& f : sprite.facings)
    if (!f.empty) ++pages_[f.page.index]->live_facings;
  if (!free_slots_.empty()) {  // an unloaded sprite's slot
    const uint32_t slot = free_slots_.back();
    free_slots_.pop_back();
    sprites_[slot] = std::move(sprite);
    loaded_[slot] = true;
    return SpriteId{slot};
  }
  sprites_.push_back(std::move(sprite));
  loaded_.push_back(true);
  return SpriteId{uint32_t(sprites_.size() - 1)};
}

void SpritePages::remove(SpriteId id) {
  if (!contains(id)) throw std::invalid_argument("sprite pages: removing a sprite that is not loaded");
  for (const PagedFacing& f : sprites_[id.index].facings) {
    if (f.empty) continue;
    Page& page = *pages_[f.page.index];
    if (--page.live_facings == 0) {  // nothing of a loaded sprite is left on it: whole again
      page.packer = atlas::BinaryTreePacker({size_, size_, padding_});
      page.stale = true;
    }
  }
  sprites_[id.index] = PagedSprite{};
  loaded_[id.index] = false;
  free_slots_.push_back(id.index);
}

uint32_t SpritePages::live_page_count() const {
  uint32_t n = 0;
  for (const auto& page : pages_) n += page->live_facings > 0;
  return n;
}

VkDescriptorSet SpritePages::page_set(PageId page) const { return pages_.at(page.index)->set; }

double SpritePages::occupancy(PageId page) const { return pages_.at(page.index)->packer.occupancy(); }

CpuImage SpritePages::read_texture(PageId page, uint32_t texture) const {
  const gpu::Image& image = pages_.at(page.index)->textures[texture];
  CpuImage out = CpuImage::make(size_, size_, 4, texture == 0 ? PixelType::u8 : PixelType::u16);
  gpu::read_image(device_, image, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, out.pixels);
  return out;
}

}  // namespace relume::runtime
