// The demo's walking character (prerender/procedural/demo_character.h): well-formed skinned glTF that
// loads without warnings, the documented size and footprint, outward unit normals, a walk that swaps
// the legs with the feet on the ground, loops seamlessly, fits its sprite, and the same bytes always.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <set>

#include <unistd.h>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "prerender/camera.h"
#include "prerender/model/model.h"
#include "prerender/prerender.h"
#include "prerender/procedural/demo_character.h"
#include "temp_dir.h"
#include "prerender/procedural/demo_models.h"

namespace relume::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using prerender::PosedModel;

// The character written to a file and loaded the way the demo loads it.
struct Loaded {
  TempDir dir;
  std::unique_ptr<prerender::Model> model;
  size_t walk = 0;

  Loaded() {
    fs::path file = dir.path / "character.gltf";
    std::string text = prerender::demo_character_gltf();
    std::ofstream(file, std::ios::binary).write(text.data(), std::streamsize(text.size()));
    model = prerender::load_gltf(file, {.up_axis = prerender::kDemoCharacterUpAxis});
    for (size_t i = 0; i < model->animations().size(); ++i)
      if (model->animations()[i].name == prerender::kDemoCharacterWalk) walk = i;
  }
  PosedModel at(double t) const { return model->pose(walk, t); }
  const prerender::DrawBatch* batch(const PosedModel& posed, const std::string& material) const {
    for (const prerender::DrawBatch& b : posed.batches)
      if (model->materials().at(b.material).name == material) return &b;
    ADD_FAILURE() << "no batch of material " << material;
    return nullptr;
  }
};

// The centroid of one boot: the left one lies on the model's +Y side (the figure faces +X, Z up).
glm::vec3 boot_centroid(const Loaded& c, const PosedModel& posed, bool left) {
  glm::vec3 sum(0.0f);
  size_t n = 0;
  if (const prerender::DrawBatch* boots = c.batch(posed, "boots"))
    for (const prerender::MeshVertex& v : boots->vertices)
      if ((v.position.y > 0.0f) == left) {
        sum += v.position;
        ++n;
      }
  EXPECT_GT(n, 0u);
  return n ? sum / float(n) : sum;
}

// Times through the walk, fine enough to see between its keys (every 1/16 s): 1/48 s also holds
// every frame at 8, 12, 16 and 24 fps.
std::vector<double> sample_times() {
  std::vector<double> times;
  for (int i = 0; i <= 48; ++i) times.push_back(prerender::kDemoCharacterWalkPeriodS * i / 48.0);
  return times;
}

