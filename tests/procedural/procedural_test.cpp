// The demo's procedural models (prerender/procedural/demo_models.h) and textures (demo_textures.h): every
// model loads through the project's loader without warnings, has the documented size, unit normals that
// agree with its winding (outward for the convex ones), exact POSITION bounds and its textures inside
// the file; the bytes never change; textures tile seamlessly; and pre-rendered the models match the
// paper's flat tile, fit their sprites and (the lamp) carry a gloss layer.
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
#include "temp_dir.h"
#include "prerender/model/model.h"
#include "prerender/prerender.h"
#include "prerender/procedural/demo_models.h"
#include "prerender/procedural/demo_textures.h"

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

bool is_tile(const DemoModel& m) { return m.kind == prerender::DemoModelKind::tile; }

// Solids for which "outward" is away from the centre of their vertices (the convex ones).
bool is_convex(const std::string& name) {
  return name == "tile-flat" || name == "tile-dirt" || name.starts_with("tile-slope") || name == "crate";
}

size_t base64_decoded_size(const std::string& text) {
  size_t padding = text.ends_with("==") ? 2 : text.ends_with("=") ? 1 : 0;
  return text.size() / 4 * 3 - padding;
}

TEST(DemoModelList, HasTilesStructuresPropsAndTheWalkerWithTheirRenderSettings) {
  std::vector<DemoModel> list = prerender::demo_model_list();
  std::set<std::string> names;
  size_t tiles = 0, slopes = 0, stairs = 0, others = 0;
  for (const DemoModel& m : list) {
    SCOPED_TRACE(m.name);
    EXPECT_TRUE(names.insert(m.name).second) << "names are unique";
    EXPECT_EQ(m.file_name, m.name + ".gltf");
    EXPECT_EQ(m.pixels_per_unit, 45.44);
    EXPECT_EQ(is_tile(m), m.name.starts_with("tile-"));
    if (is_tile(m)) {
      ++tiles;
      slopes += m.name.starts_with("tile-slope");
      stairs += m.name.starts_with("tile-stairs");
      EXPECT_EQ(m.up_axis, UpAxis::z);
      EXPECT_EQ(m.width, 128u);
      EXPECT_EQ(m.height, 96u);
      EXPECT_EQ(m.facings, 1u);
      EXPECT_EQ(m.supersample, 1u) << "hard edges, so neighbouring tiles meet without seams";
    } else {
      ++others;
      EXPECT_GE(m.facings, 1u);
      EXPECT_EQ(m.supersample, 3u);
      EXPECT_EQ(m.width % 2, 0u) << "even, so the origin is a pixel corner";
      EXPECT_EQ(m.height % 2, 0u);
      EXPECT_GE(m.width, 16u);
      EXPECT_LE(m.width, 512u);
      EXPECT_LE(m.height, 512u);
    }
  }
  for (const char* name : {"tile-flat", "tile-dirt", "tile-cobble", "wall", "house", "torch", "lamp", "walker"})
    EXPECT_TRUE(names.count(name)) << name;
  EXPECT_GE(slopes, 2u);
  EXPECT_GE(stairs, 1u);
  EXPECT_GE(others, 8u);
  EXPECT_TRUE(list.front().name == "tile-flat");
  const DemoModel walker = find_model("walker");
  EXPECT_EQ(walker.kind, prerender::DemoModelKind::character);
  EXPECT_EQ(walker.facings, 8u);
  EXPECT_EQ(walker.animations, std::vector<std::string>{"walk"});
  EXPECT_GT(walker.animation_fps, 0.0);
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

// Self-contained, well-formed glTF: one data-URI buffer of the stated length, images inside it (PNG),
// POSITION bounds on every primitive that equal the loaded vertices' bounds, 16/32-bit indices.
TEST_P(EveryDemoModel, IsSelfContainedGltfWithExactPositionBounds) {
  const DemoModel& model = GetParam();
  json gltf = json::parse(prerender::demo_model_gltf(model));
  EXPECT_EQ(gltf["asset"]["version"], "2.0");
  ASSERT_EQ(gltf["buffers"].size(), 1u);
  std::string uri = gltf["buffers"][0]["uri"];
  const std::string prefix = "data:application/octet-stream;base64,";
  ASSERT_TRUE(uri.starts_with(prefix));
  EXPECT_EQ(base64_decoded_size(uri.substr(prefix.size())), gltf["buffers"][0]["byteLength"].get<size_t>());
  for (const json& image : gltf.value("images", json::array())) {
    EXPECT_FALSE(image.contains("uri")) << "no outside files";
    EXPECT_EQ(image["mimeType"], "image/png");
    EXPECT_TRUE(image.contains("bufferView"));
  }
  if (model.kind == prerender::DemoModelKind::character) return;  // skinned: demo_character_test checks it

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

TEST_P(EveryDemoModel, LoadsWithUnitNormalsThatAgreeWithTheWindingInsideItsBounds) {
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
  EXPECT_GT(triangles, 0u);
  EXPECT_LT(triangles, 20000u) << "low-poly: a demo model pre-renders in a blink";
  mean /= float(vertices);  // strictly inside a closed convex solid (every vertex has positive weight)

  // The documented bounds (demo_models.h).
  if (is_tile(model)) {
    EXPECT_EQ(posed.bounds_min, glm::vec3(-1.0f, -1.0f, -0.4f));  // the seed tiles' slab, exactly
    EXPECT_EQ(glm::vec2(posed.bounds_max), glm::vec2(1.0f, 1.0f));
    EXPECT_LE(posed.bounds_max.z, 0.4f);
    EXPECT_GE(posed.bounds_max.z, 0.4f - 0.013f) << "paving stones stand within 0.012 of the top";
  } else {
    EXPECT_NEAR(posed.bounds_min.z, 0.0f, 0.02f) << "structures and props stand on z = 0";
    const float half = model.name == "house" ? 2.25f : 1.0f;  // the house spans two cells, the rest one
    for (int c = 0; c < 2; ++c) {
      EXPECT_GE(posed.bounds_min[c], -half);
      EXPECT_LE(posed.bounds_max[c], half);
    }
    EXPECT_LE(posed.bounds_max.z, 4.0f);
    EXPECT_GT(posed.bounds_max.z, 0.5f);
  }

  int not_unit = 0, inward = 0, winding = 0;
  for (const prerender::DrawBatch& b : posed.batches)
    for (size_t t = 0; t < b.indices.size(); t += 3) {
      const prerender::MeshVertex* v[3] = {&b.vertices[b.indices[t]], &b.vertices[b.indices[t + 1]],
                                           &b.vertices[b.indices[t + 2]]};
      glm::vec3 centroid = (v[0]->position + v[1]->position + v[2]->position) / 3.0f;
      glm::vec3 out = centroid - mean;
      glm::vec3 cross = glm::cross(v[1]->position - v[0]->position, v[2]->position - v[0]->position);
      ASSERT_GT(glm::length(cross), 0.0f) << "degenerate triangle " << t / 3;
      glm::vec3 geometric = glm::normalize(cross);
      if (is_convex(model.name) && glm::dot(geometric, out) <= 0.0f) ++inward;  // counter-clockwise outside
      for (const prerender::MeshVertex* p : v) {
        if (std::abs(glm::length(p->normal) - 1.0f) > 1e-4f) ++not_unit;
        if (is_convex(model.name) && glm::dot(p->normal, out) <= 0.0f) ++inward;
        if (glm::dot(p->normal, geometric) < 0.5f) ++winding;  // smooth normals stay within 60 degrees
      }
    }
  EXPECT_EQ(not_unit, 0);
  EXPECT_EQ(inward, 0) << "normals and windings point out of the solid";
  EXPECT_EQ(winding, 0) << "vertex normals agree with the triangles' winding";
}

// Textured, not flat colour: every texture decodes, tiles carry their ground on the upward faces only,
// and the materials that make the props read differently are there.
TEST_P(EveryDemoModel, HasItsTexturesAndMaterials) {
  const DemoModel& model = GetParam();
  TempDir dir;
  prerender::write_demo_models(dir.path);
  std::unique_ptr<prerender::Model> loaded =
      prerender::load_gltf(dir.path / model.file_name, {.up_axis = model.up_axis});
  prerender::PosedModel posed = loaded->pose(std::nullopt, 0.0);
  const std::vector<prerender::Material>& materials = loaded->materials();
  for (const prerender::Texture& t : loaded->textures()) {
    EXPECT_EQ(t.image.width, 128u);
    EXPECT_EQ(t.image.height, 128u);
    EXPECT_EQ(t.wrap_s, prerender::Wrap::repeat) << "textures tile across faces and tiles";
  }
  // The mean linear colour of a material's texture.
  auto mean_colour = [&](const prerender::Material& m) {
    const CpuImage& image = loaded->textures().at(size_t(m.base_color.texture)).image;
    glm::dvec3 sum(0.0);
    for (uint32_t y = 0; y < image.height; ++y)
      for (uint32_t x = 0; x < image.width; ++x)
        for (int c = 0; c < 3; ++c) sum[c] += std::pow(image.u8(x, y, uint32_t(c)) / 255.0, 2.2);
    return sum / double(image.width * image.height);
  };
  std::set<std::string> names;
  for (const prerender::Material& m : materials) names.insert(m.name);
  if (is_tile(model)) {
    const std::string ground = model.name == "tile-dirt"             ? "dirt"
                               : model.name == "tile-cobble"         ? "paving"
                               : model.name.starts_with("tile-stairs") ? "masonry"
                                                                       : "grass";
    ASSERT_TRUE(names.count(ground)) << ground;
    ASSERT_TRUE(names.count("soil"));
    for (const prerender::DrawBatch& b : posed.batches) {
      const prerender::Material& m = materials.at(b.material);
      EXPECT_EQ(m.metallic_factor, 0.0f);
      if (m.name == "grass") {
        ASSERT_GE(m.base_color.texture, 0) << "grass is textured";
        glm::dvec3 c = mean_colour(m);
        EXPECT_GT(c.g, 1.5 * c.r) << "grass is green";
        EXPECT_GT(c.g, 1.5 * c.b);
      }
      if (m.name == "dirt") {
        glm::dvec3 c = mean_colour(m);
        EXPECT_GT(c.r, c.g) << "dirt is brown";
        EXPECT_GT(c.g, c.b);
      }
      for (const prerender::MeshVertex& v : b.vertices) {
        if (m.name == ground && m.name != "masonry") {
          EXPECT_GT(v.normal.z, 0.5f) << m.name << " on the upward faces only";
        } else if (m.name == "soil") {
          EXPECT_LE(v.normal.z, 0.0f);
        }
      }
    }
    return;
  }
  size_t textured = 0;
  for (const prerender::Material& m : materials) textured += m.base_color.texture >= 0;
  if (model.kind != prerender::DemoModelKind::character) {
    EXPECT_GE(textured, 1u) << "not flat colour";
  }
  auto material = [&](const char* name) -> const prerender::Material* {
    for (const prerender::Material& m : materials)
      if (m.name == name) return &m;
    ADD_FAILURE() << model.name << " has no material " << name;
    return nullptr;
  };
  if (model.name == "house") {
    for (const char* name : {"masonry", "plaster", "timber", "roof-tiles", "window-glass", "interior"}) material(name);
  } else if (model.name == "lamp") {
    if (const prerender::Material* glass = material("lantern-glass")) {
      EXPECT_LE(glass->roughness_factor, 0.2f);
    }
    if (const prerender::Material* iron = material("iron")) {
      EXPECT_EQ(iron->metallic_factor, 1.0f);
    }
  } else if (model.name == "torch") {
    if (const prerender::Material* flame = material("flame")) {
      EXPECT_GT(flame->base_color_factor.r, 0.9f);
    }
  } else if (model.name == "barrel") {
    if (const prerender::Material* iron = material("iron")) {
      EXPECT_EQ(iron->metallic_factor, 1.0f);
    }
  } else if (model.name == "crate") {
    std::set<std::tuple<float, float, float>> colours;
    for (const prerender::MeshVertex& v : posed.batches.at(0).vertices) colours.insert({v.color.r, v.color.g, v.color.b});
    EXPECT_GE(colours.size(), 2u) << "frame and panel colours (COLOR_0)";
  }
}

INSTANTIATE_TEST_SUITE_P(Demo, EveryDemoModel, ::testing::ValuesIn(prerender::demo_model_list()),
                         [](const ::testing::TestParamInfo<DemoModel>& p) {
                           std::string name = p.param.name;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// Every texture wraps: its left column continues its right one, its top row its bottom one, with no
// larger a step than neighbouring columns and rows inside it make.
TEST(DemoTextures, TileSeamlessly) {
  for (auto texture : {prerender::DemoTexture::grass, prerender::DemoTexture::dirt, prerender::DemoTexture::soil,
                       prerender::DemoTexture::stone, prerender::DemoTexture::cobble, prerender::DemoTexture::roof,
                       prerender::DemoTexture::plaster, prerender::DemoTexture::wood, prerender::DemoTexture::bark,
                       prerender::DemoTexture::leaves}) {
    SCOPED_TRACE(prerender::to_string(texture));
    const CpuImage& image = prerender::demo_texture(texture);
    ASSERT_EQ(image.width, prerender::kDemoTextureSize);
    EXPECT_EQ(image.pixels, prerender::make_demo_texture(texture).pixels) << "the same bytes every time";
    const uint32_t n = image.width;
    auto column_step = [&](uint32_t a, uint32_t b) {
      double sum = 0.0;
      for (uint32_t y = 0; y < n; ++y)
        for (uint32_t c = 0; c < 3; ++c) sum += std::abs(double(image.u8(a, y, c)) - double(image.u8(b, y, c)));
      return sum / n;
    };
    auto row_step = [&](uint32_t a, uint32_t b) {
      double sum = 0.0;
      for (uint32_t x = 0; x < n; ++x)
        for (uint32_t c = 0; c < 3; ++c) sum += std::abs(double(image.u8(x, a, c)) - double(image.u8(x, b, c)));
      return sum / n;
    };
    // The wrap's step is no larger than the largest step inside (patterns have edges of their own).
    double inside_columns = 0.0, inside_rows = 0.0, max_column = 0.0, max_row = 0.0;
    for (uint32_t i = 0; i + 1 < n; ++i) {
      inside_columns += column_step(i, i + 1), inside_rows += row_step(i, i + 1);
      max_column = std::max(max_column, column_step(i, i + 1)), max_row = std::max(max_row, row_step(i, i + 1));
    }
    inside_columns /= n - 1, inside_rows /= n - 1;
    EXPECT_LE(column_step(n - 1, 0), max_column + 1.0);
    EXPECT_LE(row_step(n - 1, 0), max_row + 1.0);
    EXPECT_GT(inside_columns + inside_rows, 1.0) << "not flat colour";
  }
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

// The lamp's gloss layer: its lantern glass is glossy (1 - roughness 0.12 = 0.88 -> 224), its iron frame
// metallic (gloss 0.55 -> 140, metallic 255); the torch's matt wood has none.
TEST_F(DemoPrerender, LampHasGlossyGlassAndMetallicIron) {
  TempDir dir;
  prerender::write_demo_models(dir.path);
  DemoModel model = find_model("lamp");
  Rendered lamp = prerender_demo(device(), model, dir.path);
  ASSERT_TRUE(lamp.meta.layers.count("gloss"));
  ASSERT_EQ(lamp.gloss.size(), size_t(model.facings));
  const CpuImage& gloss = lamp.gloss[0];
  ASSERT_EQ(gloss.channels, 3u);
  size_t glass = 0, iron = 0;
  for (uint32_t y = 0; y < gloss.height; ++y)
    for (uint32_t x = 0; x < gloss.width; ++x) {
      glass += gloss.u8(x, y, 0) == 224 && gloss.u8(x, y, 1) == 0;
      iron += gloss.u8(x, y, 0) == 140 && gloss.u8(x, y, 1) == 255;
    }
  EXPECT_GT(glass, 80u) << "the lantern's panes";
  EXPECT_GT(iron, 80u) << "the pole";
}

// Every model pre-renders with its own settings, without warnings, and no facing touches the border.
TEST_F(DemoPrerender, EveryModelFitsItsSprite) {
  TempDir dir;
  prerender::write_demo_models(dir.path);
  for (const DemoModel& model : prerender::demo_model_list()) {
    SCOPED_TRACE(model.name);
    Rendered r = prerender_demo(device(), model, dir.path);
    EXPECT_TRUE(r.report.warnings.empty());
    // Every facing of the rest pose or, for the walker, of every frame of its walk.
    size_t frames = 0;
    for (const sprite::Animation& a : r.meta.animations) frames += a.frames;
    EXPECT_EQ(r.meta.animations.size(), model.animations.size());
    ASSERT_EQ(r.diffuse.size(), size_t(model.facings) * (frames > 0 ? frames : 1));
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
