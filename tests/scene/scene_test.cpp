// The runtime's scene input on real data: every sprite and the map of the paper's own renderer
// (../shared/seed-assets, read in place), broken inputs written to temporary folders, and the JSON
// scene format's round trip, determinism, errors and precision.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include <unistd.h>

#include "engine/image/cpu_image.h"
#include "engine/scene/scene.h"
#include "engine/scene/seed_map.h"
#include "engine/scene/seed_sprite.h"
#include "engine/view/dimetric.h"

namespace fs = std::filesystem;
using namespace relume;
using namespace relume::scene;

namespace {

const fs::path kSeed = fs::path(RELUME_SHARED_DIR) / "seed-assets";

// A private temporary folder per test, removed afterwards.
struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() /
           ("relume-scene-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
            std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  fs::path write(const std::string& name, const std::string& text) const {
    fs::path p = path / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
};

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kFlatYaml =
    "\xEF\xBB\xBF%YAML 1.1\n---\nsprite:\n  verticalAngle: 30.000000\n  size:\n  - 128\n  - 96\n"
    "  offsetScale: 45.439999\n  posExtents:\n    min:\n    - -1.469694\n    - -1.469694\n    - -1.469694\n"
    "    max:\n    - 1.469694\n    - 1.469694\n    - 1.469694\nimages:\n- zRotation: 0.000000\n  layers:\n"
    "    diffuse: flat_diffuse_0.png\n    normal: flat_normal_0.png\n    offset: flat_offset_0.png\n";

// The world point (relative to the object origin) stored in one pixel of a facing's offset layer.
std::optional<glm::dvec3> decode_offset(const sprite::SpriteMeta& meta, const CpuImage& offset, uint32_t x, uint32_t y) {
  uint8_t rgb[3] = {offset.u8(x, y, 0), offset.u8(x, y, 1), offset.u8(x, y, 2)};
  if (rgb[0] == 0 && rgb[1] == 0 && rgb[2] == 0) return std::nullopt;  // background (README "Decoding")
  glm::dvec3 p;
  for (int i = 0; i < 3; ++i) p[i] = meta.box_min[i] + (meta.box_max[i] - meta.box_min[i]) * rgb[i] / 255.0;
  return p;
}

}  // namespace

// ---- seed sprites ---------------------------------------------------------------------------------

TEST(SeedSprite, EverySeedSpriteLoadsWithItsFacingsAndSizes) {
  std::map<std::string, sprite::SpriteMeta> loaded;
  for (const auto& entry : fs::recursive_directory_iterator(kSeed / "sprites"))
    if (entry.path().filename() == "sprite.yaml")
      loaded[fs::relative(entry.path().parent_path(), kSeed).generic_string()] = read_seed_sprite_yaml(entry.path());
  ASSERT_GE(loaded.size(), 30u);
  ASSERT_TRUE(loaded.count("sprites/player"));
  ASSERT_TRUE(loaded.count("sprites/lights/point"));
  for (const auto& [name, meta] : loaded) {
    SCOPED_TRACE(name);
    EXPECT_EQ(meta.view_angle_deg, 30.0);
    EXPECT_EQ(meta.origin[0], meta.width / 2.0);
    EXPECT_EQ(meta.origin[1], meta.height / 2.0);
    EXPECT_EQ(meta.layers.at("diffuse").encoding, "srgb8");
    EXPECT_EQ(meta.layers.at("normal").encoding, "rgb8");
    EXPECT_EQ(meta.layers.at("offset").encoding, "rgb8-box");
    for (const sprite::View& v : meta.views)
      for (const char* layer : {"diffuse", "normal", "offset"}) {
        const sprite::LayerImage& image = v.layers.at(layer);
        EXPECT_TRUE(fs::exists(kSeed / name / image.file)) << image.file;
        EXPECT_EQ(image.rect, (sprite::PixelRect{0, 0, meta.width, meta.height}));
      }
    if (name.starts_with("sprites/tiles/") || name.starts_with("sprites/test/tiles/")) {
      EXPECT_EQ(meta.width, 128u);
      EXPECT_EQ(meta.height, 96u);
      EXPECT_NEAR(meta.pixels_per_unit, 45.44, 1e-5);
      EXPECT_EQ(meta.views.size(), 1u);
    }
  }
  const sprite::SpriteMeta& player = loaded.at("sprites/player");
  EXPECT_EQ(player.width, 160u);
  EXPECT_EQ(player.height, 128u);
  ASSERT_EQ(player.views.size(), 36u);
  for (std::size_t i = 0; i < 36; ++i) EXPECT_EQ(player.views[i].facing_deg, 10.0 * double(i));
  EXPECT_EQ(player.views[9].layers.at("normal").file, "testModel_normal_90.png");
  EXPECT_NEAR(player.box_min[0], -6.909442 * 10.4, 1e-9);
  EXPECT_NEAR(player.box_max[2], 6.909442 * 10.4, 1e-9);
  const sprite::SpriteMeta& light = loaded.at("sprites/lights/point");
  EXPECT_EQ(light.width, 32u);
  EXPECT_EQ(light.height, 32u);
  EXPECT_EQ(light.views.size(), 1u);
  EXPECT_NEAR(light.pixels_per_unit, 11.36, 1e-5);
}

TEST(SeedSprite, ByteOrderMarkAndYamlDirectiveAreAccepted) {
  sprite::SpriteMeta with = parse_seed_sprite_yaml(kFlatYaml, "flat/sprite.yaml");
  sprite::SpriteMeta without = parse_seed_sprite_yaml(std::string(kFlatYaml).substr(3 + 10), "flat/sprite.yaml");
  EXPECT_EQ(to_json(with), to_json(without));
  EXPECT_EQ(with.views.at(0).layers.at("offset").file, "flat_offset_0.png");
  EXPECT_NEAR(with.box_max[1], 45.439999 * 1.469694, 1e-12);
}

TEST(SeedSprite, FlatTilePixelDecodesToItsTopFace) {
  fs::path folder = kSeed / "sprites/tiles/grass01/flat";
  sprite::SpriteMeta meta = read_sprite_folder(folder);
  CpuImage offset = read_png_file(folder / meta.views.at(0).layers.at("offset").file);
  ASSERT_EQ(offset.width, meta.width);
  double top = kSeedTileTopWorld;  // 0.4 model units * 45.44
  double code = (meta.box_max[2] - meta.box_min[2]) / 255.0;
  for (auto [x, y] : {std::pair{64u, 40u}, std::pair{40u, 40u}, std::pair{90u, 30u}}) {
    SCOPED_TRACE(std::to_string(x) + "," + std::to_string(y));
    std::optional<glm::dvec3> p = decode_offset(meta, offset, x, y);
    ASSERT_TRUE(p);
    EXPECT_NEAR(p->z, top, code);
    // DESIGN.md: the pixel (c, r) holds the point whose projection is (c + 0.5 - w/2, h/2 - r - 0.5).
    glm::dvec2 s = view::project(meta.view_angle_deg, *p);
    EXPECT_NEAR(meta.origin[0] + s.x, x + 0.5, 1.0);
    EXPECT_NEAR(meta.origin[1] - s.y, y + 0.5, 1.0);
  }
  EXPECT_FALSE(decode_offset(meta, offset, 0, 0));  // a corner of the quad is background
}

TEST(SeedSprite, AdjacentFlatTilesTopFacesMeetWithoutGaps) {
  // The decoded top face reaches at least half a cell from the origin along X and Y (within one pixel of
  // sampling and encoding), so tiles one cell apart touch or overlap.
  fs::path folder = kSeed / "sprites/tiles/grass01/flat";
  sprite::SpriteMeta meta = read_sprite_folder(folder);
  CpuImage offset = read_png_file(folder / meta.views.at(0).layers.at("offset").file);
  glm::dvec2 lo{1e9}, hi{-1e9};
  for (uint32_t y = 0; y < offset.height; ++y)
    for (uint32_t x = 0; x < offset.width; ++x)
      if (auto p = decode_offset(meta, offset, x, y); p && std::abs(p->z - kSeedTileTopWorld) < 1.0) {
        lo = glm::min(lo, glm::dvec2(*p));
        hi = glm::max(hi, glm::dvec2(*p));
      }
  for (int a = 0; a < 2; ++a) {
    EXPECT_LE(lo[a], -kSeedCellWorld / 2.0 + 1.0) << a;
    EXPECT_GE(hi[a], kSeedCellWorld / 2.0 - 1.0) << a;
    EXPECT_LE(hi[a] - lo[a], 2.0 * 45.44 + 1.0) << a;  // and no larger than the model
  }
}

TEST(SeedSprite, FolderPrefersSpriteJsonOverSpriteYaml) {
  TempDir tmp;
  tmp.write("s/sprite.yaml", kFlatYaml);
  EXPECT_EQ(read_sprite_folder(tmp.path / "s").generator, "awesome2D pre-renderer (sprite.yaml)");
  sprite::SpriteMeta ours = parse_seed_sprite_yaml(kFlatYaml, "x");
  ours.generator = "relume 0.1.0";
  tmp.write("s/sprite.json", sprite::to_json(ours));
  EXPECT_EQ(read_sprite_folder(tmp.path / "s").generator, "relume 0.1.0");
  EXPECT_NE(error_of([&] { read_sprite_folder(tmp.path / "empty"); }).find("neither sprite.json nor sprite.yaml"),
            std::string::npos);
}

TEST(SeedSprite, ErrorsNameTheFileAndTheField) {
  TempDir tmp;
  auto broken = [&](const std::string& from, const std::string& to) {
    std::string text = kFlatYaml;
    std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    fs::path file = tmp.write("player/sprite.yaml", text);
    return error_of([&] { read_seed_sprite_yaml(file); });
  };
  std::string file = (tmp.path / "player/sprite.yaml").string();
  EXPECT_EQ(broken("  size:\n  - 128\n  - 96\n", ""), file + ": sprite.size: missing");
  EXPECT_EQ(broken("  size:\n  - 128\n  - 96\n", "  size: 128\n"), file + ": sprite.size: expected [w, h]");
  EXPECT_EQ(broken("offsetScale: 45.439999", "offsetScale: big"),
            file + ": sprite.offsetScale: expected a number, got 'big'");
  EXPECT_EQ(broken("- 96\n", "- 96.5\n"), file + ": sprite.size[1]: expected a whole number of pixels >= 1");
  EXPECT_EQ(broken("    normal: flat_normal_0.png\n", ""), file + ": images[0].layers.normal: missing");
  EXPECT_EQ(broken("    - 1.469694\n    - 1.469694\n    - 1.469694\n", "    - 1.469694\n"),
            file + ": sprite.posExtents.max: expected [x, y, z]");
  std::string not_yaml = broken("images:\n", "images: [\n");
  EXPECT_EQ(not_yaml.rfind(file + ": line ", 0), 0u) << not_yaml;
  EXPECT_NE(not_yaml.find("not YAML"), std::string::npos) << not_yaml;
  EXPECT_EQ(error_of([&] { read_seed_sprite_yaml(tmp.path / "none.yaml"); }),
            (tmp.path / "none.yaml").string() + ": (file): cannot be opened");
}

// ---- the paper's map --------------------------------------------------------------------------------

TEST(SeedMap, TestMapLoadsWithItsStacks) {
  SeedMap map = read_seed_map_yaml(kSeed / "maps/testMap.yaml");
  EXPECT_EQ(map.width, 6u);
  EXPECT_EQ(map.height, 12u);
  ASSERT_EQ(map.tiles.size(), 11u);
  EXPECT_EQ(map.tiles[0], "sprites/tiles/grass01/flat");
  EXPECT_EQ(map.tiles[10], "sprites/tiles/spacestation-03-se/flat");
  ASSERT_EQ(map.cells.size(), 12u);
  EXPECT_EQ(map.cells[4][4], (std::vector<uint32_t>{0, 6, 6, 9}));
  EXPECT_EQ(map.cells[5][5], (std::vector<uint32_t>{0, 1}));
  EXPECT_EQ(map.cells[2][3], (std::vector<uint32_t>{4}));
  std::size_t total = 0;
  for (const auto& row : map.cells) {
    ASSERT_EQ(row.size(), 6u);
    for (const auto& stack : row) total += stack.size();
  }
  EXPECT_EQ(map.placed.size(), total);
  for (const std::string& tile : map.tiles) EXPECT_NO_THROW(read_sprite_folder(kSeed / tile)) << tile;
  // A stacked tile sits one tile height above the one below it.
  for (const PlacedTile& t : map.placed)
    if (t.column == 4 && t.row == 4 && t.level == 3) {
      EXPECT_EQ(t.sprite, 9u);
      EXPECT_NEAR(t.position.z, 3 * 36.352, 1e-9);
    }
}

TEST(SeedMap, StaggeredLayoutSteps64By32ScreenPixels) {
  SeedMap map = read_seed_map_yaml(kSeed / "maps/testMap.yaml");
  auto screen = [](uint32_t c, uint32_t r, uint32_t l = 0) { return view::project(30.0, seed_cell_position(c, r, l)); };
  for (uint32_t r = 0; r < map.height; ++r)
    for (uint32_t c = 0; c < map.width; ++c) {
      glm::dvec2 s = screen(c, r);
      EXPECT_NEAR(s.x, 128.0 * c + 64.0 * (r % 2), 1e-9);
      EXPECT_NEAR(s.y, 32.0 * r, 1e-9);
      // Diagonal neighbours (the next row, half a cell to either side) are one cell apart on one world axis.
      if (r + 1 < map.height) {
        uint32_t right = c + r % 2;  // the upper-right neighbour's column
        if (right < map.width) {
          glm::dvec2 d = screen(right, r + 1) - s;
          EXPECT_NEAR(d.x, 64.0, 1e-9);
          EXPECT_NEAR(d.y, 32.0, 1e-9);
          glm::dvec3 w = seed_cell_position(right, r + 1, 0) - seed_cell_position(c, r, 0);
          EXPECT_NEAR(w.x, 0.0, 1e-9);
          EXPECT_NEAR(w.y, kSeedCellWorld, 1e-9);
        }
        if (right >= 1 && right - 1 < map.width) {
          glm::dvec2 d = screen(right - 1, r + 1) - s;
          EXPECT_NEAR(d.x, -64.0, 1e-9);
          EXPECT_NEAR(d.y, 32.0, 1e-9);
          glm::dvec3 w = seed_cell_position(right - 1, r + 1, 0) - seed_cell_position(c, r, 0);
          EXPECT_NEAR(w.x, -kSeedCellWorld, 1e-9);
          EXPECT_NEAR(w.y, 0.0, 1e-9);
        }
      }
    }
  EXPECT_NEAR(screen(0, 0, 1).y, 36.352 * std::cos(M_PI / 6.0), 1e-9);
  // Draw order: rows from the top of the screen down, columns left to right, levels bottom up.
  for (std::size_t i = 1; i < map.placed.size(); ++i) {
    const PlacedTile &a = map.placed[i - 1], &b = map.placed[i];
    glm::dvec2 sa = view::project(30.0, a.position - glm::dvec3(0, 0, a.position.z));
    glm::dvec2 sb = view::project(30.0, b.position - glm::dvec3(0, 0, b.position.z));
    if (a.row == b.row && a.column == b.column) {
      EXPECT_EQ(b.level, a.level + 1);
      EXPECT_GT(b.position.z, a.position.z);
    } else if (a.row == b.row) {
      EXPECT_EQ(b.column, a.column + 1);
      EXPECT_GT(sb.x, sa.x);
    } else {
      EXPECT_EQ(b.row + 1, a.row);
      EXPECT_LT(sb.y, sa.y);
    }
    EXPECT_EQ(b.position, seed_cell_position(b.column, b.row, b.level));
  }
}

TEST(SeedMap, ErrorsNameTheFileAndTheField) {
  std::string good = "meta:\n  formatVersion: 0\n  width: 2\n  height: 1\ntiles:\n  - a\nrows:\n  - - [0]\n    - [0, 0]\n";
  EXPECT_EQ(parse_seed_map_yaml(good, "m.yaml").placed.size(), 3u);
  EXPECT_EQ(error_of([&] { parse_seed_map_yaml("meta:\n  width: 2\n  height: 1\ntiles: [a]\nrows: [[[0], [0, 1]]]\n", "m.yaml"); }),
            "m.yaml: rows[0][1][1]: out of range [0, 0]");
  EXPECT_EQ(error_of([&] { parse_seed_map_yaml("meta:\n  width: 2\n  height: 2\ntiles: [a]\nrows: [[[0], [0]]]\n", "m.yaml"); }),
            "m.yaml: rows: has 1 rows, meta.height says 2");
  EXPECT_EQ(error_of([&] { parse_seed_map_yaml("meta:\n  width: two\n", "m.yaml"); }),
            "m.yaml: meta.width: expected a whole number, got 'two'");
  EXPECT_EQ(error_of([&] { parse_seed_map_yaml("meta:\n  width: 1\n  height: 1\ntiles: [a]\nrows: [[[x]]]\n", "m.yaml"); }),
            "m.yaml: rows[0][0][0]: expected a whole number, got 'x'");
  EXPECT_EQ(error_of([&] { parse_seed_map_yaml("meta: {width: 1, height: 1}\nrows: []\n", "m.yaml"); }),
            "m.yaml: tiles: expected a list of sprite folders");
  EXPECT_NE(error_of([&] { parse_seed_map_yaml("meta: [\n", "m.yaml"); }).find("m.yaml: line "), std::string::npos);
}

// ---- the JSON scene format ----------------------------------------------------------------------------

namespace {

Scene sample_scene() {
  Scene s;
  s.view = {45.0, 1e6 + 0.1, -2e6 / 3.0, 1.25};
  s.output = {1920, 1080};
  s.sprites = {{"tile", "../shared/seed-assets/sprites/tiles/grass01/flat"}, {"player", "sprites/player"}};
  s.objects.push_back({"tile", {1e6 + 1.0 / 3.0, -1e6 - 0.1, 1234567.890123456}, 0.0, std::nullopt});
  s.objects.push_back({"player", {0.1, 0.2, 0.3}, 95.5, ClipBox{{-45.5, -45.5, -22.2}, {45.5, 45.5, 22.2}}});
  s.lights.ambient = {0.1, 0.1, 0.1};
  s.lights.directional.push_back({{1.0, 0.0, 0.8}, {0.75, 0.75, 0.94}});
  s.lights.point.push_back({{40.0, 200.0, 70.0}, {1.0, 0.0, 0.0}, Falloff::paper_linear, 0.01, std::nullopt});
  s.lights.point.push_back({{1e6, 1e6, 70.0}, {1.0, 1.0, 0.0}, Falloff::inverse_square, 1e-4, 512.0});
  s.lights.spot.push_back({{0.0, 0.0, 300.0}, {0.0, 0.0, -1.0}, {2.0, 2.0, 2.0}, Falloff::paper_squared, 1.1, 800.0, 15.0, 25.0});
  s.lighting = {LightingModel::extended, 1.5, Tonemap::aces};
  return s;
}

}  // namespace

TEST(SceneJson, RoundTripIsExactAndDeterministic) {
  Scene s = sample_scene();
  std::string text = to_json(s);
  Scene back = parse_scene_json(text, "scene.json");
  EXPECT_EQ(back, s);
  EXPECT_EQ(to_json(back), text);
  EXPECT_EQ(to_json(sample_scene()), text);
  // 10^6 px from the origin every bit of the double survives.
  EXPECT_EQ(back.objects[0].position.x, 1e6 + 1.0 / 3.0);
  EXPECT_EQ(back.objects[0].position.z, 1234567.890123456);
  EXPECT_EQ(back.view.center_y, -2e6 / 3.0);
  EXPECT_EQ(text.rfind("{\n  \"format\": \"relume-scene\",\n  \"version\": 1,\n  \"view\"", 0), 0u) << text.substr(0, 80);

  TempDir tmp;
  write_scene_json(s, tmp.path / "scene.json");
  EXPECT_EQ(read_scene_json(tmp.path / "scene.json"), s);
  EXPECT_EQ(sprite_folder(tmp.path / "scene.json", s.sprites[1]), tmp.path / "sprites/player");
}

TEST(SceneJson, OptionalSectionsTakeDefaults) {
  Scene s = parse_scene_json(R"({"format": "relume-scene", "version": 1, "sprites": [], "objects": []})", "s.json");
  EXPECT_EQ(s, Scene{});
  EXPECT_EQ(s.lighting.model, LightingModel::paper);
  EXPECT_EQ(s.view.angle_deg, 30.0);
}

TEST(SceneJson, ErrorsNameTheFileAndTheJsonPath) {
  std::string base = to_json(sample_scene());
  auto broken = [&](const std::string& from, const std::string& to) {
    std::string text = base;
    std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    return error_of([&] { parse_scene_json(text, "scene.json"); });
  };
  EXPECT_EQ(broken("\"sprite\": \"player\"", "\"sprite\": \"tree\""), "scene.json: objects[1].sprite: no sprite named \"tree\"");
  EXPECT_EQ(broken("\"version\": 1", "\"version\": 2"), "scene.json: version: only version 1 is known");
  EXPECT_EQ(broken("\"format\": \"relume-scene\"", "\"format\": \"relume-sprite\""),
            "scene.json: format: expected \"relume-scene\"");
  EXPECT_EQ(broken("\"rotation_deg\": 95.5", "\"rotation_deg\": \"95.5\""), "scene.json: objects[1].rotation_deg: expected a number");
  EXPECT_EQ(broken("\"rotation_deg\": 95.5", "\"rotaton_deg\": 95.5"), "scene.json: objects[1].rotaton_deg: unknown key");
  EXPECT_EQ(broken("\"falloff\": \"paper-linear\"", "\"falloff\": \"linear\""),
            "scene.json: lights.point[0].falloff: expected one of \"paper-linear\", \"paper-squared\", \"inverse-square\"");
  EXPECT_EQ(broken("\"range\": 512.0", "\"range\": -1"), "scene.json: lights.point[1].range: expected a number > 0");
  EXPECT_EQ(broken("\"tonemap\": \"aces\"", "\"tonemap\": \"filmic\""),
            "scene.json: lighting.tonemap: expected one of \"none\", \"reinhard\", \"aces\"");
  EXPECT_EQ(broken("\"name\": \"player\"", "\"name\": \"tile\""), "scene.json: sprites[1].name: \"tile\" is named twice");
  EXPECT_EQ(broken("\"width\": 1920", "\"width\": 0"), "scene.json: output.width: expected a whole number in [1, 65536]");
  EXPECT_EQ(broken("\"zoom\": 1.25", "\"zoom\": 0"), "scene.json: view.zoom: expected a number > 0");
  EXPECT_EQ(error_of([] { parse_scene_json("{\"format\": ", "scene.json"); }).rfind("scene.json: (document): not JSON", 0), 0u);
  // inverse-square without a range reaches every pixel: refused.
  Scene no_range = sample_scene();
  no_range.lights.point[1].range.reset();
  EXPECT_EQ(error_of([&] { parse_scene_json(to_json(no_range), "scene.json"); }),
            "scene.json: lights.point[1].range: required for \"inverse-square\"");
}

TEST(SceneJson, PositionPrecisionHoldsAtAMillionPixels) {
  Scene s;
  s.sprites = {{"a", "a"}};
  for (int i = 0; i < 1000; ++i) {
    double x = 1e6 + i * 0.001 + 1e-7, y = -1e6 - i / 7.0, z = std::nextafter(1e6, 2e6) + i;
    s.objects.push_back({"a", {x, y, z}, i * 0.37, std::nullopt});
  }
  Scene back = parse_scene_json(to_json(s), "s.json");
  ASSERT_EQ(back.objects.size(), s.objects.size());
  for (std::size_t i = 0; i < s.objects.size(); ++i) EXPECT_EQ(back.objects[i].position, s.objects[i].position) << i;
}

TEST(SceneJson, ThePapersMapBecomesAScene) {
  SeedMap map = read_seed_map_yaml(kSeed / "maps/testMap.yaml");
  SeedSceneOptions options;
  options.seed_assets = kSeed.string();
  options.point_lights = 8;
  options.directional_lights = 4;
  options.cell_clip_boxes = true;
  Scene s = scene_from_seed_map(map, options);
  ASSERT_EQ(s.sprites.size(), map.tiles.size());
  ASSERT_EQ(s.objects.size(), map.placed.size());
  EXPECT_EQ(s.lights.directional.size(), 4u);
  EXPECT_EQ(s.lights.point.size(), 8u);
  EXPECT_EQ(s.lights.point[0].position, glm::dvec3(40.0, 200.0, 70.0));
  EXPECT_EQ(s.output, (SceneOutput{1024, 768}));
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    EXPECT_EQ(s.objects[i].sprite, map.tiles[map.placed[i].sprite]);
    EXPECT_EQ(s.objects[i].position, map.placed[i].position);
    ASSERT_TRUE(s.objects[i].clip_box);
  }
  // Every sprite resolves against the scene file and loads.
  fs::path scene_file = "/nonexistent/scene.json";
  for (const SceneSprite& sp : s.sprites) EXPECT_NO_THROW(read_sprite_folder(sprite_folder(scene_file, sp))) << sp.path;
  // The view centre projects to the middle of the cells' screen rectangle: x 0..704, y 0..352.
  glm::dvec2 c = view::project(30.0, {s.view.center_x, s.view.center_y, 0.0});
  EXPECT_NEAR(c.x, (0.0 + 128.0 * 5 + 64.0) / 2.0, 1e-9);
  EXPECT_NEAR(c.y, 32.0 * 11 / 2.0, 1e-9);
  EXPECT_EQ(parse_scene_json(to_json(s), "s.json"), s);
  // The default relative path is from a scene beside the repository checkout (main/) to ../shared.
  EXPECT_EQ(scene_from_seed_map(map).sprites[0].path, "../shared/seed-assets/sprites/tiles/grass01/flat");
}