TEST(DemoCharacter, IsSkinnedGltfWithOneWalk) {
  json gltf = json::parse(prerender::demo_character_gltf());
  EXPECT_EQ(gltf["asset"]["version"], "2.0");
  ASSERT_EQ(gltf["buffers"].size(), 1u);
  EXPECT_TRUE(gltf["buffers"][0]["uri"].get<std::string>().starts_with("data:application/octet-stream;base64,"));
  const json& accessors = gltf["accessors"];

  ASSERT_EQ(gltf["skins"].size(), 1u);
  const json& skin = gltf["skins"][0];
  EXPECT_EQ(skin["joints"].size(), 15u);
  EXPECT_EQ(accessors[skin["inverseBindMatrices"].get<size_t>()]["count"], skin["joints"].size());
  std::set<std::string> joint_names;
  for (const json& j : skin["joints"]) joint_names.insert(gltf["nodes"][j.get<size_t>()]["name"].get<std::string>());
  for (const char* name : {"hips", "spine", "chest", "neck", "head", "upper_arm.L", "forearm.L", "upper_arm.R",
                           "forearm.R", "thigh.L", "shin.L", "foot.L", "thigh.R", "shin.R", "foot.R"})
    EXPECT_TRUE(joint_names.count(name)) << name;

  // The skinned mesh's node has no transform of its own (glTF ignores it) and uses the skin.
  size_t mesh_nodes = 0;
  for (const json& node : gltf["nodes"]) {
    if (!node.contains("mesh")) continue;
    ++mesh_nodes;
    EXPECT_EQ(node.value("skin", -1), 0);
    EXPECT_FALSE(node.contains("translation") || node.contains("rotation") || node.contains("scale") ||
                 node.contains("matrix"));
  }
  EXPECT_EQ(mesh_nodes, 1u);

  // One primitive per material, every one skinned with smooth-shading normals; matte materials.
  ASSERT_EQ(gltf["meshes"].size(), 1u);
  const json& primitives = gltf["meshes"][0]["primitives"];
  EXPECT_GE(primitives.size(), 5u);
  EXPECT_EQ(primitives.size(), gltf["materials"].size());
  std::set<size_t> materials;
  for (const json& p : primitives) {
    materials.insert(p["material"].get<size_t>());
    for (const char* attribute : {"POSITION", "NORMAL", "JOINTS_0", "WEIGHTS_0"})
      EXPECT_TRUE(p["attributes"].contains(attribute)) << attribute;
    EXPECT_EQ(accessors[p["attributes"]["JOINTS_0"].get<size_t>()]["componentType"], 5123);   // unsigned short
    EXPECT_EQ(accessors[p["attributes"]["WEIGHTS_0"].get<size_t>()]["componentType"], 5126);  // float
    EXPECT_TRUE(accessors[p["attributes"]["POSITION"].get<size_t>()].contains("min"));
  }
  EXPECT_EQ(materials.size(), primitives.size());
  for (const json& m : gltf["materials"]) {
    EXPECT_EQ(m["pbrMetallicRoughness"]["metallicFactor"], 0.0) << m["name"];
    double roughness = m["pbrMetallicRoughness"]["roughnessFactor"];
    EXPECT_GE(roughness, 0.6) << m["name"];
    EXPECT_LE(roughness, 0.9) << m["name"];
  }

  // One walk of LINEAR samplers with bounded inputs from 0 to the period, at least 9 keys.
  ASSERT_EQ(gltf["animations"].size(), 1u);
  const json& walk = gltf["animations"][0];
  EXPECT_EQ(walk["name"], prerender::kDemoCharacterWalk);
  std::set<std::string> animated;
  for (const json& c : walk["channels"])
    animated.insert(gltf["nodes"][c["target"]["node"].get<size_t>()]["name"].get<std::string>() + "." +
                    c["target"]["path"].get<std::string>());
  for (const char* channel :
       {"hips.translation", "thigh.L.rotation", "shin.L.rotation", "upper_arm.L.rotation", "forearm.L.rotation",
        "thigh.R.rotation", "shin.R.rotation", "upper_arm.R.rotation", "forearm.R.rotation"})
    EXPECT_TRUE(animated.count(channel)) << channel;
  for (const json& s : walk["samplers"]) {
    EXPECT_EQ(s["interpolation"], "LINEAR");
    const json& input = accessors[s["input"].get<size_t>()];
    ASSERT_TRUE(input.contains("min") && input.contains("max")) << "glTF requires animation input bounds";
    EXPECT_EQ(input["min"][0], 0.0);
    EXPECT_EQ(input["max"][0], prerender::kDemoCharacterWalkPeriodS);
    EXPECT_GE(input["count"], 9);
  }
}

TEST(DemoCharacter, LoadsWithoutWarningsWithTheWalk) {
  Loaded c;
  for (const std::string& w : c.model->warnings()) ADD_FAILURE() << "loader warning: " << w;
  ASSERT_EQ(c.model->animations().size(), 1u);
  EXPECT_EQ(c.model->animations()[0].name, prerender::kDemoCharacterWalk);
  EXPECT_EQ(c.model->animations()[0].duration_s, prerender::kDemoCharacterWalkPeriodS);
  EXPECT_EQ(c.model->materials().size(), 6u);
}

// Exact inverse bind matrices leave the rest pose where the file puts the vertices: the loaded
// bounds equal the POSITION accessors' bounds, turned Z up.
TEST(DemoCharacter, RestPoseIsTheBindPose) {
  json gltf = json::parse(prerender::demo_character_gltf());
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const json& p : gltf["meshes"][0]["primitives"]) {
    const json& a = gltf["accessors"][p["attributes"]["POSITION"].get<size_t>()];
    glm::vec3 fmin(a["min"][0].get<float>(), a["min"][1].get<float>(), a["min"][2].get<float>());
    glm::vec3 fmax(a["max"][0].get<float>(), a["max"][1].get<float>(), a["max"][2].get<float>());
    lo = glm::min(lo, glm::vec3(fmin.x, -fmax.z, fmin.y));  // file (X, Y, Z) -> model (X, -Z, Y)
    hi = glm::max(hi, glm::vec3(fmax.x, -fmin.z, fmax.y));
  }
  Loaded c;
  PosedModel rest = c.model->pose(std::nullopt, 0.0);
  EXPECT_EQ(rest.bounds_min, lo);
  EXPECT_EQ(rest.bounds_max, hi);
}

