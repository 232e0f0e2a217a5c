// The pre-renderer against the geometry itself (issue 11): for every pixel of real models (the shared
// glTF models, skinned and morphed poses included), the pixel centre's ray is cast on the CPU, in double,
// against the posed triangles, and the nearest hit's point and interpolated normal are compared with
// what the written layers decode to. Away from coverage edges the error must stay within each
// encoding's stated bound (sprite.json's layers.*.max_error; rgb16-box and the default depth16) plus
// what the GPU's rasterizer adds;
// coverage edges (a depth jump or the silhouette within the pixel) are reported apart.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "engine/view/dimetric.h"
#include "gpu_fixture.h"
#include "prerender/camera.h"
#include "prerender/model/model.h"
#include "prerender/prerender.h"
#include "sprite_reader.h"

namespace relume::test {
namespace {

namespace fs = std::filesystem;

const fs::path kModels = RELUME_SHARED_DIR "/models";

// What the GPU adds to an encoding's bound. Vertex positions are snapped to the rasterizer's subpixel
// grid (1/256 px on llvmpipe), so the GPU samples the surface up to about that far from the pixel
// centre: the allowance per pixel is how much the ray-cast point and normal change within kSnapPx of
// the centre (large across a crease of a flat-shaded model, tiny on a smooth surface), plus float32
// interpolation.
constexpr double kSnapPx = 1.0 / 128.0;
constexpr double kSmoothPositionPx = 0.05, kSmoothNormalDeg = 0.5;
constexpr double kFloatPositionPx = 1e-3;
constexpr double kFloatNormalDeg = 1e-3;

struct Triangle {
  glm::dvec2 image[3];
  double t[3];  // toward the camera
  glm::dvec3 world[3], normal[3];
  bool double_sided = false, front = true;
};

struct Hit {
  double t = 0.0;
  glm::dvec3 position{0.0}, normal{0.0};
};

// The posed model as the layer renderer sees it for one view: world px relative to the origin.
std::vector<Triangle> view_triangles(const prerender::Model& model, const prerender::PosedModel& posed,
                                     const prerender::SpriteCamera& camera) {
  const glm::dvec3 toward_camera = glm::dvec3(glm::transpose(view::dimetric_rotation(camera.angle_deg))[2]);
  std::vector<Triangle> out;
  for (const prerender::DrawBatch& batch : posed.batches) {
    const prerender::Material& material = model.materials()[batch.material];
    for (size_t i = 0; i + 2 < batch.indices.size(); i += 3) {
      Triangle tri;
      tri.double_sided = material.double_sided;
      for (int k = 0; k < 3; ++k) {
        const prerender::MeshVertex& v = batch.vertices[batch.indices[i + size_t(k)]];
        tri.world[k] = prerender::model_to_world(camera, glm::dvec3(v.position));
        tri.image[k] = prerender::world_to_image(camera, tri.world[k]);
        tri.t[k] = view::toward_camera(camera.angle_deg, tri.world[k]);
        tri.normal[k] = prerender::model_to_world(camera, glm::dvec3(v.normal)) - prerender::model_to_world(camera, {});
      }
      // Counter-clockwise in model space is the front; the camera sees the front when the face normal
      // points toward it.
      tri.front = glm::dot(glm::cross(tri.world[1] - tri.world[0], tri.world[2] - tri.world[0]), toward_camera) > 0.0;
      if (!tri.front && !tri.double_sided) continue;  // culled, as the single-sided pipeline culls it
      out.push_back(tri);
    }
  }
  return out;
}

// The nearest surface under image point p (continuous image coordinates), if any.
std::optional<Hit> cast(const std::vector<Triangle>& triangles, const std::vector<uint32_t>& candidates,
                        glm::dvec2 p) {
  std::optional<Hit> best;
  for (uint32_t index : candidates) {
    const Triangle& tri = triangles[index];
    const glm::dvec2 a = tri.image[0], b = tri.image[1], c = tri.image[2];
    const double area = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    if (std::abs(area) < 1e-12) continue;  // edge-on: covers no pixel centre
    const double w1 = ((p.x - a.x) * (c.y - a.y) - (c.x - a.x) * (p.y - a.y)) / area;
    const double w2 = ((b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y)) / area;
    const double w0 = 1.0 - w1 - w2;
    if (w0 < 0.0 || w1 < 0.0 || w2 < 0.0) continue;
    const double t = w0 * tri.t[0] + w1 * tri.t[1] + w2 * tri.t[2];
    if (best && t <= best->t) continue;
    Hit h;
    h.t = t;
    h.position = w0 * tri.world[0] + w1 * tri.world[1] + w2 * tri.world[2];
    h.normal = glm::normalize(w0 * tri.normal[0] + w1 * tri.normal[1] + w2 * tri.normal[2]);
    if (tri.double_sided && !tri.front) h.normal = -h.normal;
    best = h;
  }
  return best;
}

struct Stats {
  size_t interior = 0, edge = 0, coverage_mismatch = 0;
  double position_px = 0.0, normal_deg = 0.0;            // interior maxima, less the snap allowance
  double snap_position_px = 0.0, snap_normal_deg = 0.0;  // the largest snap allowances
  double raw_position_px = 0.0, raw_normal_deg = 0.0;    // interior maxima as measured
  double edge_position_px = 0.0, edge_normal_deg = 0.0;  // edge maxima
};

double angle_deg(const glm::dvec3& a, const glm::dvec3& b) {
  return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)) * 180.0 / M_PI;
}

