// Test-side decoding of written sprites: ours (sprite.json) and the paper's (sprite.yaml), into one
// per-pixel form so tests can compare them.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "engine/sprite/encoding.h"
#include "engine/sprite/sprite_meta.h"

namespace relume::test {

struct DecodedPixel {
  bool covered = false;  // diffuse alpha > 0
  float alpha = 0.0f;
  glm::dvec3 normal{0.0};              // decoded (unit length for octahedral; raw rgb*2-1 for rgb encodings)
  glm::dvec3 raw_normal{0.0};          // before any renormalisation
  std::optional<glm::dvec3> position;  // world px relative to the origin; nullopt = background
  glm::vec3 diffuse{0.0f};             // linear
};

struct DecodedView {
  uint32_t width = 0, height = 0;
  double facing_deg = 0.0;
  std::vector<DecodedPixel> pixels;
  const DecodedPixel& at(uint32_t x, uint32_t y) const { return pixels[size_t(y) * width + x]; }
};

struct DecodedSprite {
  double view_angle_deg = 30.0;
  double origin_x = 0.0, origin_y = 0.0;  // continuous image coordinates of the object origin
  glm::dvec3 box_min{0.0}, box_max{0.0};
  std::vector<DecodedView> views;
};

// Reads sprite.json and every view's diffuse, normal and offset layers (atlas rects cropped).
DecodedSprite read_relume_sprite(const std::filesystem::path& folder, sprite::SpriteMeta* meta_out = nullptr);
// Reads the paper's sprite.yaml the way its runtime decoded it (docs/SCENE_FORMAT.md).
DecodedSprite read_seed_sprite(const std::filesystem::path& folder);

}  // namespace relume::test
