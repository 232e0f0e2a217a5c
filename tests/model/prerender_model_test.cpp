// The glTF loader: the shared sample models load with the right contents and pose; every malformed
// file is refused with a ModelError; file access stays inside the model's folder. No GPU needed.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <set>

#include <gtest/gtest.h>
#include <unistd.h>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "engine/image/cpu_image.h"
#include "prerender/model/model.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace relume;
using namespace relume::prerender;

namespace {

const fs::path kModels = RELUME_MODELS_DIR;
const fs::path kTiles = RELUME_TILE_MODELS_DIR;

struct TempDir {
  fs::path path;
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "relume-model-XXXXXX").string();
    path = ::mkdtemp(pattern.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

void write_file(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string base64(const std::string& bytes) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= uint8_t(bytes[i + 2]);
    out += kDigits[v >> 18 & 63];
    out += kDigits[v >> 12 & 63];
    out += i + 1 < bytes.size() ? kDigits[v >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

template <class T>
void append(std::string& bin, std::initializer_list<T> values) {
  for (T v : values) bin.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

// One triangle (0,0,0), (1,0,0), (0,1,0) with normals +Z and UV sets 0 and 1, in a data-URI buffer.
// `bin` receives the buffer's bytes for tests that store it as a file instead.
json triangle_model(std::string* bin_out = nullptr) {
  std::string bin;
  append<float>(bin, {0, 0, 0, 1, 0, 0, 0, 1, 0});           // POSITION, offset 0
  append<float>(bin, {0, 0, 1, 0, 0, 1, 0, 0, 1});           // NORMAL, offset 36
  append<float>(bin, {0, 0, 1, 0, 0, 1});                    // TEXCOORD_0, offset 72
  append<float>(bin, {0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f});  // TEXCOORD_1, offset 96
  if (bin_out) *bin_out = bin;
  json views = json::array(), accessors = json::array();
  auto add = [&](size_t offset, size_t length, const char* type) {
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}});
    accessors.push_back({{"bufferView", views.size() - 1}, {"componentType", 5126}, {"count", 3}, {"type", type}});
  };
  add(0, 36, "VEC3");
  add(36, 36, "VEC3");
  add(72, 24, "VEC2");
  add(96, 24, "VEC2");
  return {
      {"asset", {{"version", "2.0"}}},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes",
       {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}, {"TEXCOORD_1", 3}}}}}}}}},
      {"buffers", {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}}},
      {"bufferViews", views},
      {"accessors", accessors},
  };
}

fs::path write_model(const fs::path& dir, const json& model, const std::string& name = "model.gltf") {
  fs::create_directories(dir);
  write_file(dir / name, model.dump());
  return dir / name;
}

std::string load_error(const fs::path& file, const LoadOptions& options = {}) {
  try {
    load_gltf(file, options);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "(no error)";
}

glm::vec3 geometric_normal(const DrawBatch& b, size_t triangle) {
  const glm::vec3& p0 = b.vertices[b.indices[triangle * 3]].position;
  const glm::vec3& p1 = b.vertices[b.indices[triangle * 3 + 1]].position;
  const glm::vec3& p2 = b.vertices[b.indices[triangle * 3 + 2]].position;
  return glm::normalize(glm::cross(p1 - p0, p2 - p0));
}

size_t vertex_count(const PosedModel& posed) {
  size_t n = 0;
  for (const DrawBatch& b : posed.batches) n += b.vertices.size();
  return n;
}

// What every posed model must satisfy, whatever the file.
void expect_sane(const Model& model, const PosedModel& posed) {
  ASSERT_FALSE(posed.batches.empty());
  std::set<uint32_t> materials;
  for (const DrawBatch& b : posed.batches) {
    ASSERT_LT(b.material, model.materials().size());
    EXPECT_TRUE(materials.insert(b.material).second) << "one batch per material";
    ASSERT_FALSE(b.indices.empty());
    EXPECT_EQ(b.indices.size() % 3, 0u);
    for (uint32_t i : b.indices) ASSERT_LT(i, b.vertices.size());
    for (const MeshVertex& v : b.vertices) {
      ASSERT_TRUE(std::isfinite(v.position.x) && std::isfinite(v.position.y) && std::isfinite(v.position.z));
      ASSERT_NEAR(glm::length(v.normal), 1.0f, 1e-3f);
      for (int c = 0; c < 3; ++c) {
        ASSERT_GE(v.position[c], posed.bounds_min[c]);
        ASSERT_LE(v.position[c], posed.bounds_max[c]);
      }
    }
  }
  for (const Material& m : model.materials()) {
    for (const TextureRef* t : {&m.base_color, &m.metallic_roughness}) {
      if (t->texture >= 0) {
        EXPECT_LT(size_t(t->texture), model.textures().size());
      }
    }
    EXPECT_EQ(m.base_color.uv_slot, 0u);
    EXPECT_EQ(m.metallic_roughness.uv_slot, 1u);
  }
  for (const Texture& t : model.textures()) {
    EXPECT_EQ(t.image.channels, 4u);
    EXPECT_EQ(t.image.pixels.size(), size_t(t.image.width) * t.image.height * 4);
  }
}

// --- Every good model -------------------------------------------------------------------------------

struct GoodModel {
  std::string name;
  fs::path path;
  UpAxis up = UpAxis::y;
};

// How gtest prints the parameter (in ctest's listing): the file, not the struct's raw bytes.
void PrintTo(const GoodModel& model, std::ostream* os) { *os << model.path.filename().string(); }

std::vector<GoodModel> good_models() {
  std::vector<GoodModel> models = {
      {"BoxGltf", kModels / "Box/glTF/Box.gltf"},
      {"BoxEmbedded", kModels / "Box/glTF-Embedded/Box.gltf"},
      {"BoxGlb", kModels / "Box/glTF-Binary/Box.glb"},
      {"BoxTexturedGltf", kModels / "BoxTextured/glTF/BoxTextured.gltf"},
      {"BoxTexturedGlb", kModels / "BoxTextured/glTF-Binary/BoxTextured.glb"},
      {"BoxVertexColors", kModels / "BoxVertexColors/glTF-Binary/BoxVertexColors.glb"},
      {"BoxAnimated", kModels / "BoxAnimated/glTF-Binary/BoxAnimated.glb"},
      {"CesiumMan", kModels / "CesiumMan/glTF-Binary/CesiumMan.glb"},
      {"RiggedSimple", kModels / "RiggedSimple/glTF-Binary/RiggedSimple.glb"},
      {"Fox", kModels / "Fox.glb"},
      {"CakeBirthday", kModels / "cakeBirthday.glb"},
      {"Duck", kModels / "Duck/glTF-Binary/Duck.glb"},
      {"SimpleSparseAccessor", kModels / "SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf"},
      {"Triangle", kModels / "Triangle/glTF/Triangle.gltf"},
      {"TriangleWithoutIndices", kModels / "TriangleWithoutIndices/glTF/TriangleWithoutIndices.gltf"},
      {"SimpleMeshes", kModels / "SimpleMeshes/glTF/SimpleMeshes.gltf"},
      {"TextureCoordinateTest", kModels / "TextureCoordinateTest/glTF/TextureCoordinateTest.gltf"},
      {"AnimatedMorphCube", kModels / "AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb"},
  };
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(kTiles, ec)) {
    if (e.path().extension() != ".glb") continue;
    std::string name = "Tile_" + e.path().stem().string();
    std::replace(name.begin(), name.end(), '-', '_');
    models.push_back({name, e.path(), UpAxis::z});
  }
  return models;
}

