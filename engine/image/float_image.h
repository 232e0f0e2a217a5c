// A float RGBA image: what the pre-renderer's GPU passes read back, and what the layer encoders in
// engine/sprite/encoding.h take.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec4.hpp>

namespace relume {

// Rows top to bottom.
struct FloatImage {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<glm::vec4> texels;

  static FloatImage make(uint32_t w, uint32_t h) {
    return {w, h, std::vector<glm::vec4>(size_t(w) * h, glm::vec4(0.0f))};
  }
  glm::vec4& at(uint32_t x, uint32_t y) { return texels[size_t(y) * width + x]; }
  const glm::vec4& at(uint32_t x, uint32_t y) const { return texels[size_t(y) * width + x]; }
};

}  // namespace relume
