#include "engine/runtime/facing_coverage.h"

#include <algorithm>

namespace relume::runtime {

FacingCoverage facing_coverage(const CpuImage& color) {
  FacingCoverage out;
  const uint32_t w = color.width, h = color.height, b = kCoverageBlock;
  const uint32_t columns = (w + b - 1) / b;
  std::vector<uint32_t> run_min(columns), run_max(columns);  // translucent x extent per column block
  for (uint32_t y0 = 0; y0 < h; y0 += b) {
    const uint32_t y1 = std::min(y0 + b, h);
    uint32_t opaque_min = w, opaque_max = 0;
    std::fill(run_min.begin(), run_min.end(), w);
    std::fill(run_max.begin(), run_max.end(), 0u);
    for (uint32_t y = y0; y < y1; ++y)
      for (uint32_t x = 0; x < w; ++x) {
        const uint8_t a = color.u8(x, y, 3);
        if (a == 255) {
          opaque_min = std::min(opaque_min, x), opaque_max = std::max(opaque_max, x + 1);
        } else if (a > 0) {
          run_min[x / b] = std::min(run_min[x / b], x), run_max[x / b] = std::max(run_max[x / b], x + 1);
        }
      }
    if (opaque_min < opaque_max) {
      TexelRect r{opaque_min, y0, opaque_max, y1};
      if (!out.opaque.empty() && out.opaque.back().x0 == r.x0 && out.opaque.back().x1 == r.x1 &&
          out.opaque.back().y1 == y0)
        out.opaque.back().y1 = y1;
      else
        out.opaque.push_back(r);
    }
    for (uint32_t c = 0; c < columns;) {
      if (run_min[c] >= run_max[c]) {
        ++c;
        continue;
      }
      TexelRect r{run_min[c], y0, run_max[c], y1};
      for (++c; c < columns && run_min[c] < run_max[c]; ++c) r.x1 = run_max[c];
      out.translucent.push_back(r);
    }
  }
  return out;
}

}  // namespace relume::runtime