class GoodModels : public ::testing::TestWithParam<GoodModel> {};

TEST_P(GoodModels, LoadsAndPosesSanely) {
  const GoodModel& param = GetParam();
  LoadOptions options;
  options.up_axis = param.up;
  std::unique_ptr<Model> model = load_gltf(param.path, options);
  for (const std::string& w : model->warnings()) std::cout << "    warning: " << w << "\n";
  ASSERT_FALSE(model->materials().empty());
  PosedModel rest = model->pose(std::nullopt, 0.0);
  expect_sane(*model, rest);
  for (size_t a = 0; a < model->animations().size(); ++a) {
    double d = model->animations()[a].duration_s;
    EXPECT_GT(d, 0.0) << model->animations()[a].name;
    for (double t : {0.0, d * 0.37, d, d + 10.0}) expect_sane(*model, model->pose(a, t));
  }
}

INSTANTIATE_TEST_SUITE_P(Shared, GoodModels, ::testing::ValuesIn(good_models()),
                         [](const ::testing::TestParamInfo<GoodModel>& p) { return p.param.name; });

TEST(ModelContents, TileModelsAreZUp) {
  size_t tiles = 0;
  for (const GoodModel& m : good_models()) tiles += m.up == UpAxis::z;
  EXPECT_GE(tiles, 17u);
  LoadOptions z_up;
  z_up.up_axis = UpAxis::z;
  PosedModel flat = load_gltf(kTiles / "flat.glb", z_up)->pose(std::nullopt, 0.0);
  EXPECT_EQ(flat.bounds_min, glm::vec3(-1.0f, -1.0f, -0.4f));  // a 2 x 2 slab, 0.8 thick, as stored
  EXPECT_EQ(flat.bounds_max, glm::vec3(1.0f, 1.0f, 0.4f));
}

// --- Contents of particular models --------------------------------------------------------------------

TEST(ModelContents, BoxInAllThreeForms) {
  for (const char* form : {"glTF/Box.gltf", "glTF-Embedded/Box.gltf", "glTF-Binary/Box.glb"}) {
    SCOPED_TRACE(form);
    std::unique_ptr<Model> model = load_gltf(kModels / "Box" / form);
    PosedModel posed = model->pose(std::nullopt, 0.0);
    ASSERT_EQ(posed.batches.size(), 1u);
    EXPECT_EQ(posed.batches[0].vertices.size(), 24u);
    EXPECT_EQ(posed.batches[0].indices.size(), 36u);
    const Material& red = model->materials()[posed.batches[0].material];
    EXPECT_EQ(red.name, "Red");
    EXPECT_NEAR(red.base_color_factor.r, 0.8f, 1e-6f);
    EXPECT_EQ(red.metallic_factor, 0.0f);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(posed.bounds_min[c], -0.5f, 1e-5f);
      EXPECT_NEAR(posed.bounds_max[c], 0.5f, 1e-5f);
    }
    // A closed box: every face's vertex normals point the way its winding does (CCW front faces).
    for (size_t t = 0; t < 12; ++t)
      EXPECT_GT(glm::dot(geometric_normal(posed.batches[0], t),
                         posed.batches[0].vertices[posed.batches[0].indices[t * 3]].normal),
                0.99f);
    EXPECT_TRUE(model->warnings().empty());
  }
}

TEST(ModelContents, DuckBoundsAfterUpAxisConversion) {
  PosedModel posed = load_gltf(kModels / "Duck/glTF-Binary/Duck.glb")->pose(std::nullopt, 0.0);
  // POSITION min/max times the root's 0.01 scale; glTF (x, y, z) becomes (x, -z, y).
  glm::vec3 lo(-0.692985f, -0.539252f, 0.0992937f), hi(0.961799f, 0.613282f, 1.6397f);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(posed.bounds_min[c], lo[c], 1e-4f);
    EXPECT_NEAR(posed.bounds_max[c], hi[c], 1e-4f);
  }
}

TEST(ModelContents, TriangleGetsAFlatNormalAndTheUpAxisConversion) {
  fs::path file = kModels / "Triangle/glTF/Triangle.gltf";
  LoadOptions z_up;
  z_up.up_axis = UpAxis::z;
  PosedModel as_is = load_gltf(file, z_up)->pose(std::nullopt, 0.0);
  ASSERT_EQ(as_is.batches.size(), 1u);
  ASSERT_EQ(as_is.batches[0].vertices.size(), 3u);
  for (const MeshVertex& v : as_is.batches[0].vertices) EXPECT_NEAR(v.normal.z, 1.0f, 1e-6f);

  // Y-up (the default): +Y becomes +Z and +Z becomes -Y.
  std::unique_ptr<Model> model = load_gltf(file);
  PosedModel converted = model->pose(std::nullopt, 0.0);
  const std::vector<MeshVertex>& v = converted.batches[0].vertices;
  for (size_t i = 0; i < 3; ++i) {
    glm::vec3 p = as_is.batches[0].vertices[i].position;
    EXPECT_EQ(v[i].position, glm::vec3(p.x, -p.z, p.y));
    EXPECT_NEAR(v[i].normal.y, -1.0f, 1e-6f);
  }
  EXPECT_EQ(converted.bounds_max, glm::vec3(1.0f, 0.0f, 1.0f));
  // No material in the file: glTF's default one is appended.
  ASSERT_EQ(model->materials().size(), 1u);
  EXPECT_EQ(model->materials()[0].base_color_factor, glm::vec4(1.0f));
  EXPECT_EQ(model->materials()[0].metallic_factor, 1.0f);
  EXPECT_EQ(model->materials()[0].roughness_factor, 1.0f);
}