TEST(DemoCharacter, RestPoseHasTheDocumentedShapeAndOutwardUnitNormals) {
  Loaded c;
  PosedModel rest = c.model->pose(std::nullopt, 0.0);
  EXPECT_NEAR(rest.bounds_min.z, 0.0f, 1e-6f) << "stands on z = 0";
  EXPECT_NEAR(rest.bounds_max.z, prerender::kDemoCharacterHeight, 0.005);
  for (int axis = 0; axis < 2; ++axis) {
    EXPECT_GE(rest.bounds_min[axis], -0.5f);
    EXPECT_LE(rest.bounds_max[axis], 0.5f);
  }
  EXPECT_NEAR(rest.bounds_min.y + rest.bounds_max.y, 0.0f, 1e-5f) << "left-right symmetric about the origin";
  EXPECT_GT(rest.bounds_max.x, 0.1f) << "the toes point +X";
  // The head (the highest vertices) is over the feet.
  glm::vec3 boots = (boot_centroid(c, rest, true) + boot_centroid(c, rest, false)) * 0.5f;
  EXPECT_NEAR(boots.x, 0.0f, 0.06f);
  EXPECT_NEAR(boots.y, 0.0f, 1e-5f);

  for (const prerender::DrawBatch& b : rest.batches) {
    const std::string& name = c.model->materials().at(b.material).name;
    glm::vec3 centre(0.0f);
    for (const prerender::MeshVertex& v : b.vertices) centre += v.position;
    centre /= float(b.vertices.size());
    int not_unit = 0, against_winding = 0;
    double volume = 0.0;  // seen from the batch's centroid: positive when triangles face outward
    for (size_t t = 0; t + 2 < b.indices.size(); t += 3) {
      const prerender::MeshVertex* v[3] = {&b.vertices[b.indices[t]], &b.vertices[b.indices[t + 1]],
                                           &b.vertices[b.indices[t + 2]]};
      glm::vec3 cross = glm::cross(v[1]->position - v[0]->position, v[2]->position - v[0]->position);
      ASSERT_GT(glm::length(cross), 0.0f) << name << ": degenerate triangle " << t / 3;
      volume += glm::dot(v[0]->position - centre, cross);
      for (const prerender::MeshVertex* p : v) {
        if (std::abs(glm::length(p->normal) - 1.0f) > 1e-4f) ++not_unit;
        if (glm::dot(p->normal, glm::normalize(cross)) < 0.5f) ++against_winding;  // smooth: within 60 degrees
      }
    }
    EXPECT_EQ(not_unit, 0) << name;
    EXPECT_EQ(against_winding, 0) << name << ": vertex normals agree with the triangles' winding";
    EXPECT_GT(volume, 0.0) << name << ": triangles face outward";
  }
}

TEST(DemoCharacter, WalkSwapsTheLegsAndSwingsTheArms) {
  Loaded c;
  PosedModel a = c.at(0.25 * prerender::kDemoCharacterWalkPeriodS),
             b = c.at(0.75 * prerender::kDemoCharacterWalkPeriodS);
  // The right heel strikes at a quarter period, the left at three quarters.
  EXPECT_LT(boot_centroid(c, a, true).x, -0.1f);
  EXPECT_GT(boot_centroid(c, a, false).x, 0.1f);
  EXPECT_GT(boot_centroid(c, b, true).x, 0.1f);
  EXPECT_LT(boot_centroid(c, b, false).x, -0.1f);
  // Each hand swings against its own side's leg.
  auto hand_x = [&](const PosedModel& posed, bool left) {
    float x = 0.0f;
    size_t n = 0;
    if (const prerender::DrawBatch* skin = c.batch(posed, "skin"))
      for (const prerender::MeshVertex& v : skin->vertices)
        if (v.position.z < 0.75f && (v.position.y > 0.0f) == left) {
          x += v.position.x;
          ++n;
        }
    EXPECT_GT(n, 0u);
    return n ? x / float(n) : 0.0f;
  };
  EXPECT_GT(hand_x(a, true), 0.08f);
  EXPECT_LT(hand_x(a, false), -0.03f);
  EXPECT_GT(hand_x(b, false), 0.08f);
  EXPECT_LT(hand_x(b, true), -0.03f);
}

