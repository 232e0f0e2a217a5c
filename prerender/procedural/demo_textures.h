// The demo's textures, made in code: periodic value noise, cellular noise and patterns, so each one tiles
// seamlessly (a texture coordinate of 1 wraps to 0) and neighbouring tiles meet without a seam.
// RGBA8, sRGB-encoded as glTF's baseColorTexture expects, kDemoTextureSize square, the same bytes in
// every run.
#pragma once

#include <cstdint>

#include "engine/image/cpu_image.h"

namespace relume::prerender {

enum class DemoTexture : uint8_t {
  grass,    // meadow: patches of light and dark green, blades, a few flowers
  dirt,     // trodden path: brown with pebbles
  soil,     // a tile's cut sides: layered earth with stones
  stone,    // masonry: staggered courses of grey blocks with mortar
  cobble,   // a paving stone's face: speckled grey
  roof,     // clay roof tiles in overlapping rows
  plaster,  // lime-washed wall, faintly stained
  wood,     // planks with grain along u
  bark,     // furrows along v
  leaves,   // foliage clusters
};

inline constexpr uint32_t kDemoTextureSize = 128;

const char* to_string(DemoTexture texture);
CpuImage demo_texture(DemoTexture texture);

}  // namespace relume::prerender