TEST(ModelContents, TriangleWithoutIndices) {
  PosedModel posed =
      load_gltf(kModels / "TriangleWithoutIndices/glTF/TriangleWithoutIndices.gltf")->pose(std::nullopt, 0.0);
  ASSERT_EQ(posed.batches.size(), 1u);
  EXPECT_EQ(posed.batches[0].vertices.size(), 3u);
  EXPECT_EQ(posed.batches[0].indices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(ModelContents, SparseAccessorValuesAreApplied) {
  LoadOptions z_up;
  z_up.up_axis = UpAxis::z;
  PosedModel posed = load_gltf(kModels / "SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf", z_up)
                         ->pose(std::nullopt, 0.0);
  // The base data lies in y 0..1; the sparse values move vertices 8, 10 and 12 to (1,2), (3,3), (5,4).
  EXPECT_EQ(posed.bounds_max, glm::vec3(6.0f, 4.0f, 0.0f));
  std::set<std::pair<float, float>> points;
  for (const MeshVertex& v : posed.batches[0].vertices) points.insert({v.position.x, v.position.y});
  EXPECT_TRUE(points.count({1.0f, 2.0f}) && points.count({3.0f, 3.0f}) && points.count({5.0f, 4.0f}));
  EXPECT_FALSE(points.count({1.0f, 1.0f}));
  EXPECT_EQ(posed.batches[0].indices.size(), 36u);  // 12 triangles, flat-shaded corners
}

TEST(ModelContents, SimpleMeshesInstancesOneMeshTwice) {
  std::unique_ptr<Model> model = load_gltf(kModels / "SimpleMeshes/glTF/SimpleMeshes.gltf");
  PosedModel posed = model->pose(std::nullopt, 0.0);
  ASSERT_EQ(posed.batches.size(), 1u);  // both instances use the default material
  EXPECT_EQ(posed.batches[0].vertices.size(), 6u);
  EXPECT_EQ(posed.batches[0].indices.size(), 6u);
  EXPECT_NEAR(posed.bounds_max.x, 2.0f, 1e-6f);  // the second node is translated by +1 in x
}

TEST(ModelContents, VertexColors) {
  PosedModel posed = load_gltf(kModels / "BoxVertexColors/glTF-Binary/BoxVertexColors.glb")->pose(std::nullopt, 0.0);
  std::set<std::tuple<float, float, float>> colors;
  for (const DrawBatch& b : posed.batches)
    for (const MeshVertex& v : b.vertices) colors.insert({v.color.r, v.color.g, v.color.b});
  EXPECT_GE(colors.size(), 4u);  // the file's colours, not the default white
  EXPECT_FALSE(colors.count({1.0f, 1.0f, 1.0f}));
}

TEST(ModelContents, BoxTexturedDecodesItsTextureInBothForms) {
  for (const char* form : {"glTF/BoxTextured.gltf", "glTF-Binary/BoxTextured.glb"}) {
    SCOPED_TRACE(form);
    std::unique_ptr<Model> model = load_gltf(kModels / "BoxTextured" / form);
    ASSERT_EQ(model->textures().size(), 1u);
    const Texture& t = model->textures()[0];
    EXPECT_EQ(t.image.width, 256u);
    EXPECT_EQ(t.image.height, 256u);
    EXPECT_EQ(t.wrap_s, Wrap::repeat);
    EXPECT_EQ(t.mag_filter, Filter::linear);
    EXPECT_EQ(t.min_filter, Filter::nearest);  // NEAREST_MIPMAP_LINEAR
    EXPECT_EQ(model->materials()[0].base_color.texture, 0);
    PosedModel posed = model->pose(std::nullopt, 0.0);
    float max_u = 0.0f;
    for (const MeshVertex& v : posed.batches[0].vertices) max_u = std::max(max_u, v.uv[0].x);
    EXPECT_GT(max_u, 0.5f);
  }
}

TEST(ModelContents, CesiumManIsSkinnedAndAnimated) {
  std::unique_ptr<Model> model = load_gltf(kModels / "CesiumMan/glTF-Binary/CesiumMan.glb");
  ASSERT_EQ(model->animations().size(), 1u);
  EXPECT_EQ(model->animations()[0].name, "animation0");
  EXPECT_NEAR(model->animations()[0].duration_s, 2.0, 1e-6);
  ASSERT_EQ(model->textures().size(), 1u);  // a JPEG in a bufferView
  EXPECT_GT(model->textures()[0].image.width, 0u);
  PosedModel rest = model->pose(std::nullopt, 0.0);
  // A standing man about 1.5 units tall, feet near z = 0 after the up-axis conversion.
  EXPECT_NEAR(rest.bounds_max.z - rest.bounds_min.z, 1.5f, 0.15f);
  EXPECT_NEAR(rest.bounds_min.z, 0.0f, 0.1f);
  PosedModel a = model->pose(0, 0.25), b = model->pose(0, 1.0);
  ASSERT_EQ(vertex_count(a), vertex_count(b));
  float moved = 0.0f;
  for (size_t i = 0; i < a.batches[0].vertices.size(); ++i)
    moved = std::max(moved, glm::length(a.batches[0].vertices[i].position - b.batches[0].vertices[i].position));
  EXPECT_GT(moved, 0.05f);
}

TEST(ModelContents, FoxGetsComputedNormals) {
  std::unique_ptr<Model> model = load_gltf(kModels / "Fox.glb");
  ASSERT_EQ(model->animations().size(), 3u);
  EXPECT_EQ(model->animations()[0].name, "Survey");
  EXPECT_EQ(model->animations()[1].name, "Walk");
  EXPECT_EQ(model->animations()[2].name, "Run");
  PosedModel posed = model->pose(1, 0.3);
  ASSERT_EQ(posed.batches.size(), 1u);
  const DrawBatch& b = posed.batches[0];
  EXPECT_EQ(b.vertices.size(), 1728u);
  for (size_t t = 0; t < b.indices.size() / 3; ++t) {
    glm::vec3 n = b.vertices[b.indices[t * 3]].normal;
    ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f);
    glm::vec3 p0 = b.vertices[b.indices[t * 3]].position, p1 = b.vertices[b.indices[t * 3 + 1]].position,
              p2 = b.vertices[b.indices[t * 3 + 2]].position;
    glm::vec3 c = glm::cross(p1 - p0, p2 - p0);
    if (glm::length(c) > 1e-6f) {
      ASSERT_GT(glm::dot(glm::normalize(c), n), 0.999f);
    }
  }
  EXPECT_EQ(model->textures().size(), 1u);
}

TEST(ModelContents, MorphWeightsMovePositions) {
  std::unique_ptr<Model> model = load_gltf(kModels / "AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb");
  ASSERT_EQ(model->animations().size(), 1u);
  EXPECT_EQ(model->animations()[0].name, "Square");
  double d = model->animations()[0].duration_s;
  PosedModel a = model->pose(0, 0.0), b = model->pose(0, d * 0.25), c = model->pose(0, d * 0.75);
  auto extent = [](const PosedModel& p) { return glm::length(p.bounds_max - p.bounds_min); };
  EXPECT_TRUE(std::fabs(extent(a) - extent(b)) > 1e-3f || std::fabs(extent(b) - extent(c)) > 1e-3f);
}

TEST(ModelContents, CakeBirthdayRendersFromItsNonRootSceneNode) {
  std::unique_ptr<Model> model = load_gltf(kModels / "cakeBirthday.glb");
  EXPECT_EQ(model->materials().size(), 7u);
  ASSERT_EQ(model->warnings().size(), 1u);  // its scene lists node 1, a child of node 0
  EXPECT_NE(model->warnings()[0].find("scenes[0].nodes[0]: node 1 is not a root"), std::string::npos);
  EXPECT_GE(model->pose(std::nullopt, 0.0).batches.size(), 2u);
}

// --- Small models written by the tests -----------------------------------------------------------------

TEST(ModelBuilt, NegativeScaleKeepsFrontFacesCounterClockwise) {
  TempDir dir;
  LoadOptions z_up;
  z_up.up_axis = UpAxis::z;
  for (json scale : {json{1, 1, 1}, json{-1, 1, 1}, json{1, -2, 0.5}, json{-1, -1, -1}}) {
    for (bool normals : {true, false}) {
      SCOPED_TRACE(scale.dump() + (normals ? " with normals" : " flat"));
      json m = triangle_model();
      m["nodes"][0]["scale"] = scale;
      if (!normals) m["meshes"][0]["primitives"][0]["attributes"].erase("NORMAL");
      PosedModel posed = load_gltf(write_model(dir.path, m), z_up)->pose(std::nullopt, 0.0);
      const DrawBatch& b = posed.batches[0];
      glm::vec3 expected = glm::normalize(
          glm::vec3(1.0f / scale[0].get<float>(), 1.0f / scale[1].get<float>(), 1.0f / scale[2].get<float>()) *
          glm::vec3(0, 0, 1));
      for (const MeshVertex& v : b.vertices) EXPECT_NEAR(glm::dot(v.normal, expected), 1.0f, 1e-5f);
      EXPECT_NEAR(glm::dot(geometric_normal(b, 0), b.vertices[b.indices[0]].normal), 1.0f, 1e-5f);
    }
  }
}

TEST(ModelBuilt, MatrixNodeAndHierarchy) {
  TempDir dir;
  json m = triangle_model();
  m["nodes"] = {{{"children", {1}}, {"matrix", {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 10, 0, 0, 1}}},
                {{"mesh", 0}, {"translation", {0, 0, 5}}}};
  LoadOptions z_up;
  z_up.up_axis = UpAxis::z;
  PosedModel posed = load_gltf(write_model(dir.path, m), z_up)->pose(std::nullopt, 0.0);
  EXPECT_EQ(posed.bounds_min, glm::vec3(10.0f, 0.0f, 10.0f));
  EXPECT_EQ(posed.bounds_max, glm::vec3(12.0f, 2.0f, 10.0f));
}

TEST(ModelBuilt, TextureTransformAndTexCoordSet) {
  TempDir dir;
  CpuImage image = CpuImage::make(2, 2, 3, PixelType::u8);
  write_image_file(dir.path / "tex.png", image);
  json m = triangle_model();
  m["images"] = {{{"uri", "tex.png"}}};
  m["samplers"] = {{{"wrapS", 33071}, {"wrapT", 33648}, {"magFilter", 9728}, {"minFilter", 9987}}};
  m["textures"] = {{{"source", 0}, {"sampler", 0}}};
  m["extensionsUsed"] = {"KHR_texture_transform"};
  m["materials"] = json::parse(R"([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0,
      "extensions": {"KHR_texture_transform": {"rotation": 1.5707963267948966, "texCoord": 1}}}}}])");
  m["meshes"][0]["primitives"][0]["material"] = 0;
  m["extensionsUsed"] = {"KHR_texture_transform"};
  m["extensionsRequired"] = {"KHR_texture_transform"};
  PosedModel posed = load_gltf(write_model(dir.path, m))->pose(std::nullopt, 0.0);
  // TEXCOORD_1 is (0.5, 0.5); the spec's rotation matrix maps (u, v) to (u cos + v sin, -u sin + v cos).
  glm::vec2 uv = posed.batches[0].vertices[0].uv[0];
  EXPECT_NEAR(uv.x, 0.5f, 1e-6f);
  EXPECT_NEAR(uv.y, -0.5f, 1e-6f);
}

