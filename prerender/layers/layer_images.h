// What the GPU layer passes produce for one view (facing x animation frame), before encoding.
#pragma once

#include <limits>
#include <span>

#include <glm/vec3.hpp>

#include "engine/image/float_image.h"
#include "engine/sprite/encoding.h"

namespace relume::prerender {

// One view's layers. A pixel (or sample) is covered when position.w > 0; uncovered texels are all 0.
struct ViewLayers {
  FloatImage albedo;    // linear RGB, straight alpha (alpha = material alpha x coverage)
  FloatImage normal;    // xyz unit world-space normal (Z up), w = 1 where covered
  FloatImage position;  // xyz world pixels relative to the sprite origin, w = 1 where covered
  FloatImage material;  // x = gloss (1 - roughness), y = metallic, z = 0, w = 1 where covered
};

// Tight axis-aligned box of every covered position (position.w > 0) of every view of one sprite,
// grown by sprite::kBoxPadding on each side so that max > min on every axis (a flat model has zero
// thickness) and covered points lie strictly inside. No covered position at all: [-0.5, 0.5]^3.
sprite::Box compute_tight_box(std::span<const ViewLayers> views);

// The same box, one view at a time (a job too large to hold every view).
class TightBox {
 public:
  void add(const ViewLayers& view);
  sprite::Box box() const;

 private:
  glm::dvec3 lo_{std::numeric_limits<double>::infinity()}, hi_{-std::numeric_limits<double>::infinity()};
  bool any_ = false;
};

}  // namespace relume::prerender
