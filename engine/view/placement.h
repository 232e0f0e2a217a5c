// Where a sprite's image lands on the screen: the one placement rule the renderer, its CPU reference
// and the GL2 path share (docs/CONVENTIONS.md, "Placement").
#pragma once

#include <cmath>
#include <optional>
#include <string_view>

#include <glm/vec2.hpp>

namespace relume::view {

enum class Placement {
  // The image's top-left corner is moved to the nearest whole pixel (at most half a pixel from the
  // projection). A sprite's texel-to-pixel pattern then never changes as it or the camera moves by a
  // fraction of a pixel: no shimmer at zoom != 1. The default.
  pixel,
  // The image's origin sits exactly at the projected point; each pixel shows the texel under its centre
  // (nearest sampling of the exact image coordinate). What the model's geometry says, to the pixel.
  exact,
};

inline constexpr std::string_view placement_name(Placement p) { return p == Placement::exact ? "exact" : "pixel"; }

inline std::optional<Placement> parse_placement(std::string_view name) {
  if (name == "pixel") return Placement::pixel;
  if (name == "exact") return Placement::exact;
  return std::nullopt;
}

// Every image lands this many texels up and left of where its placement puts it. At a zoom of few
// digits (1.5, 0.75, 2) and whole-pixel positions, pixel centres fall exactly on texel edges, where
// float32 interpolation on the GPU takes either texel; shifted by 1/128 texel (invisible; 16 float
// steps at texel coordinate 4096) those centres are unambiguously inside one texel, the one
// floor(image coordinate + 1/128) names, on every path alike.
inline constexpr double kTexelTieShift = 1.0 / 128.0;

// Screen position of the sprite's origin (image point `origin`, texel units) for an object whose
// origin projects to `projected` (screen px), at `zoom` screen px per texel.
inline glm::dvec2 placed_origin(Placement placement, glm::dvec2 projected, double zoom, glm::dvec2 origin) {
  const glm::dvec2 tie_shift(kTexelTieShift * zoom);
  if (placement == Placement::exact) return projected - tie_shift;
  const glm::dvec2 corner = projected - zoom * origin;
  return glm::dvec2(std::round(corner.x), std::round(corner.y)) + zoom * origin - tie_shift;
}

}  // namespace relume::view
