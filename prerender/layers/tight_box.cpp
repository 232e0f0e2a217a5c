#include <limits>

#include <glm/common.hpp>

#include "prerender/layers/layer_images.h"

namespace relume::prerender {

using sprite::Box;
using sprite::kBoxPadding;

Box compute_tight_box(std::span<const ViewLayers> views) {
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  bool any = false;
  for (const ViewLayers& view : views) {
    for (const glm::vec4& p : view.position.texels) {
      if (!(p.w > 0.0f)) continue;
      lo = glm::min(lo, glm::dvec3(p));
      hi = glm::max(hi, glm::dvec3(p));
      any = true;
    }
  }
  if (!any) return {glm::dvec3(-kBoxPadding), glm::dvec3(kBoxPadding)};
  return {lo - kBoxPadding, hi + kBoxPadding};
}

}  // namespace relume::prerender
