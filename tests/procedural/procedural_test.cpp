// The demo's procedural models (prerender/procedural/demo_models.h): every one loads through the
// project's loader without warnings, has the documented size, triangle count, outward unit normals and
// exact POSITION bounds; the bytes never change; and pre-rendered they match the paper's flat tile,
// fit their sprites and (the glossy sphere) carry a gloss layer.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <unistd.h>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "engine/image/cpu_image.h"
#include "engine/sprite/sprite_meta.h"
#include "gpu_fixture.h"
#include "prerender/model/model.h"
#include "prerender/prerender.h"
#include "prerender/procedural/demo_models.h"

// How gtest names a parameter in its output: the model, not the struct's bytes (found by ADL).
namespace relume::prerender {
void PrintTo(const DemoModel& model, std::ostream* os) { *os << model.name; }
}  // namespace relume::prerender

namespace relume::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using prerender::DemoModel;
using prerender::UpAxis;

const fs::path kSeed = RELUME_SHARED_DIR "/seed-assets";

struct TempDir {
  fs::path path;
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "relume-procedural-XXXXXX").string();
    path = ::mkdtemp(pattern.data());
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

DemoModel find_model(const std::string& name) {
  for (const DemoModel& m : prerender::demo_model_list())
    if (m.name == name) return m;
  ADD_FAILURE() << "no demo model " << name;
  return {};
}

bool is_tile(const DemoModel& m) { return m.name.starts_with("tile-"); }

// What each model is made of, independently of how the generator counts.
size_t expected_triangles(const std::string& name) {
  static const std::map<std::string, size_t> kTriangles = {
      {"tile-flat", 12},  // 6 quads
      {"tile-slope-ne", 8},
      {"tile-slope-se", 8},
      {"tile-slope-sw", 8},
      {"tile-slope-nw", 8},              // 3 quads, 2 ends
      {"pillar", 24 * 2 + 2 * 24},       // side quads, two fans
      {"sphere", 32 * 2 + 32 * 14 * 2},  // two pole fans, 14 bands of quads
      {"crate", 6 * 9 * 2},              // 3 x 3 quads a face
      {"ring", 32 * 16 * 2},
  };
  auto it = kTriangles.find(name);
  return it == kTriangles.end() ? 0 : it->second;
}

size_t base64_decoded_size(const std::string& text) {
  size_t padding = text.ends_with("==") ? 2 : text.ends_with("=") ? 1 : 0;
  return text.size() / 4 * 3 - padding;
}

TEST(DemoModelList, HasTilesAndPropsWithTheirRenderSettings) {
  std::vector<DemoModel> list = prerender::demo_model_list();
  std::set<std::string> names;
  size_t tiles = 0, slopes = 0, props = 0;
  for (const DemoModel& m : list) {
    SCOPED_TRACE(m.name);
    EXPECT_TRUE(names.insert(m.name).second) << "names are unique";
    EXPECT_EQ(m.file_name, m.name + ".gltf");
    EXPECT_EQ(m.pixels_per_unit, 45.44);
    EXPECT_GT(expected_triangles(m.name), 0u) << "a model this test does not know";
    if (is_tile(m)) {
      ++tiles;
      slopes += m.name.starts_with("tile-slope");
      EXPECT_EQ(m.up_axis, UpAxis::z);
      EXPECT_EQ(m.width, 128u);
      EXPECT_EQ(m.height, 96u);
      EXPECT_EQ(m.facings, 1u);
    } else {
      ++props;
      EXPECT_EQ(m.facings, 8u);
      EXPECT_EQ(m.width % 2, 0u) << "even, so the origin is a pixel corner";
      EXPECT_EQ(m.height % 2, 0u);
      EXPECT_GE(m.width, 16u);
      EXPECT_LE(m.width, 256u);
      EXPECT_LE(m.height, 256u);
    }
  }
  EXPECT_TRUE(names.count("tile-flat"));
  EXPECT_GE(slopes, 2u);
  EXPECT_GE(tiles, 3u);
  EXPECT_GE(props, 3u);
  EXPECT_TRUE(list.front().name == "tile-flat");
  EXPECT_THROW(prerender::demo_model_gltf({.name = "no-such-model"}), std::invalid_argument);
}

