// The pre-renderer's orthographic camera for one facing of a sprite: model space -> image pixels,
// built on the shared dimetric view so that the runtime projection lines up with the stored positions.
#pragma once

#include <cstdint>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace relume::prerender {

struct SpriteCamera {
  double angle_deg = 30.0;       // view angle, 0 (side) .. 90 (top-down)
  double facing_deg = 0.0;       // rotation of the model about Z
  double pixels_per_unit = 1.0;  // model units -> world pixels
  uint32_t width = 128;
  uint32_t height = 96;
  // Where the model origin projects, in continuous image coordinates (x right, y down; pixel (c, r)
  // covers [c, c+1) x [r, r+1)). The paper's sprites use the image centre (width/2, height/2): a
  // pixel corner for even sizes, which the seed sprites' decoded offsets confirm to 0.05 px.
  double origin_x = 64.0;
  double origin_y = 48.0;
  // Range of "toward the camera" distances in world pixels mapped to depth 1 (far) .. 0 (near).
  double depth_far = -1024.0;
  double depth_near = 1024.0;
};

// Model point -> world pixels relative to the object origin (facing rotation, then scale).
glm::dvec3 model_to_world(const SpriteCamera& camera, const glm::dvec3& model);

// Continuous image coordinates (x right, y down; pixel (c, r) covers [c, c+1) x [r, r+1)).
glm::dvec2 world_to_image(const SpriteCamera& camera, const glm::dvec3& world);

// The same mapping as a Vulkan clip-space matrix (y down, depth 0 = near) for the layer shaders.
glm::mat4 model_to_clip(const SpriteCamera& camera);

}  // namespace relume::prerender
