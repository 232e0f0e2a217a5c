#include <limits>

#include <glm/common.hpp>

#include "prerender/layers/layer_images.h"

namespace relume::prerender {

using sprite::Box;
using sprite::kBoxPadding;

void TightBox::add(const ViewLayers& view) {
  for (const glm::vec4& p : view.position.texels) {
    if (!(p.w > 0.0f)) continue;
    lo_ = glm::min(lo_, glm::dvec3(p));
    hi_ = glm::max(hi_, glm::dvec3(p));
    any_ = true;
  }
}

Box TightBox::box() const {
  if (!any_) return {glm::dvec3(-kBoxPadding), glm::dvec3(kBoxPadding)};
  return {lo_ - kBoxPadding, hi_ + kBoxPadding};
}

Box compute_tight_box(std::span<const ViewLayers> views) {
  TightBox box;
  for (const ViewLayers& view : views) box.add(view);
  return box.box();
}

}  // namespace relume::prerender