TEST(DemoModelFiles, BytesAreIdenticalAcrossCalls) {
  TempDir a, b;
  std::vector<fs::path> first = prerender::write_demo_models(a.path / "models");  // the folder is created
  std::vector<fs::path> second = prerender::write_demo_models(b.path / "models");
  std::vector<DemoModel> list = prerender::demo_model_list();
  ASSERT_EQ(first.size(), list.size());
  ASSERT_EQ(second.size(), list.size());
  for (size_t i = 0; i < list.size(); ++i) {
    EXPECT_EQ(first[i], a.path / "models" / list[i].file_name);
    std::string bytes = read_bytes(first[i]);
    EXPECT_FALSE(bytes.empty());
    EXPECT_EQ(bytes, read_bytes(second[i])) << list[i].name;
    EXPECT_EQ(bytes, prerender::demo_model_gltf(list[i])) << list[i].name;
  }
}

// --- Every model, through the loader ----------------------------------------------------------------

class EveryDemoModel : public ::testing::TestWithParam<DemoModel> {};

// Self-contained, well-formed glTF: one data-URI buffer of the stated length, POSITION bounds on every
// primitive that equal the loaded vertices' bounds, 16/32-bit indices.
TEST_P(EveryDemoModel, IsSelfContainedGltfWithExactPositionBounds) {
  const DemoModel& model = GetParam();
  json gltf = json::parse(prerender::demo_model_gltf(model));
  EXPECT_EQ(gltf["asset"]["version"], "2.0");
  ASSERT_EQ(gltf["buffers"].size(), 1u);
  std::string uri = gltf["buffers"][0]["uri"];
  const std::string prefix = "data:application/octet-stream;base64,";
  ASSERT_TRUE(uri.starts_with(prefix));
  EXPECT_EQ(base64_decoded_size(uri.substr(prefix.size())), gltf["buffers"][0]["byteLength"].get<size_t>());

  glm::vec3 lo(1e30f), hi(-1e30f);  // model space (Z up), from the accessors' min/max
  for (const json& primitive : gltf["meshes"][0]["primitives"]) {
    EXPECT_EQ(primitive.value("mode", 4), 4);
    const json& indices = gltf["accessors"][primitive["indices"].get<size_t>()];
    EXPECT_TRUE(indices["componentType"] == 5123 || indices["componentType"] == 5125);
    const json& position = gltf["accessors"][primitive["attributes"]["POSITION"].get<size_t>()];
    ASSERT_TRUE(position.contains("min") && position.contains("max")) << "glTF requires POSITION bounds";
    glm::vec3 fmin(position["min"][0].get<float>(), position["min"][1].get<float>(), position["min"][2].get<float>());
    glm::vec3 fmax(position["max"][0].get<float>(), position["max"][1].get<float>(), position["max"][2].get<float>());
    if (model.up_axis == UpAxis::y) {  // the loader maps a Y-up file's (X, Y, Z) to (X, -Z, Y)
      glm::vec3 a(fmin.x, -fmax.z, fmin.y), b(fmax.x, -fmin.z, fmax.y);
      fmin = a;
      fmax = b;
    }
    lo = glm::min(lo, fmin);
    hi = glm::max(hi, fmax);
  }
  TempDir dir;
  prerender::write_demo_models(dir.path);
  fs::path file = dir.path / model.file_name;
  prerender::PosedModel posed = prerender::load_gltf(file, {.up_axis = model.up_axis})->pose(std::nullopt, 0.0);
  EXPECT_EQ(posed.bounds_min, lo);
  EXPECT_EQ(posed.bounds_max, hi);
}

