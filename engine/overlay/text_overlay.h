// Text on top of a frame (frame time, light count, key help): a built-in 5x8 bitmap font
// (shaders/glsl/relume/font.h) drawn as instanced glyph quads, one draw per run of up to
// kTextMaxCharsPerDraw characters with the characters in push constants, so nothing is uploaded
// per frame and the overlay owns no buffers or descriptors.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include <vulkan/vulkan_core.h>

#include "engine/gpu/pipeline.h"
#include "engine/gpu/target.h"

namespace relume::overlay {

struct TextLine {
  std::string text;    // ASCII; anything unprintable (or a UTF-8 sequence) is drawn as one '?'
  int x = 8, y = 8;    // top-left of the line's box in pixels (the text starts `scale` px inside it)
  uint32_t scale = 2;  // pixels per font pixel, >= 1
  // Straight alpha, sRGB-encoded like a colour picker's values (8 bits kept): the stored bytes are the
  // same on UNORM and SRGB targets.
  std::array<float, 4> color{1, 1, 1, 1};
  bool background = true;  // a translucent black box (kTextBackgroundAlpha) behind the line
};

// The text as drawn: printable ASCII kept, every other byte or UTF-8 sequence one '?'.
std::string printable(std::string_view text);

// A line's box in pixels, which is also what the background covers: one font pixel of margin round
// glyphs advancing 6 font pixels each, 10 font pixels tall. Stack lines line_height(scale) apart.
uint32_t line_width(std::string_view text, uint32_t scale);
uint32_t line_height(uint32_t scale);

class TextOverlay {
 public:
  TextOverlay(const gpu::Device& device, VkFormat color_format);

  // Records the lines into `target` inside the caller's dynamic rendering (gpu::begin_rendering); the
  // target must have the colour format given at construction. Binds its own pipeline and leaves the
  // viewport and scissor covering the whole target. Throws std::invalid_argument for scale 0.
  void draw(VkCommandBuffer cmd, const gpu::FrameTarget& target, std::span<const TextLine> lines) const;

 private:
  gpu::Pipeline pipeline_;
  VkFormat format_;
};

}  // namespace relume::overlay
