// A pixel rectangle on an atlas page: x, y of the top-left texel (y down, as images are stored),
// w x h texels. Shared by the packer, the sprite pages and the sheet writers.
#pragma once

#include <cstdint>

namespace relume::atlas {

struct Rect {
  uint32_t x = 0;
  uint32_t y = 0;
  uint32_t w = 0;
  uint32_t h = 0;

  friend bool operator==(const Rect&, const Rect&) = default;
};

}  // namespace relume::atlas