TEST_P(EveryDemoModel, LoadsWithOutwardUnitNormalsInsideItsBounds) {
  const DemoModel& model = GetParam();
  TempDir dir;
  prerender::write_demo_models(dir.path);
  std::unique_ptr<prerender::Model> loaded =
      prerender::load_gltf(dir.path / model.file_name, {.up_axis = model.up_axis});
  for (const std::string& w : loaded->warnings()) ADD_FAILURE() << "loader warning: " << w;
  prerender::PosedModel posed = loaded->pose(std::nullopt, 0.0);
  ASSERT_FALSE(posed.batches.empty());

  size_t triangles = 0, vertices = 0;
  glm::vec3 mean(0.0f);
  for (const prerender::DrawBatch& b : posed.batches) {
    triangles += b.indices.size() / 3;
    for (const prerender::MeshVertex& v : b.vertices) mean += v.position;
    vertices += b.vertices.size();
  }
  EXPECT_EQ(triangles, expected_triangles(model.name));
  mean /= float(vertices);  // strictly inside a closed convex solid (every vertex has positive weight)

  // The documented bounds (demo_models.h).
  if (is_tile(model)) {
    EXPECT_EQ(posed.bounds_min, glm::vec3(-1.0f, -1.0f, -0.4f));  // the seed tiles' slab, exactly
    EXPECT_EQ(posed.bounds_max, glm::vec3(1.0f, 1.0f, 0.4f));
  } else {
    EXPECT_NEAR(posed.bounds_min.z, 0.0f, 1e-5f) << "props stand on z = 0";
    for (int c = 0; c < 2; ++c) {
      EXPECT_GE(posed.bounds_min[c], -0.5f);
      EXPECT_LE(posed.bounds_max[c], 0.5f);
      EXPECT_NEAR(posed.bounds_min[c] + posed.bounds_max[c], 0.0f, 1e-5f) << "the origin is the foot's centre";
    }
    EXPECT_LE(posed.bounds_max.z, 1.6f);
    EXPECT_GT(posed.bounds_max.z, 0.5f);
  }

  // Which way is "out" for a triangle: away from the solid's centre, except for the ring (a torus, not
  // convex), where it is away from the nearest point of the circle through the middle of its tube.
  bool torus = model.name == "ring";
  float tube = posed.bounds_max.y;  // the ring stands in the XZ plane
  glm::vec3 ring_centre = (posed.bounds_min + posed.bounds_max) * 0.5f;
  float ring_radius = posed.bounds_max.x - tube;
  auto inside = [&](glm::vec3 p) {
    if (!torus) return mean;
    glm::vec3 d = p - ring_centre;
    d.y = 0.0f;
    return ring_centre + glm::normalize(d) * ring_radius;
  };

  int not_unit = 0, inward = 0, winding = 0;
  for (const prerender::DrawBatch& b : posed.batches)
    for (size_t t = 0; t < b.indices.size(); t += 3) {
      const prerender::MeshVertex* v[3] = {&b.vertices[b.indices[t]], &b.vertices[b.indices[t + 1]],
                                           &b.vertices[b.indices[t + 2]]};
      glm::vec3 centroid = (v[0]->position + v[1]->position + v[2]->position) / 3.0f;
      glm::vec3 out = centroid - inside(centroid);
      glm::vec3 cross = glm::cross(v[1]->position - v[0]->position, v[2]->position - v[0]->position);
      ASSERT_GT(glm::length(cross), 0.0f) << "degenerate triangle " << t / 3;
      glm::vec3 geometric = glm::normalize(cross);
      if (glm::dot(geometric, out) <= 0.0f) ++inward;  // counter-clockwise seen from outside
      for (const prerender::MeshVertex* p : v) {
        if (std::abs(glm::length(p->normal) - 1.0f) > 1e-4f) ++not_unit;
        if (glm::dot(p->normal, out) <= 0.0f) ++inward;
        if (glm::dot(p->normal, geometric) < 0.5f) ++winding;  // smooth normals stay within 60 degrees
      }
    }
  EXPECT_EQ(not_unit, 0);
  EXPECT_EQ(inward, 0) << "normals and windings point out of the solid";
  EXPECT_EQ(winding, 0) << "vertex normals agree with the triangles' winding";
}