TEST(DemoCharacter, WalkKeepsTheFeetOnTheGroundAndInsideTheFootprint) {
  Loaded c;
  float highest_top = 0.0f, lowest_top = 1e30f;
  for (double t : sample_times()) {
    SCOPED_TRACE(t);
    PosedModel posed = c.at(t);
    EXPECT_NEAR(posed.bounds_min.z, 0.0f, 0.02f) << "a foot on the ground";
    for (int axis = 0; axis < 2; ++axis) {
      EXPECT_GE(posed.bounds_min[axis], -prerender::kDemoCharacterHalfExtent);
      EXPECT_LE(posed.bounds_max[axis], prerender::kDemoCharacterHalfExtent);
    }
    highest_top = std::max(highest_top, posed.bounds_max.z);
    lowest_top = std::min(lowest_top, posed.bounds_max.z);
  }
  // The hips bob, a little: up at mid-stride (feet together) and down when the legs are apart.
  EXPECT_GT(c.at(0.0).bounds_max.z, c.at(0.25).bounds_max.z + 0.01f);
  EXPECT_GT(c.at(0.5).bounds_max.z, c.at(0.75).bounds_max.z + 0.01f);
  EXPECT_LT(highest_top - lowest_top, 0.06f);
  EXPECT_LE(highest_top, prerender::kDemoCharacterHeight + 1e-5);
}

TEST(DemoCharacter, WalkLoopsSeamlessly) {
  Loaded c;
  PosedModel first = c.at(0.0), last = c.at(prerender::kDemoCharacterWalkPeriodS);
  ASSERT_EQ(first.batches.size(), last.batches.size());
  float worst = 0.0f, moved = 0.0f;
  PosedModel rest = c.model->pose(std::nullopt, 0.0);
  for (size_t b = 0; b < first.batches.size(); ++b) {
    ASSERT_EQ(first.batches[b].vertices.size(), last.batches[b].vertices.size());
    for (size_t v = 0; v < first.batches[b].vertices.size(); ++v) {
      const prerender::MeshVertex &p = first.batches[b].vertices[v], &q = last.batches[b].vertices[v];
      worst = std::max({worst, glm::length(p.position - q.position), glm::length(p.normal - q.normal)});
      moved = std::max(moved, glm::length(p.position - rest.batches[b].vertices[v].position));
    }
  }
  EXPECT_LE(worst, 1e-5f);
  EXPECT_GT(moved, 0.05f) << "the walk's first frame is not the rest pose";
}

TEST(DemoCharacter, BytesAreIdenticalAcrossCalls) {
  std::string first = prerender::demo_character_gltf();
  EXPECT_FALSE(first.empty());
  EXPECT_EQ(first, prerender::demo_character_gltf());
}

// kDemoCharacterSpriteWidth x Height is what demo_models.h's props get: the smallest even size that
// holds every facing of 8 with 2 px to spare round the origin at the image centre, here for every pose.
TEST(DemoCharacter, SpriteSizeJustFitsEveryFacingOfTheWalk) {
  Loaded c;
  double half_w = 0.0, half_h = 0.0;
  for (double t : sample_times()) {
    PosedModel posed = c.at(t);
    for (double facing : prerender::evenly_spaced_facings(8)) {
      prerender::SpriteCamera camera{.angle_deg = prerender::kDemoViewAngleDeg,
                                     .facing_deg = facing,
                                     .pixels_per_unit = prerender::kDemoPixelsPerUnit,
                                     .origin_x = 0.0,
                                     .origin_y = 0.0};
      for (const prerender::DrawBatch& b : posed.batches)
        for (const prerender::MeshVertex& v : b.vertices) {
          glm::dvec2 p = prerender::world_to_image(camera, prerender::model_to_world(camera, glm::dvec3(v.position)));
          half_w = std::max(half_w, std::abs(p.x));
          half_h = std::max(half_h, std::abs(p.y));
        }
    }
  }
  std::printf("walk, 8 facings: %.2f x %.2f px round the origin\n", 2.0 * half_w, 2.0 * half_h);
  EXPECT_EQ(prerender::kDemoCharacterSpriteWidth, 2 * uint32_t(std::ceil(half_w + 2.0)));
  EXPECT_EQ(prerender::kDemoCharacterSpriteHeight, 2 * uint32_t(std::ceil(half_h + 2.0)));
}

}  // namespace
}  // namespace relume::test
