// What the GPU layer passes produce for one view (facing x animation frame), before encoding.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec4.hpp>

namespace relume::prerender {

// Float RGBA image, rows top to bottom.
struct FloatImage {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<glm::vec4> texels;

  static FloatImage make(uint32_t w, uint32_t h) { return {w, h, std::vector<glm::vec4>(size_t(w) * h, glm::vec4(0.0f))}; }
  glm::vec4& at(uint32_t x, uint32_t y) { return texels[size_t(y) * width + x]; }
  const glm::vec4& at(uint32_t x, uint32_t y) const { return texels[size_t(y) * width + x]; }
};

// One view's layers. A pixel (or sample) is covered when position.w > 0; uncovered texels are all 0.
struct ViewLayers {
  FloatImage albedo;    // linear RGB, straight alpha (alpha = material alpha x coverage)
  FloatImage normal;    // xyz unit world-space normal (Z up), w = 1 where covered
  FloatImage position;  // xyz world pixels relative to the sprite origin, w = 1 where covered
  FloatImage material;  // x = gloss (1 - roughness), y = metallic, z = 0, w = 1 where covered
};

}  // namespace relume::prerender
