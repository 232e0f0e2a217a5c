// The dimetric view of docs/CONVENTIONS.md, the one transform the pre-renderer's camera and the
// runtime's projection share so that sprites line up pixel for pixel with the 3D positions they store.
// World: X, Y on the ground, Z up, one unit = one screen pixel at zoom 1. Angle a: 0 = side view,
// 30 = classic RTS, 90 = top-down.
#pragma once

#include <cmath>
#include <optional>

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace relume::view {

// Rows: screen x (right), screen y (up), toward the camera. Rotate 45 degrees about Z, then tilt by
// (90 - a) about X:  sx = (x + y)/sqrt(2),  sy = (y - x)/sqrt(2) * sin(a) + z * cos(a).
inline glm::dmat3 dimetric_rotation(double angle_deg) {
  double a = angle_deg * (M_PI / 180.0);
  double r = 1.0 / std::sqrt(2.0);
  double s = std::sin(a), c = std::cos(a);
  // glm is column-major: each glm::dvec3 below is one column.
  return glm::dmat3(glm::dvec3(r, -s * r, c * r),  // column x
                    glm::dvec3(r, s * r, -c * r),  // column y
                    glm::dvec3(0.0, c, s));        // column z
}

// Screen position (y up) of a world point, in pixels at zoom 1, relative to the projected origin.
inline glm::dvec2 project(double angle_deg, const glm::dvec3& world) {
  glm::dvec3 v = dimetric_rotation(angle_deg) * world;
  return {v.x, v.y};
}

// The inverse of project() at a given height: the world point (relative to the projected origin) at
// height z that projects to `screen` (y up). None in a side view (angle 0): the ground is edge-on there.
inline std::optional<glm::dvec3> unproject(double angle_deg, const glm::dvec2& screen, double z) {
  const double a = angle_deg * (M_PI / 180.0);
  const double s = std::sin(a), c = std::cos(a);
  if (s < 1e-6) return std::nullopt;
  // project: screen.x = (x + y)/sqrt(2), screen.y = (y - x) sin(a)/sqrt(2) + z cos(a).
  const double sum = std::sqrt(2.0) * screen.x, diff = std::sqrt(2.0) * (screen.y - z * c) / s;
  return glm::dvec3((sum - diff) / 2, (sum + diff) / 2, z);
}

// Distance toward the camera (larger = nearer); what depth testing compares.
inline double toward_camera(double angle_deg, const glm::dvec3& world) {
  return (dimetric_rotation(angle_deg) * world).z;
}

}  // namespace relume::view
