// The GPU layer pass against geometry whose answer is known: a unit cube drawn by a hand-made model,
// so the camera, winding, culling and read-back are checked independently of the glTF loader.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/view/dimetric.h"
#include "gpu_fixture.h"
#include "prerender/camera.h"
#include "prerender/layers/layer_renderer.h"

namespace relume::test {
namespace {

using prerender::DrawBatch;
using prerender::MeshVertex;

// An axis-aligned cube of edge 1 around the origin, counter-clockwise faces seen from outside.
class CubeModel : public prerender::Model {
 public:
  explicit CubeModel(bool double_sided = false) {
    prerender::Material material;
    material.base_color_factor = {0.5f, 0.25f, 1.0f, 1.0f};
    material.roughness_factor = 0.25f;
    material.metallic_factor = 0.75f;
    material.double_sided = double_sided;
    materials_.push_back(material);
  }
  const std::vector<prerender::Material>& materials() const override { return materials_; }
  const std::vector<prerender::Texture>& textures() const override { return textures_; }
  const std::vector<prerender::AnimationInfo>& animations() const override { return animations_; }
  const std::vector<std::string>& warnings() const override { return warnings_; }
  prerender::PosedModel pose(std::optional<size_t>, double) const override {
    DrawBatch batch;
    for (int axis = 0; axis < 3; ++axis)
      for (float sign : {-1.0f, 1.0f}) {
        glm::vec3 n(0.0f), u(0.0f), v(0.0f);
        n[axis] = sign;
        u[(axis + 1) % 3] = 1.0f;
        v[(axis + 2) % 3] = 1.0f;
        if (sign < 0) std::swap(u, v);  // keep u x v = n so the face is counter-clockwise from outside
        uint32_t base = uint32_t(batch.vertices.size());
        for (glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
          MeshVertex vertex;
          vertex.position = 0.5f * (n + c.x * u + c.y * v);
          vertex.normal = n;
          batch.vertices.push_back(vertex);
        }
        for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) batch.indices.push_back(base + i);
      }
    prerender::PosedModel posed;
    posed.batches.push_back(std::move(batch));
    posed.bounds_min = glm::vec3(-0.5f);
    posed.bounds_max = glm::vec3(0.5f);
    return posed;
  }

 private:
  std::vector<prerender::Material> materials_;
  std::vector<prerender::Texture> textures_;
  std::vector<prerender::AnimationInfo> animations_;
  std::vector<std::string> warnings_;
};

using LayerRendererTest = GpuTest;

TEST_F(LayerRendererTest, CubeLayersAgreeWithTheCamera) {
  CubeModel cube;
  for (double angle : {30.0, 90.0})
    for (double facing : {0.0, 30.0}) {
      SCOPED_TRACE("angle " + std::to_string(angle) + " facing " + std::to_string(facing));
      prerender::SpriteCamera camera{.angle_deg = angle,
                                     .facing_deg = facing,
                                     .pixels_per_unit = 40,
                                     .width = 96,
                                     .height = 96,
                                     .origin_x = 48.5,
                                     .origin_y = 48.5};
      prerender::LayerRenderer renderer(device(), cube, {.width = 96, .height = 96});
      prerender::ViewLayers layers = renderer.render(cube.pose({}, 0), camera);
      ASSERT_EQ(layers.position.width, 96u);

      int covered = 0;
      double worst_reprojection = 0.0;
      for (uint32_t y = 0; y < 96; ++y)
        for (uint32_t x = 0; x < 96; ++x) {
          glm::vec4 p = layers.position.at(x, y), n = layers.normal.at(x, y), a = layers.albedo.at(x, y);
          if (p.w == 0.0f) {
            EXPECT_EQ(a.w, 0.0f);
            EXPECT_EQ(n.w, 0.0f);
            continue;
          }
          ++covered;
          // The stored point projects back onto the centre of its own pixel.
          glm::dvec2 image = prerender::world_to_image(camera, glm::dvec3(p));
          worst_reprojection =
              std::max({worst_reprojection, std::abs(image.x - (x + 0.5)), std::abs(image.y - (y + 0.5))});
          EXPECT_NEAR(glm::length(glm::vec3(n)), 1.0f, 1e-5f);
          // Back faces are culled: every visible normal faces the camera.
          EXPECT_GT(view::toward_camera(angle, glm::dvec3(n)), -1e-6);
          // The point lies on the surface of the (rotated, scaled) cube.
          glm::dvec3 model = glm::dvec3(p) / 40.0;
          double f = -facing * M_PI / 180.0;
          glm::dvec3 unrotated(model.x * std::cos(f) - model.y * std::sin(f),
                               model.x * std::sin(f) + model.y * std::cos(f), model.z);
          double extent = std::max({std::abs(unrotated.x), std::abs(unrotated.y), std::abs(unrotated.z)});
          EXPECT_NEAR(extent, 0.5, 1e-4);
          EXPECT_NEAR(a.x, 0.5f, 1e-6f);
          EXPECT_EQ(a.w, 1.0f);
          EXPECT_NEAR(layers.material.at(x, y).x, 0.75f, 1e-6f);  // gloss = 1 - roughness
          EXPECT_NEAR(layers.material.at(x, y).y, 0.75f, 1e-6f);  // metallic
        }
      EXPECT_GT(covered, 1000);
      EXPECT_LT(worst_reprojection, 1e-3);
    }
}

TEST_F(LayerRendererTest, SupersampledTargetsKeepTheSameCamera) {
  CubeModel cube;
  prerender::SpriteCamera camera{
      .angle_deg = 30, .pixels_per_unit = 40, .width = 64, .height = 64, .origin_x = 32, .origin_y = 32};
  prerender::LayerRenderer renderer(device(), cube, {.width = 64, .height = 64, .supersample = 4});
  prerender::ViewLayers layers = renderer.render(cube.pose({}, 0), camera);
  ASSERT_EQ(layers.position.width, 256u);
  // Sample (i, j) of the 4x supersampled image sits at image coordinate ((i + 0.5) / 4, (j + 0.5) / 4).
  for (uint32_t y = 0; y < 256; y += 7)
    for (uint32_t x = 0; x < 256; x += 7) {
      glm::vec4 p = layers.position.at(x, y);
      if (p.w == 0.0f) continue;
      glm::dvec2 image = prerender::world_to_image(camera, glm::dvec3(p));
      EXPECT_NEAR(image.x, (x + 0.5) / 4.0, 1e-3);
      EXPECT_NEAR(image.y, (y + 0.5) / 4.0, 1e-3);
    }
}

}  // namespace
}  // namespace relume::test
