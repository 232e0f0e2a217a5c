// Where a facing's texels lie, so the sprite passes rasterize only the parts of its quad that hold
// texels of their kind: llvmpipe (and any GPU) pays for every rasterized pixel, discarded or not, and
// llvmpipe ~2 us more for every triangle. The G-buffer pass draws one convex polygon around the opaque
// texels (a few large triangles: a tile's hexagon is exact), the forward pass, whose pixels are dearer
// (they are lit), rects over the column blocks that hold translucent texels (a tile's outline only).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

#include "engine/image/cpu_image.h"

namespace relume::runtime {

// Translucent texels are recorded per row in blocks of this many columns.
inline constexpr uint32_t kCoverageColumns = 4;

struct FacingCoverage {
  uint32_t width = 0, height = 0;
  // Per texel row: [x0, x1) from its leftmost to its rightmost opaque texel (x0 >= x1: none).
  std::vector<uint32_t> opaque_x0, opaque_x1;
  // Per texel row, words_per_row words: bit b set if column block b holds a translucent texel.
  uint32_t words_per_row = 0;
  std::vector<uint64_t> translucent;
  bool any_opaque = false, any_translucent = false;
  // Convex, in order, in texel units (0,0 = the top-left corner of the top-left texel): every opaque
  // texel lies inside. The intersection of the half-planes bounding them in 16 directions (axes,
  // diagonals, the dimetric 1:2 slopes), so boxes seen at 30 degrees get their exact outline.
  std::vector<glm::dvec2> opaque_hull;
};

// Keeps the part of a convex polygon where dot(n, p) <= d (Sutherland-Hodgman, one plane).
std::vector<glm::dvec2> clip_convex(const std::vector<glm::dvec2>& polygon, glm::dvec2 n, double d);

// color: RGBA8, straight alpha (255 = opaque, 1..254 = translucent, 0 = not there).
FacingCoverage facing_coverage(const CpuImage& color);

// Half-open rect in the facing's texel rows and columns.
struct TexelSpan {
  uint32_t x0 = 0, x1 = 0;
};
// The translucent column runs (in texels) of the union of rows [row0, row1).
void translucent_runs(const FacingCoverage& c, uint32_t row0, uint32_t row1, std::vector<TexelSpan>& out);

}  // namespace relume::runtime
