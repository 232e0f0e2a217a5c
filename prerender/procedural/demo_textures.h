// The demo's textures, made in code: periodic value noise, cellular noise and patterns, so each one tiles
// seamlessly (a texture coordinate of 1 wraps to 0) and neighbouring tiles meet without a seam.
// RGBA8, sRGB-encoded as glTF's baseColorTexture expects, kDemoTextureSize square, the same bytes in
// every run.
#pragma once

#include <cstddef>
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

inline constexpr size_t kDemoTextureCount = 10;  // every DemoTexture, leaves the last

const char* to_string(DemoTexture texture);
// Computes the texture (a few milliseconds each).
CpuImage make_demo_texture(DemoTexture texture);
// The texture, computed once per process: the demo's models share them (grass alone is on five tiles).
const CpuImage& demo_texture(DemoTexture texture);

}  // namespace relume::prerender
