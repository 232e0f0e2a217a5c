// Where a facing's texels lie, as the few rects the sprite passes draw instead of its whole trimmed
// quad: llvmpipe (and any GPU) pays for every rasterized pixel, discarded or not, so the G-buffer pass
// draws only rects that hold opaque texels and the forward pass only rects that hold translucent ones
// (a tile's antialiased outline is a tenth of its quad).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/image/cpu_image.h"

namespace relume::runtime {

// Half-open, in texels of the facing's trimmed image (0,0 = its top-left texel).
struct TexelRect {
  uint32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool operator==(const TexelRect&) const = default;
};

// Rows are taken kCoverageBlock at a time: finer bands fit slanted edges closer but cost more rects.
inline constexpr uint32_t kCoverageBlock = 8;

struct FacingCoverage {
  // Per band: the span from its leftmost to its rightmost opaque texel (bands with equal spans merged).
  std::vector<TexelRect> opaque;
  // Per band: runs of kCoverageBlock-wide columns holding a translucent texel, each tightened to them.
  std::vector<TexelRect> translucent;
};

// color: RGBA8, straight alpha (255 = opaque, 1..254 = translucent, 0 = not there).
FacingCoverage facing_coverage(const CpuImage& color);

}  // namespace relume::runtime