// The materials that make the props look different under the same lights.
TEST_P(EveryDemoModel, HasItsMaterial) {
  const DemoModel& model = GetParam();
  TempDir dir;
  prerender::write_demo_models(dir.path);
  std::unique_ptr<prerender::Model> loaded =
      prerender::load_gltf(dir.path / model.file_name, {.up_axis = model.up_axis});
  prerender::PosedModel posed = loaded->pose(std::nullopt, 0.0);
  const std::vector<prerender::Material>& materials = loaded->materials();
  auto material_of = [&](const prerender::DrawBatch& b) { return materials.at(b.material); };
  if (is_tile(model)) {
    ASSERT_EQ(posed.batches.size(), 2u);
    for (const prerender::DrawBatch& b : posed.batches) {
      const prerender::Material m = material_of(b);
      EXPECT_EQ(m.metallic_factor, 0.0f);
      EXPECT_GE(m.roughness_factor, 0.9f);
      bool grass = m.name == "grass";
      EXPECT_TRUE(grass || m.name == "earth") << m.name;
      if (grass) {
        EXPECT_GT(m.base_color_factor.g, 2.0f * m.base_color_factor.r) << "grass is green";
        EXPECT_GT(m.base_color_factor.g, 2.0f * m.base_color_factor.b);
      }
      for (const prerender::MeshVertex& v : b.vertices) {
        if (grass) {
          EXPECT_GT(v.normal.z, 0.5f) << "grass on the upward faces only";
        } else {
          EXPECT_LE(v.normal.z, 0.0f);
        }
      }
    }
    return;
  }
  ASSERT_EQ(posed.batches.size(), 1u);
  const prerender::Material m = material_of(posed.batches[0]);
  std::set<std::tuple<float, float, float>> colours;
  for (const prerender::MeshVertex& v : posed.batches[0].vertices) colours.insert({v.color.r, v.color.g, v.color.b});
  if (model.name == "sphere") {
    EXPECT_NEAR(m.roughness_factor, 0.25f, 1e-6f);
    EXPECT_EQ(m.metallic_factor, 0.0f);
  } else if (model.name == "ring") {
    EXPECT_EQ(m.metallic_factor, 1.0f);
    EXPECT_NEAR(m.roughness_factor, 0.4f, 1e-6f);
  } else if (model.name == "pillar") {
    EXPECT_EQ(m.metallic_factor, 0.0f);
    EXPECT_GE(m.roughness_factor, 0.8f);
  } else if (model.name == "crate") {
    EXPECT_GE(colours.size(), 2u) << "frame and panel colours (COLOR_0)";
    EXPECT_FALSE(colours.count({1.0f, 1.0f, 1.0f}));
  }
  if (model.name != "crate") {
    EXPECT_EQ(colours.size(), 1u);
  }
}

