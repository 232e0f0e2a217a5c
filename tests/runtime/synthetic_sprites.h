// Sprites made in code with exactly known geometry, for tests that need the answer analytically.
#pragma once

#include <glm/vec3.hpp>

#include "engine/runtime/sprite_source.h"

namespace relume::test {

struct DomeDesc {
  double radius = 40.0;  // world px; a sphere centred on the object origin, seen from the camera
  double view_angle_deg = 30.0;
  glm::dvec3 albedo_code{0.8, 0.6, 0.4};  // stored sRGB codes / 255
  double gloss = 0.0, metallic = 0.0;
  double edge_alpha = 1.0;  // alpha of texels whose centre lies within 1 px of the silhouette
};

// One facing (0 degrees), image (2r+4)^2 with the origin at its centre (a pixel corner).
runtime::SpriteTexels make_dome(const DomeDesc& desc);

// A vertical wall through the origin, `length` px long along `axis_deg` (angle of its direction in the
// ground plane), `height` px tall: a plane whose depth changes across the image, for crossing tests.
runtime::SpriteTexels make_wall(double length, double height, double axis_deg, const glm::dvec3& albedo_code,
                                double view_angle_deg = 30.0);

}  // namespace relume::test