TEST(ModelBuilt, StripsAndFansBecomeLists) {
  TempDir dir;
  std::string bin;
  append<float>(bin, {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});  // a strip's zigzag order
  append<uint8_t>(bin, {0, 1, 3, 2});                        // the same quad in fan order
  json m = triangle_model();
  m["buffers"][0] = {{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}};
  m["bufferViews"] = {{{"buffer", 0}, {"byteLength", 48}}, {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 4}}};
  m["accessors"] = {{{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
                    {{"bufferView", 1}, {"componentType", 5121}, {"count", 4}, {"type", "SCALAR"}}};
  m["meshes"][0]["primitives"] = {{{"attributes", {{"POSITION", 0}}}, {"mode", 5}},
                                  {{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"mode", 6}},
                                  {{"attributes", {{"POSITION", 0}}}, {"mode", 1}}};
  LoadOptions z_up;
  z_up.up_axis = UpAxis::z;
  std::unique_ptr<Model> model = load_gltf(write_model(dir.path, m), z_up);
  PosedModel posed = model->pose(std::nullopt, 0.0);
  ASSERT_EQ(posed.batches.size(), 1u);
  EXPECT_EQ(posed.batches[0].indices.size(), 12u);  // 2 strip + 2 fan triangles, flat corners
  for (size_t t = 0; t < 4; ++t) EXPECT_GT(geometric_normal(posed.batches[0], t).z, 0.99f);
  ASSERT_EQ(model->warnings().size(), 1u);
  EXPECT_NE(model->warnings()[0].find("LINES"), std::string::npos) << model->warnings()[0];
}

TEST(ModelBuilt, UnlitMaterial) {
  TempDir dir;
  json m = triangle_model();
  m["extensionsUsed"] = {"KHR_materials_unlit"};
  m["materials"] = json::parse(R"([{"extensions": {"KHR_materials_unlit": {}}}, {}])");
  m["meshes"][0]["primitives"][0]["material"] = 0;
  std::unique_ptr<Model> model = load_gltf(write_model(dir.path, m));
  ASSERT_EQ(model->materials().size(), 2u);
  EXPECT_TRUE(model->materials()[0].unlit);
  EXPECT_FALSE(model->materials()[1].unlit);
}

// A GLB around a JSON document and a BIN chunk (left out when `bin` is null).
std::string glb(const json& document, const std::string* bin, uint32_t version = 2) {
  std::string text = document.dump();
  text.resize((text.size() + 3) / 4 * 4, ' ');
  std::string out = "glTF";
  uint32_t length = uint32_t(12 + 8 + text.size() + (bin ? 8 + bin->size() : 0));
  append<uint32_t>(out, {version, length, uint32_t(text.size()), 0x4E4F534Au});
  out += text;
  if (bin) {
    append<uint32_t>(out, {uint32_t(bin->size()), 0x004E4942u});
    out += *bin;
  }
  return out;
}

TEST(ModelBuilt, GlbContainers) {
  TempDir dir;
  std::string bin;
  json m = triangle_model(&bin);
  json in_bin = m;
  in_bin["buffers"][0].erase("uri");
  auto load = [&](const std::string& bytes) {
    write_file(dir.path / "m.glb", bytes);
    return load_error(dir.path / "m.glb");
  };
  EXPECT_EQ(load(glb(in_bin, &bin)), "(no error)");
  EXPECT_EQ(load(glb(m, nullptr)), "(no error)");  // everything in a data URI, no BIN chunk
  std::string empty;
  EXPECT_EQ(load(glb(m, &empty)), "(no error)");  // an empty BIN chunk SHOULD be left out, but may be there
  EXPECT_NE(
      load(glb(in_bin, &empty)).find("buffers[0].byteLength: 120 is more than the GLB's BIN chunk holds (0 bytes)"),
      std::string::npos);
  EXPECT_NE(load(glb(in_bin, nullptr)).find("buffers[0].byteLength: 120 is more than"), std::string::npos);
  EXPECT_NE(load(glb(in_bin, &bin, 1)).find("m.glb: GLB: container version 1 is not supported"), std::string::npos);
  std::string truncated = glb(in_bin, &bin);
  truncated.resize(truncated.size() - 4);
  EXPECT_NE(load(truncated).find("does not match the file size"), std::string::npos);
  std::string overrun = glb(in_bin, &bin);
  uint32_t big = uint32_t(bin.size() + 4);
  std::memcpy(overrun.data() + overrun.size() - bin.size() - 8, &big, 4);
  EXPECT_NE(load(overrun).find("runs past the end of the file"), std::string::npos);
  EXPECT_NE(load("glTF\x02\0\0\0").find("too short"), std::string::npos);
}

TEST(ModelBuilt, NormalizedIntegerAttributesAndQuantization) {
  TempDir dir;
  std::string bin;
  append<int16_t>(bin, {0, 0, 0, 0, 32767, 0, 0, 0, 0, 32767, 0, 0});  // POSITION as SHORT normalized (padded VEC3)
  append<uint8_t>(bin, {255, 0, 0, 0, 0, 255, 0, 0, 0, 0, 255, 0});    // COLOR_0 as VEC3 UNSIGNED_BYTE normalized
  append<uint16_t>(bin, {0, 0, 65535, 0, 0, 65535});                   // TEXCOORD_0 as UNSIGNED_SHORT normalized
  json m = triangle_model();
  m["buffers"][0] = {{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}};
  m["bufferViews"] = {{{"buffer", 0}, {"byteLength", 24}, {"byteStride", 8}},
                      {{"buffer", 0}, {"byteOffset", 24}, {"byteLength", 12}, {"byteStride", 4}},
                      {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 12}}};
  m["accessors"] = {{{"bufferView", 0}, {"componentType", 5122}, {"normalized", true}, {"count", 3}, {"type", "VEC3"}},
                    {{"bufferView", 1}, {"componentType", 5121}, {"normalized", true}, {"count", 3}, {"type", "VEC3"}},
                    {{"bufferView", 2}, {"componentType", 5123}, {"normalized", true}, {"count", 3}, {"type", "VEC2"}}};
  m["meshes"][0]["primitives"][0] = {{"attributes", {{"POSITION", 0}, {"COLOR_0", 1}, {"TEXCOORD_0", 2}}}};
  fs::path file = write_model(dir.path, m);
  EXPECT_NE(load_error(file).find("attributes.POSITION: accessor 0 has componentType 5122 (normalized)"),
            std::string::npos);

  m["extensionsUsed"] = {"KHR_mesh_quantization"};
  m["extensionsRequired"] = {"KHR_mesh_quantization"};
  LoadOptions z_up;
  z_up.up_axis = UpAxis::z;
  PosedModel posed = load_gltf(write_model(dir.path, m), z_up)->pose(std::nullopt, 0.0);
  const std::vector<MeshVertex>& v = posed.batches[0].vertices;
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[1].position, glm::vec3(1.0f, 0.0f, 0.0f));
  EXPECT_EQ(v[2].position, glm::vec3(0.0f, 1.0f, 0.0f));
  EXPECT_EQ(v[0].color, glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
  EXPECT_EQ(v[2].color, glm::vec4(0.0f, 0.0f, 1.0f, 1.0f));
  EXPECT_EQ(v[1].uv[0], glm::vec2(1.0f, 0.0f));
  EXPECT_NEAR(v[0].normal.z, 1.0f, 1e-6f);  // no NORMAL: flat
}