INSTANTIATE_TEST_SUITE_P(Demo, EveryDemoModel, ::testing::ValuesIn(prerender::demo_model_list()),
                         [](const ::testing::TestParamInfo<DemoModel>& p) {
                           std::string name = p.param.name;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(DemoModelMaterials, PropsDifferFromEachOther) {
  std::set<std::string> looks;
  size_t props = 0;
  for (const DemoModel& m : prerender::demo_model_list()) {
    if (is_tile(m)) continue;
    ++props;
    json gltf = json::parse(prerender::demo_model_gltf(m));
    looks.insert(gltf["materials"][0]["pbrMetallicRoughness"].dump());
  }
  EXPECT_EQ(looks.size(), props);
}

// --- Pre-rendered on the GPU ------------------------------------------------------------------------

struct Rendered {
  sprite::SpriteMeta meta;
  prerender::PrerenderReport report;
  std::vector<CpuImage> diffuse, gloss;  // per view
};

Rendered prerender_demo(const gpu::Device& device, const DemoModel& model, const fs::path& folder) {
  prerender::PrerenderOptions options =
      prerender::demo_prerender_options(model, folder / model.file_name, folder / (model.name + "-sprite"));
  Rendered out;
  out.report = prerender::prerender_sprite(device, options);
  out.meta = sprite::read_sprite_json(options.out / "sprite.json");
  for (const sprite::View& view : out.meta.views) {
    out.diffuse.push_back(read_png_file(options.out / view.layers.at("diffuse").file));
    if (view.layers.count("gloss")) out.gloss.push_back(read_png_file(options.out / view.layers.at("gloss").file));
  }
  return out;
}

using DemoPrerender = GpuTest;

// Same geometry as the paper's flat tile, so the same silhouette as its sprite.
TEST_F(DemoPrerender, FlatTileCoversWhatThePapersFlatTileCovers) {
  TempDir dir;
  prerender::write_demo_models(dir.path);
  Rendered flat = prerender_demo(device(), find_model("tile-flat"), dir.path);
  EXPECT_TRUE(flat.report.warnings.empty());
  ASSERT_EQ(flat.diffuse.size(), 1u);
  const CpuImage& ours = flat.diffuse[0];
  CpuImage paper = read_png_file(kSeed / "sprites/tiles/grass01/flat/flat_diffuse_0.png");
  ASSERT_EQ(ours.width, 128u);
  ASSERT_EQ(ours.height, 96u);
  ASSERT_EQ(paper.width, 128u);
  ASSERT_EQ(paper.height, 96u);
  ASSERT_EQ(ours.channels, 4u);
  ASSERT_EQ(paper.channels, 4u);
  size_t both = 0, either = 0;
  for (uint32_t y = 0; y < 96; ++y)
    for (uint32_t x = 0; x < 128; ++x) {
      bool a = ours.u8(x, y, 3) > 0, b = paper.u8(x, y, 3) > 0;
      both += a && b;
      either += a || b;
    }
  ASSERT_GT(either, 0u);
  double iou = double(both) / double(either);
  std::printf("tile-flat vs the paper's flat tile: IoU %.4f (%zu of %zu pixels)\n", iou, both, either);
  EXPECT_GE(iou, 0.95);
}

// The glossy sphere's gloss layer holds 1 - roughness = 0.75 wherever the sphere is.
TEST_F(DemoPrerender, SphereHasAGlossLayer) {
  TempDir dir;
  prerender::write_demo_models(dir.path);
  DemoModel model = find_model("sphere");
  Rendered sphere = prerender_demo(device(), model, dir.path);
  ASSERT_TRUE(sphere.meta.layers.count("gloss"));
  ASSERT_EQ(sphere.gloss.size(), size_t(model.facings));
  for (size_t v = 0; v < sphere.gloss.size(); ++v) {
    const CpuImage &gloss = sphere.gloss[v], &diffuse = sphere.diffuse[v];
    ASSERT_EQ(gloss.channels, 3u);
    size_t covered = 0, off = 0;
    for (uint32_t y = 0; y < gloss.height; ++y)
      for (uint32_t x = 0; x < gloss.width; ++x) {
        bool in = diffuse.u8(x, y, 3) > 0;
        covered += in;
        uint8_t expected_gloss = in ? 191 : 0;  // round(255 * 0.75)
        if (gloss.u8(x, y, 0) != expected_gloss || gloss.u8(x, y, 1) != 0) ++off;
      }
    EXPECT_GT(covered, 800u) << "a 38 px disc";
    EXPECT_EQ(off, 0u) << "facing " << v;
  }
}

// Every model pre-renders with its own settings, without warnings, and no facing touches the border.
TEST_F(DemoPrerender, EveryModelFitsItsSprite) {
  TempDir dir;
  prerender::write_demo_models(dir.path);
  for (const DemoModel& model : prerender::demo_model_list()) {
    SCOPED_TRACE(model.name);
    Rendered r = prerender_demo(device(), model, dir.path);
    EXPECT_TRUE(r.report.warnings.empty());
    ASSERT_EQ(r.diffuse.size(), size_t(model.facings));
    for (size_t v = 0; v < r.diffuse.size(); ++v) {
      const CpuImage& image = r.diffuse[v];
      ASSERT_EQ(image.width, model.width);
      ASSERT_EQ(image.height, model.height);
      size_t covered = 0, on_border = 0;
      for (uint32_t y = 0; y < image.height; ++y)
        for (uint32_t x = 0; x < image.width; ++x) {
          if (image.u8(x, y, 3) == 0) continue;
          ++covered;
          on_border += x == 0 || y == 0 || x + 1 == image.width || y + 1 == image.height;
        }
      EXPECT_GT(covered, 200u) << "facing " << v;
      if (!is_tile(model)) {
        EXPECT_EQ(on_border, 0u) << "facing " << v << " is cut off";
      }
    }
  }
}

}  // namespace
}  // namespace relume::test
