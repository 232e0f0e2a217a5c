#include "prerender/camera.h"

#include <cmath>

#include "engine/view/dimetric.h"

namespace relume::prerender {

namespace {
glm::dmat3 facing_rotation(double facing_deg) {
  double f = facing_deg * (M_PI / 180.0);
  double s = std::sin(f), c = std::cos(f);
  return glm::dmat3(glm::dvec3(c, s, 0.0), glm::dvec3(-s, c, 0.0), glm::dvec3(0.0, 0.0, 1.0));
}
}  // namespace

glm::dvec3 model_to_world(const SpriteCamera& camera, const glm::dvec3& model) {
  return facing_rotation(camera.facing_deg) * model * camera.pixels_per_unit;
}

glm::dvec2 world_to_image(const SpriteCamera& camera, const glm::dvec3& world) {
  glm::dvec2 screen = view::project(camera.angle_deg, world);
  return {camera.origin_x + screen.x, camera.origin_y - screen.y};
}

glm::mat4 model_to_clip(const SpriteCamera& camera) {
  // model -> world (facing, scale) -> view (dimetric rows) -> image pixels -> clip.
  glm::dmat3 to_view =
      view::dimetric_rotation(camera.angle_deg) * facing_rotation(camera.facing_deg) * camera.pixels_per_unit;
  double w = camera.width, h = camera.height;
  double ox = camera.origin_x, oy = camera.origin_y;
  double range = camera.depth_near - camera.depth_far;
  glm::dmat4 clip(0.0);
  for (int col = 0; col < 3; ++col) {
    clip[col][0] = 2.0 / w * to_view[col][0];
    clip[col][1] = -2.0 / h * to_view[col][1];
    clip[col][2] = -to_view[col][2] / range;
  }
  clip[3][0] = 2.0 * ox / w - 1.0;
  clip[3][1] = 2.0 * oy / h - 1.0;
  clip[3][2] = camera.depth_near / range;
  clip[3][3] = 1.0;
  return glm::mat4(clip);
}

}  // namespace relume::prerender