TEST(ModelBuilt, UnknownRequiredExtensionIsAnError) {
  TempDir dir;
  json m = triangle_model();
  m["extensionsUsed"] = {"KHR_draco_mesh_compression"};
  m["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  EXPECT_NE(
      load_error(write_model(dir.path, m)).find("extensionsRequired: KHR_draco_mesh_compression is not supported"),
      std::string::npos);
}

TEST(ModelBuilt, UnknownOptionalExtensionIsAWarning) {
  TempDir dir;
  json m = triangle_model();
  m["extensionsUsed"] = {"EXT_unknown_thing", "KHR_materials_unlit"};
  std::unique_ptr<Model> model = load_gltf(write_model(dir.path, m));
  ASSERT_EQ(model->warnings().size(), 1u);
  EXPECT_NE(model->warnings()[0].find("EXT_unknown_thing"), std::string::npos);
}

TEST(ModelBuilt, ErrorsNameTheGltfPath) {
  TempDir dir;
  struct Case {
    std::function<void(json&)> edit;
    std::string message;
  };
  std::vector<Case> cases = {
      {[](json& m) { m["accessors"][1]["count"] = 4; },
       "meshes[0].primitives[0].attributes.NORMAL: accessor 1 reads past the end of bufferView 1"},
      {[](json& m) { m["accessors"][0]["byteOffset"] = 4; },
       "attributes.POSITION: accessor 0 reads past the end of bufferView 0"},
      {[](json& m) { m["bufferViews"][3]["byteLength"] = 25; },
       "bufferViews[3]: bytes 96..96+25 run past the end of buffer 0"},
      {[](json& m) { m["accessors"][0]["componentType"] = 5121; }, "which this attribute does not allow"},
      {[](json& m) { m["accessors"][2]["type"] = "SCALAR"; }, "TEXCOORD_0: accessor 2 has type SCALAR, expected VEC2"},
      {[](json& m) { m["meshes"][0]["primitives"][0]["material"] = 3; }, "material: material 3 does not exist"},
      {[](json& m) { m["nodes"][0]["mesh"] = 1; }, "nodes[0].mesh: mesh 1 does not exist"},
      {[](json& m) {
         m["scenes"][0]["nodes"] = {0, 0};
       },
       "is listed twice"},
      {[](json& m) {
         m["nodes"] = {{{"children", {1}}}, {{"children", {0}}, {"mesh", 0}}};
         m["scenes"] = json::array();
       },
       "cycle"},
      {[](json& m) {
         m["nodes"] = {{{"children", {2}}}, {{"children", {2}}}, {{"mesh", 0}}};
       },
       "already has parent node 0"},
      {[](json& m) { m["nodes"][0]["children"] = {0}; }, "nodes[0]: is part of a cycle"},
      {[](json& m) { m["bufferViews"][0]["byteStride"] = 6; }, "byteStride"},
      {[](json& m) { m["bufferViews"][0]["byteStride"] = 8; }, "smaller than its element size"},
      {[](json& m) { m["meshes"][0]["primitives"][0]["attributes"].erase("POSITION"); }, "no triangles to render"},
      {[](json& m) { m["asset"]["version"] = "1.0"; }, "asset.version"},
      {[](json& m) { m["buffers"][0]["byteLength"] = 121; }, "cannot parse"},
      {[](json& m) {
         m["nodes"][0]["matrix"] = {1, 0, 0};
       },
       "nodes[0].matrix: 3 values"},
      {[](json& m) {
         m["materials"] = {{{"alphaMode", "SOMETIMES"}}};
         m["meshes"][0]["primitives"][0]["material"] = 0;
       },
       "alphaMode"},
  };
  for (const Case& c : cases) {
    json m = triangle_model();
    c.edit(m);
    std::string error = load_error(write_model(dir.path, m));
    EXPECT_NE(error.find("model.gltf: "), std::string::npos) << error;
    EXPECT_NE(error.find(c.message), std::string::npos) << "expected: " << c.message << "\n     got: " << error;
  }
}

