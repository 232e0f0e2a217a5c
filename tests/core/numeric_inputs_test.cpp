// Non-finite, out-of-range, subnormal and negative numbers in every input format (issue 11): each is
// refused with a message naming the file and the field, or, where the value is valid, read as it is.
// The scene format's own cases live in tests/scene (SceneJson.*); glTF accessors here.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "engine/scene/paper_map.h"
#include "engine/sprite/paper_sprite.h"
#include "engine/sprite/sprite_meta.h"
#include "prerender/model/model.h"
#include "tests/error_of.h"
#include "tests/temp_dir.h"

namespace relume {
namespace {

namespace fs = std::filesystem;
const fs::path kShared = RELUME_SHARED_DIR;

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "the base text lacks " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

using test::error_of;

// The paper's sprite.yaml: YAML spells infinity and NaN (.inf, .nan), and 1e999 overflows to infinity.
TEST(NumericInputs, PaperSpriteYamlRefusesNonFiniteAndNonPositiveNumbersNamingTheField) {
  const std::string base = read_text(kShared / "seed-assets/sprites/tiles/grass01/flat/sprite.yaml");
  auto message = [&](const std::string& from, const std::string& to) {
    return error_of([&] { sprite::parse_paper_sprite_yaml(replaced(base, from, to), "tile/sprite.yaml"); });
  };
  for (const char* bad : {".nan", ".inf", "-.inf", "1e999", "-45.44", "0"})
    EXPECT_EQ(message("offsetScale: 45.439999", std::string("offsetScale: ") + bad).rfind("tile/sprite.yaml: sprite.offsetScale", 0), 0u)
        << bad;
  for (const char* bad : {".nan", ".inf", "1e999"}) {
    EXPECT_EQ(message("verticalAngle: 30.000000", std::string("verticalAngle: ") + bad).rfind("tile/sprite.yaml: sprite.verticalAngle", 0), 0u)
        << bad;
    EXPECT_EQ(message("  min:\n    - -1.469694", std::string("  min:\n    - ") + bad).rfind("tile/sprite.yaml: sprite.posExtents.min", 0), 0u)
        << bad;
  }
  EXPECT_EQ(message("  - 128\n", "  - -128\n").rfind("tile/sprite.yaml: sprite.size", 0), 0u);
  EXPECT_EQ(message("- zRotation: 0.000000", "- zRotation: .nan").rfind("tile/sprite.yaml: images[0].zRotation", 0), 0u);
  // A subnormal scale is a number like any other: read as it is.
  EXPECT_EQ(message("offsetScale: 45.439999", "offsetScale: 4.9e-324"), "(no error)");
}

TEST(NumericInputs, PaperMapRefusesNonWholeAndNegativeNumbersNamingTheField) {
  const std::string base = read_text(kShared / "seed-assets/maps/testMap.yaml");
  auto message = [&](const std::string& from, const std::string& to) {
    return error_of([&] { scene::parse_paper_map_yaml(replaced(base, from, to), "maps/testMap.yaml"); });
  };
  for (const char* bad : {"-6", ".nan", ".inf", "1e999", "6.5"})
    EXPECT_EQ(message("width:  6", std::string("width: ") + bad).rfind("maps/testMap.yaml: meta.width", 0), 0u) << bad;
  for (const char* bad : {"-1", ".nan", "1e999", "0.5"})
    EXPECT_EQ(message("  - - [0]", std::string("  - - [") + bad + "]").rfind("maps/testMap.yaml: rows[0][0][0]", 0), 0u) << bad;
}

// sprite.json took a negative or zero view.pixels_per_unit (a scale: model units to world px) until this test.
TEST(NumericInputs, SpriteJsonRefusesOutOfRangeNumbersNamingTheField) {
  sprite::SpriteMeta meta;
  meta.source = "box.glb";
  meta.view_angle_deg = 30.0;
  meta.pixels_per_unit = 12.5;
  meta.width = 64, meta.height = 48;
  meta.origin = {32.0, 24.0};
  meta.box_min = {-10.0, -10.0, -10.0};
  meta.box_max = {10.0, 10.0, 10.0};
  meta.supersample = 1;
  meta.layers["diffuse"] = {"srgb8", 4, 8, 0.5, "1/255"};
  sprite::View view;
  view.layers["diffuse"] = {"diffuse_f000.png", {0, 0, 64, 48}};
  meta.views.push_back(view);
  const std::string base = sprite::to_json(meta);
  ASSERT_EQ(error_of([&] { sprite::parse_sprite_json(base, "s/sprite.json"); }), "(no error)") << base;
  auto message = [&](const std::string& from, const std::string& to) {
    return error_of([&] { sprite::parse_sprite_json(replaced(base, from, to), "s/sprite.json"); });
  };
  auto starts = [](const std::string& m, const std::string& prefix) { return m.rfind(prefix, 0) == 0 ? prefix : m; };
  EXPECT_EQ(starts(message("\"pixels_per_unit\": 12.5", "\"pixels_per_unit\": -12.5"), "s/sprite.json: view.pixels_per_unit"), "s/sprite.json: view.pixels_per_unit");
  EXPECT_EQ(starts(message("\"pixels_per_unit\": 12.5", "\"pixels_per_unit\": 0"), "s/sprite.json: view.pixels_per_unit"), "s/sprite.json: view.pixels_per_unit");
  EXPECT_EQ(message("\"angle_deg\": 30.0", "\"angle_deg\": 1e999"),
            "s/sprite.json: view.angle_deg: not JSON: a number outside the range of a double");
  EXPECT_EQ(starts(message("\"angle_deg\": 30.0", "\"angle_deg\": -30"), "s/sprite.json: view.angle_deg"), "s/sprite.json: view.angle_deg");
  EXPECT_EQ(starts(message("\"size\": [\n    64,", "\"size\": [\n    -64,"), "s/sprite.json: size"), "s/sprite.json: size");
  EXPECT_EQ(starts(message("\"size\": [\n    64,", "\"size\": [\n    64.5,"), "s/sprite.json: size"), "s/sprite.json: size");
  EXPECT_EQ(starts(message("\"origin\": [\n    32.0,", "\"origin\": [\n    NaN,"), "s/sprite.json: origin[0]: not JSON"),
            "s/sprite.json: origin[0]: not JSON");
  // A subnormal origin is a position like any other.
  EXPECT_EQ(message("\"origin\": [\n    32.0,", "\"origin\": [\n    4.9e-324,"), "(no error)");
}

// glTF: accessor data is binary, so NaN and infinity arrive as floats; JSON numbers past a double
// overflow in the parser. Subnormal positions are valid and load as they are.
TEST(NumericInputs, GltfRefusesNonFiniteAccessorsAndNodesNamingTheField) {
  test::TempDir tmp;
  auto write_triangle = [&](const std::string& name, float third_x, const std::string& node_extra) {
    float positions[9] = {0, 0, 0, 1, 0, 0, third_x, 1, 0};
    const uint16_t indices[4] = {0, 1, 2, 0};
    std::string data(reinterpret_cast<const char*>(positions), sizeof positions);
    data.append(reinterpret_cast<const char*>(indices), sizeof indices);
    std::ofstream(tmp.path / (name + ".bin"), std::ios::binary) << data;
    std::ofstream(tmp.path / (name + ".gltf"))
        << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
              "nodes": [{"mesh": 0)" << node_extra << R"(}],
              "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
              "buffers": [{"byteLength": 44, "uri": ")" << name << R"(.bin"}],
              "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
              "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]})";
    return tmp.path / (name + ".gltf");
  };
  auto message = [](const fs::path& file) { return error_of([&] { prerender::load_gltf(file)->pose(std::nullopt, 0.0); }); };
  for (float bad : {std::nanf(""), INFINITY, -INFINITY}) {
    const std::string m = message(write_triangle("bad", bad, ""));
    EXPECT_NE(m.find("bad.gltf: meshes[0].primitives[0].attributes.POSITION"), std::string::npos) << m;
  }
  {
    const std::string m = message(write_triangle("node", 1.0f, R"(, "translation": [1e999, 0, 0])"));
    EXPECT_NE(m.find("node.gltf"), std::string::npos) << m;
    EXPECT_NE(m, "(no error)");
  }
  {
    const std::string m = message(write_triangle("scale", 1.0f, R"(, "scale": [1e39, 1, 1])"));
    EXPECT_NE(m.find("scale.gltf: nodes[0].scale"), std::string::npos) << m;
  }
  EXPECT_EQ(message(write_triangle("subnormal", 1e-40f, "")), "(no error)");
}

}  // namespace
}  // namespace relume