struct Case {
  std::string name;
  fs::path model;
  std::vector<std::string> animations;  // rendered besides the rest pose
  std::vector<double> rotations;
  sprite::OffsetEncoding offsets = sprite::OffsetEncoding::rgb16_box;
  double angle_deg = 30.0;
};

class GeometryTest : public GpuTest, public ::testing::WithParamInterface<Case> {};

TEST_P(GeometryTest, LayersMatchTheRayCastWithinTheEncodingBound) {
  const Case& c = GetParam();
  const fs::path out = fs::temp_directory_path() / ("relume-geometry-" + std::to_string(::getpid())) / c.name;
  fs::remove_all(out);
  fs::create_directories(out.parent_path());
  prerender::PrerenderOptions options;
  options.model = c.model;
  options.out = out;
  options.fit = true;
  options.width = options.height = 128;
  options.rotations = c.rotations;
  options.animations = c.animations;
  options.fps = 2.0;  // a few frames of each animation
  options.normal_encoding = sprite::NormalEncoding::octahedral16;
  options.offset_encoding = c.offsets;
  options.angle_deg = c.angle_deg;
  prerender::prerender_sprite(device(), options);
  sprite::SpriteMeta meta;
  const DecodedSprite sprite = read_relume_sprite(out, &meta);
  const double position_bound = meta.layers.at("offset").max_error + kFloatPositionPx;
  const double normal_bound = meta.layers.at("normal").max_error + kFloatNormalDeg;

  const std::unique_ptr<prerender::Model> model = prerender::load_gltf(c.model);
  for (const prerender::Material& m : model->materials())
    ASSERT_EQ(m.alpha_mode, prerender::AlphaMode::opaque) << c.name << ": the ray cast knows no texture alpha";
  Stats s;
  for (size_t v = 0; v < meta.views.size(); ++v) {
    const sprite::View& view = meta.views[v];
    std::optional<size_t> animation;
    for (size_t a = 0; a < model->animations().size(); ++a)
      if (view.animation && model->animations()[a].name == *view.animation) animation = a;
    ASSERT_EQ(animation.has_value(), view.animation.has_value()) << c.name << ": view " << v;
    const prerender::PosedModel posed = model->pose(animation, view.time_s);
    prerender::SpriteCamera camera;
    camera.angle_deg = meta.view_angle_deg;
    camera.facing_deg = view.facing_deg;
    camera.pixels_per_unit = meta.pixels_per_unit;
    camera.width = meta.width, camera.height = meta.height;
    camera.origin_x = meta.origin[0], camera.origin_y = meta.origin[1];
    const std::vector<Triangle> triangles = view_triangles(*model, posed, camera);
    // Bin triangles by the 4 x 4 px cells their image bounds touch (with a pixel of slack).
    constexpr uint32_t kCell = 4;
    const uint32_t cols = (meta.width + kCell - 1) / kCell, rows = (meta.height + kCell - 1) / kCell;
    std::vector<std::vector<uint32_t>> cells(size_t(cols) * rows);
    for (uint32_t i = 0; i < triangles.size(); ++i) {
      const Triangle& t = triangles[i];
      const double x0 = std::min({t.image[0].x, t.image[1].x, t.image[2].x}) - 1.0;
      const double x1 = std::max({t.image[0].x, t.image[1].x, t.image[2].x}) + 1.0;
      const double y0 = std::min({t.image[0].y, t.image[1].y, t.image[2].y}) - 1.0;
      const double y1 = std::max({t.image[0].y, t.image[1].y, t.image[2].y}) + 1.0;
      if (x1 < 0.0 || y1 < 0.0 || x0 >= meta.width || y0 >= meta.height) continue;
      const uint32_t cx0 = uint32_t(std::max(0.0, x0)) / kCell, cy0 = uint32_t(std::max(0.0, y0)) / kCell;
      const uint32_t cx1 = std::min(cols - 1, uint32_t(std::min(x1, double(meta.width - 1))) / kCell);
      const uint32_t cy1 = std::min(rows - 1, uint32_t(std::min(y1, double(meta.height - 1))) / kCell);
      for (uint32_t cy = cy0; cy <= cy1; ++cy)
        for (uint32_t cx = cx0; cx <= cx1; ++cx) cells[size_t(cy) * cols + cx].push_back(i);
    }
    const DecodedView& decoded = sprite.views[v];
    for (uint32_t y = 0; y < meta.height; ++y)
      for (uint32_t x = 0; x < meta.width; ++x) {
        const std::vector<uint32_t>& near = cells[size_t(y / kCell) * cols + x / kCell];
        const glm::dvec2 centre{x + 0.5, y + 0.5};
        const std::optional<Hit> hit = cast(triangles, near, centre);
        // An edge pixel: the silhouette or a depth jump of more than 2 px within it (its corners).
        bool edge = false;
        for (const glm::dvec2 d : {glm::dvec2(-0.5, -0.5), glm::dvec2(0.5, -0.5), glm::dvec2(-0.5, 0.5), glm::dvec2(0.5, 0.5)}) {
          const std::optional<Hit> corner = cast(triangles, near, centre + 0.999 * d);
          edge |= corner.has_value() != hit.has_value() || (hit && std::abs(corner->t - hit->t) > 2.0);
        }
        const DecodedPixel& p = decoded.at(x, y);
        if (!hit) {
          if (!edge && p.position) ++s.coverage_mismatch;  // covered where no surface is
          continue;
        }
        if (!p.position) {
          if (!edge) ++s.coverage_mismatch;
          continue;
        }
        glm::dvec3 d = glm::abs(*p.position - hit->position);
        const double position_error = std::max({d.x, d.y, d.z});
        const double normal_error = angle_deg(p.normal, hit->normal);
        // The snap allowance, and a silhouette within it makes the pixel an edge.
        double snap_position = 0.0, snap_normal = 0.0;
        for (const glm::dvec2 o : {glm::dvec2(kSnapPx, 0.0), glm::dvec2(-kSnapPx, 0.0), glm::dvec2(0.0, kSnapPx),
                                   glm::dvec2(0.0, -kSnapPx)}) {
          const std::optional<Hit> moved = cast(triangles, near, centre + o);
          if (!moved) {
            edge = true;
            continue;
          }
          const glm::dvec3 dm = glm::abs(moved->position - hit->position);
          snap_position = std::max({snap_position, dm.x, dm.y, dm.z});
          snap_normal = std::max(snap_normal, angle_deg(moved->normal, hit->normal));
        }
        // A smooth surface changes little within kSnapPx (at most kSmoothPositionPx even at 80 degrees to the
        // view, kSmoothNormalDeg on the tightest curve of these models): more is a crease of a flat-shaded
        // model or a step between surfaces, and the pixel an edge.
        edge |= snap_position > kSmoothPositionPx || snap_normal > kSmoothNormalDeg;
        if (edge) {
          ++s.edge;
          s.edge_position_px = std::max(s.edge_position_px, position_error);
          s.edge_normal_deg = std::max(s.edge_normal_deg, normal_error);
          continue;
        }
        ++s.interior;
        // What is left once the snap allowance is taken off: the encoding's and float32's share.
        s.position_px = std::max(s.position_px, position_error - snap_position);
        s.normal_deg = std::max(s.normal_deg, normal_error - snap_normal);
        s.raw_position_px = std::max(s.raw_position_px, position_error);
        s.raw_normal_deg = std::max(s.raw_normal_deg, normal_error);
        s.snap_position_px = std::max(s.snap_position_px, snap_position);
        s.snap_normal_deg = std::max(s.snap_normal_deg, snap_normal);
        EXPECT_LE(position_error, position_bound + snap_position)
            << c.name << " view " << v << " pixel (" << x << ", " << y << ")";
        EXPECT_LE(normal_error, normal_bound + snap_normal) << c.name << " view " << v << " pixel (" << x << ", " << y << ")";
      }
  }
  std::printf("%-18s %zu views: interior %zu px: position %.5f px, normal %.5f deg; beyond the snap allowance "
              "(at most %.4f px / %.3f deg) %.5f px (bound %.5f), %.5f deg (bound %.5f); edges %zu px: position %.3f px, "
              "normal %.2f deg; coverage mismatches %zu\n",
              c.name.c_str(), meta.views.size(), s.interior, s.raw_position_px, s.raw_normal_deg, s.snap_position_px,
              s.snap_normal_deg, s.position_px, position_bound, s.normal_deg, normal_bound, s.edge, s.edge_position_px,
              s.edge_normal_deg, s.coverage_mismatch);
  EXPECT_GT(s.interior, 2000u) << c.name << ": the model must cover much of its views";
  EXPECT_EQ(s.coverage_mismatch, 0u) << c.name << ": covered where no surface is, or the reverse, away from edges";
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(
    Shared, GeometryTest,
    ::testing::Values(Case{"Box", kModels / "Box/glTF-Binary/Box.glb", {}, {0.0, 30.0, 135.0}},
                      Case{"Duck", kModels / "Duck/glTF-Binary/Duck.glb", {}, {0.0, 100.0, 225.0}},
                      Case{"CesiumMan_skinned", kModels / "CesiumMan/glTF-Binary/CesiumMan.glb", {"all"}, {0.0, 90.0}},
                      Case{"MorphCube", kModels / "AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb", {"all"},
                           {0.0, 45.0}},
                      Case{"Fox_skinned", kModels / "Fox.glb", {"Walk"}, {0.0, 200.0}},
                      Case{"Duck_depth16", kModels / "Duck/glTF-Binary/Duck.glb", {}, {45.0, 300.0},
                           sprite::OffsetEncoding::depth16},
                      Case{"CesiumMan_skinned_depth16", kModels / "CesiumMan/glTF-Binary/CesiumMan.glb", {"all"}, {180.0},
                           sprite::OffsetEncoding::depth16},
                      // The extreme view angles: side (0) and top-down (90).
                      Case{"Duck_side_view", kModels / "Duck/glTF-Binary/Duck.glb", {}, {0.0, 135.0},
                           sprite::OffsetEncoding::depth16, 0.0},
                      Case{"BoxTextured_top_down", kModels / "BoxTextured/glTF-Binary/BoxTextured.glb", {}, {0.0, 30.0},
                           sprite::OffsetEncoding::rgb16_box, 90.0}),
    [](const ::testing::TestParamInfo<Case>& param) { return param.param.name; });

}  // namespace
}  // namespace relume::test