TEST(ModelBuilt, IndexAndSparseValuesAreChecked) {
  TempDir dir;
  std::string bin;
  append<float>(bin, {0, 0, 0, 1, 0, 0, 0, 1, 0});
  append<uint16_t>(bin, {0, 1, 3, 0});  // index 3 is past the 3 vertices
  append<uint16_t>(bin, {2, 1});        // sparse indices that do not increase
  append<float>(bin, {5, 5, 5, 6, 6, 6});
  auto model = [&](bool sparse) {
    json m = triangle_model();
    m["buffers"][0] = {{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}};
    m["bufferViews"] = {{{"buffer", 0}, {"byteLength", 36}},
                        {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 6}},
                        {{"buffer", 0}, {"byteOffset", 44}, {"byteLength", 4}},
                        {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 24}}};
    m["accessors"] = {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
                      {{"bufferView", 1}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}}};
    m["meshes"][0]["primitives"][0] = {{"attributes", {{"POSITION", 0}}}};
    if (sparse)
      m["accessors"][0]["sparse"] = {
          {"count", 2}, {"indices", {{"bufferView", 2}, {"componentType", 5123}}}, {"values", {{"bufferView", 3}}}};
    else
      m["meshes"][0]["primitives"][0]["indices"] = 1;
    return m;
  };
  EXPECT_NE(load_error(write_model(dir.path, model(false)))
                .find("indices: index 3 at position 2 is not below the vertex count 3"),
            std::string::npos);
  EXPECT_NE(load_error(write_model(dir.path, model(true))).find("sparse index 1 at position 1 does not increase"),
            std::string::npos);
}

TEST(ModelBuilt, AnimationSamplingAndClamping) {
  TempDir dir;
  std::string bin;
  append<float>(bin, {0, 0, 0, 1, 0, 0, 0, 1, 0});
  append<float>(bin, {1, 3});                    // times
  append<float>(bin, {0, 0, 0, 10, 0, 0});       // LINEAR translations
  append<float>(bin, {0, 0, 0, 1, 1, 0, 0, 0});  // rotations: identity -> 180 deg about X
  json m = triangle_model();
  m["buffers"][0] = {{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}};
  m["bufferViews"] = {{{"buffer", 0}, {"byteLength", 36}},
                      {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 8}},
                      {{"buffer", 0}, {"byteOffset", 44}, {"byteLength", 24}},
                      {{"buffer", 0}, {"byteOffset", 68}, {"byteLength", 32}}};
  m["accessors"] = {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
                    {{"bufferView", 1}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}},
                    {{"bufferView", 2}, {"componentType", 5126}, {"count", 2}, {"type", "VEC3"}},
                    {{"bufferView", 3}, {"componentType", 5126}, {"count", 2}, {"type", "VEC4"}}};
  m["meshes"][0]["primitives"][0] = {{"attributes", {{"POSITION", 0}}}};
  m["animations"] = {
      {{"name", "move"},
       {"samplers", {{{"input", 1}, {"output", 2}}, {{"input", 1}, {"output", 3}, {"interpolation", "STEP"}}}},
       {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}}}}},
      {{"samplers", {{{"input", 1}, {"output", 3}}}},
       {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "rotation"}}}}}}}};
  LoadOptions z_up;
  z_up.up_axis = UpAxis::z;
  std::unique_ptr<Model> model = load_gltf(write_model(dir.path, m), z_up);
  ASSERT_EQ(model->animations().size(), 2u);
  EXPECT_EQ(model->animations()[0].name, "move");
  EXPECT_EQ(model->animations()[1].name, "animation1");
  EXPECT_EQ(model->animations()[0].duration_s, 3.0);
  EXPECT_NEAR(model->pose(0, 2.0).bounds_min.x, 5.0f, 1e-5f);    // halfway between the keys
  EXPECT_NEAR(model->pose(0, 0.5).bounds_min.x, 0.0f, 1e-5f);    // before the first key
  EXPECT_NEAR(model->pose(0, 99.0).bounds_min.x, 10.0f, 1e-5f);  // clamped to the duration
  EXPECT_NEAR(model->pose(0, -5.0).bounds_min.x, 0.0f, 1e-5f);
  // Slerp halfway to 180 degrees about X: +Y turns to +Z, flipping the triangle into the XZ plane.
  PosedModel half = model->pose(1, 2.0);
  EXPECT_NEAR(half.bounds_max.z, 1.0f, 1e-5f);
  EXPECT_NEAR(half.bounds_max.y, 0.0f, 1e-5f);
  EXPECT_THROW(model->pose(2, 0.0), std::out_of_range);
}

