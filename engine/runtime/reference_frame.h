// A whole frame as it should be, in double precision on the CPU: every object's texels placed exactly
// where the renderer places them (placed_origin, nearest_facing, clip boxes), the nearest opaque
// texel of each pixel lit by engine/lighting/reference.h, translucent texels nearer than it blended
// over it back to front. What relume-bench and the tests hold every GPU path against.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "engine/image/cpu_image.h"
#include "engine/lighting/lights.h"
#include "engine/lighting/reference.h"
#include "engine/runtime/renderer.h"
#include "engine/runtime/sprite_source.h"

namespace relume::runtime {

// Values to light instead of the stored (encoded) texels: texel (c, r) of facing `facing` (an index into
// SpriteTexels::facings, trimmed coordinates). Which texels exist and which pass draws them still follow
// the stored texels. What relume-bench's accuracy table lights: the pre-renderer's unquantised layers.
using TexelSource = std::function<DecodedTexel(uint32_t facing, uint32_t c, uint32_t r)>;

// An object with its sprite's texels on the CPU (the GPU paths hold the same texels in their pages).
struct CpuObject {
  const SpriteTexels* sprite = nullptr;
  glm::dvec3 position{0.0};
  double rotation_deg = 0.0;
  std::optional<ClipBox> clip;
  uint32_t pose = 0;
  const TexelSource* texels = nullptr;  // reference frames only; null: the stored texels, decoded
};

// FrameDesc's CPU twin: the same view, lights and options, objects with their texels.
struct CpuFrameDesc {
  uint32_t width = 0, height = 0;
  FrameView view;
  const lighting::LightSet* lights = nullptr;
  lighting::Options options;  // the view angle comes from `view`
  bool specular = true;
  glm::vec3 background{0.0f};  // display-encoded, as FrameDesc::background
  std::span<const CpuObject> objects;
};

enum class Coverage : uint8_t { background, opaque, translucent };  // translucent: blended over what is behind

struct ReferenceFrame {
  uint32_t width = 0, height = 0;
  std::vector<glm::dvec3> display;  // 0..255 per channel, unrounded
  std::vector<Coverage> coverage;
};

// Throws ViewAngleMismatch as the renderer does for a sprite pre-rendered at another angle.
ReferenceFrame render_reference_frame(const CpuFrameDesc& frame);

// An 8-bit image against the reference, per coverage class (8-bit units).
struct FrameError {
  double max_opaque = 0.0, max_translucent = 0.0, max_background = 0.0;
  double max = 0.0;               // over every pixel
  double share_over_one = 0.0;    // of all pixels: some channel off by more than 1
  double share_over_half = 0.0;   // the same, more than 0.5
  uint64_t opaque_pixels = 0, translucent_pixels = 0;
  uint32_t worst_x = 0, worst_y = 0;
};
FrameError compare_to_reference(const CpuImage& image, const ReferenceFrame& reference);

}  // namespace relume::runtime