TEST(ModelBuilt, CubicSplineMorphWeightsAndSkinning) {
  TempDir dir;
  std::string bin;
  append<float>(bin, {0, 0, 0, 1, 0, 0, 0, 1, 0});  // 0: POSITION
  append<float>(bin, {0, 0, 1, 0, 0, 1, 0, 0, 1});  // 36: morph target POSITION deltas
  append<float>(bin, {0, 1});                       // 72: times
  append<float>(bin, {0, 0, 0, 0, 0, 0, 8, 0, 0,    // 80: CUBICSPLINE translation: in, value, out
                      0, 0, 0, 10, 0, 0, 0, 0, 0});
  append<float>(bin, {0, 1});                                  // 152: LINEAR weights
  append<uint8_t>(bin, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});  // 160: JOINTS_0
  append<float>(bin, {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0});    // 172: WEIGHTS_0
  json m = triangle_model();
  m["buffers"][0] = {{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}};
  m["bufferViews"] = {{{"buffer", 0}, {"byteLength", 36}},
                      {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 36}},
                      {{"buffer", 0}, {"byteOffset", 72}, {"byteLength", 8}},
                      {{"buffer", 0}, {"byteOffset", 80}, {"byteLength", 72}},
                      {{"buffer", 0}, {"byteOffset", 152}, {"byteLength", 8}},
                      {{"buffer", 0}, {"byteOffset", 160}, {"byteLength", 12}},
                      {{"buffer", 0}, {"byteOffset", 172}, {"byteLength", 48}}};
  m["accessors"] = {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
                    {{"bufferView", 1}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
                    {{"bufferView", 2}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}},
                    {{"bufferView", 3}, {"componentType", 5126}, {"count", 6}, {"type", "VEC3"}},
                    {{"bufferView", 4}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}},
                    {{"bufferView", 5}, {"componentType", 5121}, {"count", 3}, {"type", "VEC4"}},
                    {{"bufferView", 6}, {"componentType", 5126}, {"count", 3}, {"type", "VEC4"}}};
  LoadOptions z_up;
  z_up.up_axis = UpAxis::z;

  // Morph target plus a CUBICSPLINE translation on a plain node.
  m["meshes"][0] = {{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"targets", {{{"POSITION", 1}}}}}}},
                    {"weights", {0.25}}};
  m["animations"] = {
      {{"samplers", {{{"input", 2}, {"output", 3}, {"interpolation", "CUBICSPLINE"}}, {{"input", 2}, {"output", 4}}}},
       {"channels",
        {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}},
         {{"sampler", 1}, {"target", {{"node", 0}, {"path", "weights"}}}}}}}};
  std::unique_ptr<Model> model = load_gltf(write_model(dir.path, m), z_up);
  EXPECT_NEAR(model->pose(std::nullopt, 0.0).bounds_min.z, 0.25f, 1e-6f);  // the mesh's default weight
  PosedModel half = model->pose(0, 0.5);
  // Hermite at u = 0.5: 0.5 * 0 + 0.125 * 8 (out-tangent) + 0.5 * 10 - 0.125 * 0 (in-tangent) = 6.
  EXPECT_NEAR(half.bounds_min.x, 6.0f, 1e-5f);
  EXPECT_NEAR(half.bounds_min.z, 0.5f, 1e-6f);  // weight animated 0 -> 1

  // Skinned: the mesh node's own transform is ignored, the joint's applies.
  m.erase("animations");
  m["meshes"][0] = {{"primitives", {{{"attributes", {{"POSITION", 0}, {"JOINTS_0", 5}, {"WEIGHTS_0", 6}}}}}}};
  m["nodes"] = {{{"mesh", 0}, {"skin", 0}, {"translation", {100, 0, 0}}},
                {{"translation", {0, 0, 5}}, {"scale", {2, 2, 2}}}};
  m["scenes"][0]["nodes"] = {0, 1};
  m["skins"] = {{{"joints", {1}}}};
  PosedModel skinned = load_gltf(write_model(dir.path, m), z_up)->pose(std::nullopt, 0.0);
  EXPECT_EQ(skinned.bounds_min, glm::vec3(0.0f, 0.0f, 5.0f));
  EXPECT_EQ(skinned.bounds_max, glm::vec3(2.0f, 2.0f, 5.0f));

  m["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = 0;  // FLOAT joints
  EXPECT_NE(load_error(write_model(dir.path, m)).find("attributes.JOINTS_0: accessor 0 has type VEC3, expected VEC4"),
            std::string::npos);
  m["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = 5;
  m["skins"] = {{{"joints", {1}}, {"inverseBindMatrices", 6}}};
  EXPECT_NE(load_error(write_model(dir.path, m))
                .find("skins[0].inverseBindMatrices: accessor 6 has type VEC4, expected MAT4"),
            std::string::npos);
}

// --- Refused inputs -----------------------------------------------------------------------------------

// Not malformed, whatever malformed/README.md says: upstream tinygltf keeps this file as a regression
// test that must load (issue 440), and its BIN chunk holds the triangle's 44 bytes.
const char* kActuallyValid = "zero-sized-bin-chunk-issue-440.glb";

std::vector<fs::path> malformed_files() {
  std::vector<fs::path> files;
  std::error_code ec;  // a missing folder gives no files (and failing count tests), not a crash at start-up
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(kModels / "malformed", ec))
    if ((e.path().extension() == ".gltf" || e.path().extension() == ".glb") && e.path().filename() != kActuallyValid)
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

class Malformed : public ::testing::TestWithParam<fs::path> {};

TEST_P(Malformed, IsRefusedWithAClearError) {
  std::string error = load_error(GetParam());
  std::string prefix = GetParam().filename().string() + ": ";
  ASSERT_EQ(error.rfind(prefix, 0), 0u) << error;
  EXPECT_GT(error.size(), prefix.size() + 5) << error;
  std::cout << "    " << error << "\n";
}

INSTANTIATE_TEST_SUITE_P(Shared, Malformed, ::testing::ValuesIn(malformed_files()),
                         [](const ::testing::TestParamInfo<fs::path>& p) {
                           std::string name = p.param.parent_path().filename().string() + "_" + p.param.stem().string();
                           for (char& c : name)
                             if (!std::isalnum(uint8_t(c))) c = '_';
                           return name;
                         });

TEST(Malformed, AllOfTheReadmeAreFound) { EXPECT_EQ(malformed_files().size(), 14u); }

TEST(Malformed, Issue440IsAValidGlbAndLoads) {
  PosedModel posed = load_gltf(kModels / "malformed/tinygltf" / kActuallyValid)->pose(std::nullopt, 0.0);
  ASSERT_EQ(posed.batches.size(), 1u);
  EXPECT_EQ(posed.batches[0].indices.size(), 3u);
}

TEST(Confinement, OnlyFilesInTheModelsFolderAreRead) {
  TempDir dir;
  std::string bin;
  json good = triangle_model(&bin);
  fs::path model_dir = dir.path / "model";
  fs::create_directories(model_dir / "subdir");
  write_file(dir.path / "secret.bin", bin);
  write_file(model_dir / "tri.bin", bin);
  write_file(model_dir / "big.bin", std::string(4096, 'x'));
  fs::create_symlink(dir.path / "secret.bin", model_dir / "link.bin");

  auto with_uri = [&](const std::string& uri) {
    json m = good;
    m["buffers"][0]["uri"] = uri;
    return write_model(model_dir, m);
  };
  EXPECT_NO_THROW(load_gltf(with_uri("tri.bin")));
  EXPECT_NO_THROW(load_gltf(with_uri("./tri.bin")));
  std::string abs = (dir.path / "secret.bin").string();
  for (std::string uri :
       {std::string("../secret.bin"), abs, "file://" + abs, std::string("http://example.com/secret.bin"),
        std::string("subdir"), std::string("tri.bin%00.png"), std::string("%2e%2e/secret.bin"),
        std::string("subdir/../../secret.bin"), std::string("link.bin"), std::string("missing.bin"),
        std::string("..%2Fsecret.bin"), std::string("%zz.bin"), std::string("C:\\secret.bin")}) {
    std::string error = load_error(with_uri(uri));
    EXPECT_NE(error.find("model.gltf: buffers[0].uri: '" + uri + "'"), std::string::npos) << uri << " -> " << error;
  }
  LoadOptions small;
  small.max_file_bytes = 1024;
  EXPECT_NE(load_error(with_uri("big.bin"), small).find("above the limit of 1024"), std::string::npos);

  // Images go through the same checks.
  json m = good;
  m["images"] = {{{"uri", "../secret.png"}}};
  m["textures"] = {{{"source", 0}}};
  EXPECT_NE(load_error(write_model(model_dir, m)).find("images[0].uri: '../secret.png' contains '..'"),
            std::string::npos);
  m["images"] = {{{"uri", "%!QAAAQAAA5"}}};  // tinygltf issue 416: decodes to a NUL and a directory
  EXPECT_NE(load_error(write_model(model_dir, m)).find("images[0].uri: '%!QAAAQAAA5' invalid percent-escape"),
            std::string::npos);
}

TEST(Confinement, TheWorkingDirectoryIsNeverSearched) {
  TempDir dir;
  std::string bin;
  json m = triangle_model(&bin);
  fs::create_directories(dir.path / "cwd");
  write_file(dir.path / "cwd" / "only-here.bin", bin);
  m["buffers"][0]["uri"] = "only-here.bin";
  fs::path file = write_model(dir.path / "model", m);
  fs::path previous = fs::current_path();
  fs::current_path(dir.path / "cwd");
  std::string error = load_error(file);
  fs::current_path(previous);
  EXPECT_NE(error.find("buffers[0].uri: 'only-here.bin' cannot be opened"), std::string::npos) << error;
}

TEST(Confinement, ImagesAreCheckedBeforeDecoding) {
  TempDir dir;
  json m = triangle_model();
  m["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  m["meshes"][0]["primitives"][0]["material"] = 0;
  m["textures"] = {{{"source", 0}}};
  write_file(dir.path / "fake.png", "GIF89a not a png at all");
  m["images"] = {{{"uri", "fake.png"}}};
  EXPECT_NE(load_error(write_model(dir.path, m)).find("images[0]: not a PNG or JPEG image"), std::string::npos);

  write_image_file(dir.path / "wide.png", CpuImage::make(300, 2, 4, PixelType::u8));
  m["images"] = {{{"uri", "wide.png"}}};
  LoadOptions small;
  small.max_image_dimension = 256;
  EXPECT_NE(load_error(write_model(dir.path, m), small).find("image size 300x2 is outside 1..256"), std::string::npos);

  // An image bufferView past its buffer is refused before tinygltf touches it.
  m["images"] = {{{"bufferView", 0}, {"mimeType", "image/png"}}};
  m["bufferViews"][0]["byteOffset"] = 100;
  EXPECT_NE(
      load_error(write_model(dir.path, m)).find("images[0].bufferView: bufferView 0 runs past the end of buffer 0"),
      std::string::npos);
}

// Damaged copies of real files: every load either succeeds (and poses) or throws ModelError; run
// under AddressSanitizer this also shows that nothing reads out of bounds. Deterministic.
TEST(Mutations, NeverCrashOrThrowAnythingButModelError) {
  TempDir dir;
  // RELUME_MUTATION_ROUNDS / _SEED run a longer or different campaign by hand.
  const char* rounds_env = std::getenv("RELUME_MUTATION_ROUNDS");
  const char* seed_env = std::getenv("RELUME_MUTATION_SEED");
  int rounds = rounds_env ? std::atoi(rounds_env) : 250;
  std::mt19937 random(seed_env ? uint32_t(std::atoi(seed_env)) : 12345u);
  const char* kNumbers[] = {"0",    "1", "2", "-1", "3.5", "255", "65536", "4294967295", "4294967296", "99999999999999",
                            "1e300"};
  size_t loaded = 0, refused = 0;
  for (const char* seed :
       {"Box/glTF-Binary/Box.glb", "Box/glTF-Embedded/Box.gltf", "BoxTextured/glTF-Binary/BoxTextured.glb",
        "SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf",
        "AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb", "RiggedSimple/glTF-Binary/RiggedSimple.glb",
        "BoxAnimated/glTF-Binary/BoxAnimated.glb"}) {
    std::ifstream in(kModels / seed, std::ios::binary);
    std::string original((std::istreambuf_iterator<char>(in)), {});
    fs::path file = dir.path / fs::path(seed).filename();
    for (int round = 0; round < rounds; ++round) {
      std::string bytes = original;
      int kind = round % 4;
      if (kind == 3) {  // edit the JSON's structure: drop a member, or give a value another type
        bool binary = original.rfind("glTF", 0) == 0;
        uint32_t json_length = 0;
        if (binary) std::memcpy(&json_length, original.data() + 12, 4);
        json doc = json::parse(binary ? original.substr(20, json_length) : original);
        std::vector<json*> values;
        std::vector<json*> todo = {&doc};
        while (!todo.empty()) {
          json* v = todo.back();
          todo.pop_back();
          values.push_back(v);
          if (v->is_structured())
            for (json& child : *v) todo.push_back(&child);
        }
        json* target = values[random() % values.size()];
        const json kValues[] = {
            -1, 0, 1, 3, 1000000000, 4294967296.0, "x", nullptr, json::array(), json::object(), true, {0, 0}};
        if (target->is_object() && !target->empty() && random() % 2) {
          auto it = target->begin();
          std::advance(it, long(random() % target->size()));
          target->erase(it);
        } else if (target->is_array() && !target->empty() && random() % 2) {
          target->push_back((*target)[random() % target->size()]);
        } else if (target != &doc) {
          *target = kValues[random() % std::size(kValues)];
        }
        std::string bin = binary ? original.substr(20 + json_length + 8) : "";
        bytes = binary ? glb(doc, &bin) : doc.dump();
      } else if (kind == 0) {  // overwrite a few bytes anywhere
        for (int k = 0, n = 1 + int(random() % 8); k < n; ++k) {
          const char values[] = {0, char(0xff), char(0x7f), char(0x80), char(random())};
          bytes[random() % bytes.size()] = values[random() % 5];
        }
      } else if (kind == 1) {  // replace one number of the JSON
        size_t json_end = bytes.rfind('}');
        size_t at = random() % json_end;
        while (at < json_end && !std::isdigit(uint8_t(bytes[at]))) ++at;
        size_t end = at;
        while (end < json_end && (std::isdigit(uint8_t(bytes[end])) || bytes[end] == '.')) ++end;
        if (at == json_end) continue;
        std::string number = kNumbers[random() % std::size(kNumbers)];
        bytes.replace(at, end - at, number);
        if (bytes.rfind("glTF", 0) == 0) {  // keep the GLB's chunk lengths consistent with the new JSON
          int64_t grow = int64_t(number.size()) - int64_t(end - at);
          uint32_t length, json_length;
          std::memcpy(&length, bytes.data() + 8, 4);
          std::memcpy(&json_length, bytes.data() + 12, 4);
          length = uint32_t(length + grow), json_length = uint32_t(json_length + grow);
          std::memcpy(bytes.data() + 8, &length, 4);
          std::memcpy(bytes.data() + 12, &json_length, 4);
        }
      } else {  // truncate
        bytes.resize(random() % bytes.size());
      }
      write_file(file, bytes);
      try {
        std::unique_ptr<Model> model = load_gltf(file);
        model->pose(std::nullopt, 0.0);
        for (size_t a = 0; a < model->animations().size(); ++a) model->pose(a, model->animations()[a].duration_s * 0.5);
        ++loaded;
      } catch (const ModelError& e) {
        ASSERT_GT(std::string(e.what()).size(), file.filename().string().size() + 2);
        ++refused;
      }
    }
  }
  EXPECT_GT(refused, size_t(rounds) * 2);
  EXPECT_GT(loaded, size_t(rounds) / 5);
}

TEST(Mutations, DeepJsonNestingIsRefused) {
  TempDir dir;
  json m = triangle_model();
  std::string text = m.dump();
  text.insert(text.size() - 1, ",\"extras\":" + std::string(100000, '[') + std::string(100000, ']'));
  write_file(dir.path / "deep.gltf", text);
  EXPECT_NE(load_error(dir.path / "deep.gltf").find("JSON nested deeper than"), std::string::npos);
}

TEST(DecodeImageMemory, ChecksMagicBytesAndLimits) {
  std::string gif = "GIF89a\x01\x00\x01\x00";
  EXPECT_THROW(decode_image_memory(std::as_bytes(std::span(gif.data(), gif.size())), "x", {}), ImageFileError);
  std::string truncated = "\x89PNG\r\n\x1a\n";
  EXPECT_THROW(decode_image_memory(std::as_bytes(std::span(truncated.data(), truncated.size())), "x", {}),
               ImageFileError);
  std::string jpeg = "\xff\xd8\xff\xe0 broken";
  EXPECT_THROW(decode_image_memory(std::as_bytes(std::span(jpeg.data(), jpeg.size())), "x", {}), ImageFileError);
}

}  // namespace
