// The runtime's scene input on real data: every sprite and the map of the paper's own renderer
// (../shared/seed-assets, read in place), broken inputs written to temporary folders, and the JSON
// scene format's round trip, determinism, errors and precision.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include <sys/stat.h>
#include <unistd.h>

#include <glm/geometric.hpp>

#include "engine/image/cpu_image.h"
#include "engine/scene/paper_map.h"
#include "engine/scene/scene.h"
#include "engine/scene/scene_lights.h"
#include "engine/sprite/paper_sprite.h"
#include "engine/view/dimetric.h"
#include "tests/error_of.h"
#include "tests/sanitize/slowdown.h"

namespace fs = std::filesystem;
using namespace relume;
using namespace relume::scene;
using namespace relume::sprite;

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

using test::error_of;

// `text` with its first `from` replaced by `to` (the edit must find its target).
std::string edited(std::string text, const std::string& from, const std::string& to) {
  std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

const char* kFlatYaml =
    "\xEF\xBB\xBF%YAML 1.1\n---\nsprite:\n  verticalAngle: 30.000000\n  size:\n  - 128\n  - 96\n"
    "  offsetScale: 45.439999\n  posExtents:\n    min:\n    - -1.469694\n    - -1.469694\n    - -1.469694\n"
    "    max:\n    - 1.469694\n    - 1.469694\n    - 1.469694\nimages:\n- zRotation: 0.000000\n  layers:\n"
    "    diffuse: flat_diffuse_0.png\n    normal: flat_normal_0.png\n    offset: flat_offset_0.png\n";

// The world point (relative to the object origin) stored in one pixel of a facing's offset layer.
std::optional<glm::dvec3> decode_offset(const sprite::SpriteMeta& meta, const CpuImage& offset, uint32_t x,
                                        uint32_t y) {
  uint8_t rgb[3] = {offset.u8(x, y, 0), offset.u8(x, y, 1), offset.u8(x, y, 2)};
  if (rgb[0] == 0 && rgb[1] == 0 && rgb[2] == 0) return std::nullopt;  // background (README "Decoding")
  glm::dvec3 p;
  for (int i = 0; i < 3; ++i) p[i] = meta.box_min[i] + (meta.box_max[i] - meta.box_min[i]) * rgb[i] / 255.0;
  return p;
}

}  // namespace

// ---- seed sprites ---------------------------------------------------------------------------------

TEST(PaperSprite, EverySeedSpriteLoadsWithItsFacingsAndSizes) {
  std::map<std::string, sprite::SpriteMeta> loaded;
  for (const auto& entry : fs::recursive_directory_iterator(kSeed / "sprites"))
    if (entry.path().filename() == "sprite.yaml")
      loaded[fs::relative(entry.path().parent_path(), kSeed).generic_string()] = read_paper_sprite_yaml(entry.path());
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

TEST(PaperSprite, ByteOrderMarkAndYamlDirectiveAreAccepted) {
  sprite::SpriteMeta with = parse_paper_sprite_yaml(kFlatYaml, "flat/sprite.yaml");
  sprite::SpriteMeta without = parse_paper_sprite_yaml(std::string(kFlatYaml).substr(3 + 10), "flat/sprite.yaml");
  EXPECT_EQ(to_json(with), to_json(without));
  EXPECT_EQ(with.views.at(0).layers.at("offset").file, "flat_offset_0.png");
  EXPECT_NEAR(with.box_max[1], 45.439999 * 1.469694, 1e-12);
}

TEST(PaperSprite, FlatTilePixelDecodesToItsTopFace) {
  fs::path folder = kSeed / "sprites/tiles/grass01/flat";
  sprite::SpriteMeta meta = read_sprite_folder(folder);
  CpuImage offset = read_png_file(folder / meta.views.at(0).layers.at("offset").file);
  ASSERT_EQ(offset.width, meta.width);
  double top = kPaperTileTopWorld;  // 0.4 model units * 45.44
  double code = (meta.box_max[2] - meta.box_min[2]) / 255.0;
  for (auto [x, y] : {std::pair{64u, 40u}, std::pair{40u, 40u}, std::pair{90u, 30u}}) {
    SCOPED_TRACE(std::to_string(x) + "," + std::to_string(y));
    std::optional<glm::dvec3> p = decode_offset(meta, offset, x, y);
    ASSERT_TRUE(p);
    EXPECT_NEAR(p->z, top, code);
    // docs/CONVENTIONS.md: the pixel (c, r) holds the point whose projection is
    // (c + 0.5 - w/2, h/2 - r - 0.5).
    glm::dvec2 s = view::project(meta.view_angle_deg, *p);
    EXPECT_NEAR(meta.origin[0] + s.x, x + 0.5, 1.0);
    EXPECT_NEAR(meta.origin[1] - s.y, y + 0.5, 1.0);
  }
  EXPECT_FALSE(decode_offset(meta, offset, 0, 0));  // a corner of the quad is background
}

TEST(PaperSprite, AdjacentFlatTilesTopFacesMeetWithoutGaps) {
  // The decoded top face reaches at least half a cell from the origin along X and Y (within one pixel of
  // sampling and encoding), so tiles one cell apart touch or overlap.
  fs::path folder = kSeed / "sprites/tiles/grass01/flat";
  sprite::SpriteMeta meta = read_sprite_folder(folder);
  CpuImage offset = read_png_file(folder / meta.views.at(0).layers.at("offset").file);
  glm::dvec2 lo{1e9}, hi{-1e9};
  for (uint32_t y = 0; y < offset.height; ++y)
    for (uint32_t x = 0; x < offset.width; ++x)
      if (auto p = decode_offset(meta, offset, x, y); p && std::abs(p->z - kPaperTileTopWorld) < 1.0) {
        lo = glm::min(lo, glm::dvec2(*p));
        hi = glm::max(hi, glm::dvec2(*p));
      }
  for (int a = 0; a < 2; ++a) {
    EXPECT_LE(lo[a], -kPaperCellWorld / 2.0 + 1.0) << a;
    EXPECT_GE(hi[a], kPaperCellWorld / 2.0 - 1.0) << a;
    EXPECT_LE(hi[a] - lo[a], 2.0 * 45.44 + 1.0) << a;  // and no larger than the model
  }
}

TEST(PaperSprite, FolderPrefersSpriteJsonOverSpriteYaml) {
  TempDir tmp;
  tmp.write("s/sprite.yaml", kFlatYaml);
  EXPECT_EQ(read_sprite_folder(tmp.path / "s").generator, "awesome2D pre-renderer (sprite.yaml)");
  sprite::SpriteMeta ours = parse_paper_sprite_yaml(kFlatYaml, "x");
  ours.generator = "relume 0.1.0";
  tmp.write("s/sprite.json", sprite::to_json(ours));
  EXPECT_EQ(read_sprite_folder(tmp.path / "s").generator, "relume 0.1.0");
  EXPECT_NE(error_of([&] { read_sprite_folder(tmp.path / "empty"); }).find("neither sprite.json nor sprite.yaml"),
            std::string::npos);
}

TEST(PaperSprite, ErrorsNameTheFileAndTheField) {
  TempDir tmp;
  auto broken = [&](const std::string& from, const std::string& to) {
    fs::path file = tmp.write("player/sprite.yaml", edited(kFlatYaml, from, to));
    return error_of([&] { read_paper_sprite_yaml(file); });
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
  EXPECT_EQ(error_of([&] { read_paper_sprite_yaml(tmp.path / "none.yaml"); }),
            (tmp.path / "none.yaml").string() + ": (file): cannot be opened");
  // A key twice: yaml-cpp would keep the first silently.
  EXPECT_EQ(broken("    normal: flat_normal_0.png\n", "    normal: flat_normal_0.png\n    normal: other.png\n"),
            file + ": images[0].layers.normal: appears twice in this mapping");
  EXPECT_EQ(broken("  offsetScale: 45.439999\n", "  offsetScale: 45.439999\n  offsetScale: 1\n"),
            file + ": sprite.offsetScale: appears twice in this mapping");
  // Layer files stay inside the sprite's folder, as sprite.json's do.
  // ... and are UTF-8, as sprite.json must be (a fuzzer found names that could not be written back).
  for (const char* outside : {"../../etc/passwd", "/etc/passwd", "sub/../../x.png", "..", "flat\xff.png", "\xc0\xaf.png"})
    EXPECT_EQ(broken("    normal: flat_normal_0.png\n", std::string("    normal: ") + outside + "\n"),
              file + ": images[0].layers.normal: must be a file inside the sprite folder")
        << outside;
}

// ---- the paper's map --------------------------------------------------------------------------------

TEST(PaperMap, TestMapLoadsWithItsStacks) {
  PaperMap map = read_paper_map_yaml(kSeed / "maps/testMap.yaml");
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

TEST(PaperMap, StaggeredLayoutSteps64By32ScreenPixels) {
  PaperMap map = read_paper_map_yaml(kSeed / "maps/testMap.yaml");
  auto screen = [](uint32_t c, uint32_t r, uint32_t l = 0) {
    return view::project(30.0, paper_cell_position(c, r, l));
  };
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
          glm::dvec3 w = paper_cell_position(right, r + 1, 0) - paper_cell_position(c, r, 0);
          EXPECT_NEAR(w.x, 0.0, 1e-9);
          EXPECT_NEAR(w.y, kPaperCellWorld, 1e-9);
        }
        if (right >= 1 && right - 1 < map.width) {
          glm::dvec2 d = screen(right - 1, r + 1) - s;
          EXPECT_NEAR(d.x, -64.0, 1e-9);
          EXPECT_NEAR(d.y, 32.0, 1e-9);
          glm::dvec3 w = paper_cell_position(right - 1, r + 1, 0) - paper_cell_position(c, r, 0);
          EXPECT_NEAR(w.x, -kPaperCellWorld, 1e-9);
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
    EXPECT_EQ(b.position, paper_cell_position(b.column, b.row, b.level));
  }
}

TEST(PaperMap, ErrorsNameTheFileAndTheField) {
  std::string good =
      "meta:\n  formatVersion: 0\n  width: 2\n  height: 1\ntiles:\n  - a\nrows:\n  - - [0]\n    - [0, 0]\n";
  EXPECT_EQ(parse_paper_map_yaml(good, "m.yaml").placed.size(), 3u);
  EXPECT_EQ(error_of([&] {
              parse_paper_map_yaml("meta:\n  width: 2\n  height: 1\ntiles: [a]\nrows: [[[0], [0, 1]]]\n", "m.yaml");
            }),
            "m.yaml: rows[0][1][1]: out of range [0, 0]");
  EXPECT_EQ(error_of([&] {
              parse_paper_map_yaml("meta:\n  width: 2\n  height: 2\ntiles: [a]\nrows: [[[0], [0]]]\n", "m.yaml");
            }),
            "m.yaml: rows: has 1 rows, meta.height says 2");
  EXPECT_EQ(error_of([&] { parse_paper_map_yaml("meta:\n  width: two\n", "m.yaml"); }),
            "m.yaml: meta.width: expected a whole number, got 'two'");
  EXPECT_EQ(
      error_of([&] { parse_paper_map_yaml("meta:\n  width: 1\n  height: 1\ntiles: [a]\nrows: [[[x]]]\n", "m.yaml"); }),
      "m.yaml: rows[0][0][0]: expected a whole number, got 'x'");
  EXPECT_EQ(error_of([&] { parse_paper_map_yaml("meta: {width: 1, height: 1}\nrows: []\n", "m.yaml"); }),
            "m.yaml: tiles: expected a list of sprite folders");
  EXPECT_NE(error_of([&] { parse_paper_map_yaml("meta: [\n", "m.yaml"); }).find("m.yaml: line "), std::string::npos);
  EXPECT_EQ(error_of([&] { parse_paper_map_yaml("meta: {width: 1, height: 1, width: 9}\ntiles: [a]\nrows: [[[0]]]\n", "m.yaml"); }),
            "m.yaml: meta.width: appears twice in this mapping");
  EXPECT_EQ(error_of([&] { parse_paper_map_yaml("meta: {width: 1, height: 1}\ntiles: [a]\nrows: [[[0]]]\nrows: []\n", "m.yaml"); }),
            "m.yaml: rows: appears twice in this mapping");
  // Tile folders end up in scene.json: UTF-8 only, no control characters.
  for (const char* tile : {"a\x9b", "a\x7f"})  // not UTF-8; DEL (found by the fuzzer: scene.json refused it)
    EXPECT_EQ(error_of([&] {
                parse_paper_map_yaml(std::string("meta: {width: 1, height: 1}\ntiles: [") + tile + "]\nrows: [[[0]]]\n",
                                     "m.yaml");
              }),
              "m.yaml: tiles[0]: is not a sprite folder name (not UTF-8, or holds a control character)")
        << tile;
}

// YAML aliases repeat what they name: a few kilobytes can describe billions of cells or facings. What
// the file expands to is bounded, and refused quickly, naming the place.
TEST(PaperMap, AliasesCannotExpandPastTheLimits) {
  EXPECT_EQ(error_of([&] { parse_paper_map_yaml("meta: {width: 65536, height: 65536}\ntiles: [a]\nrows: []\n", "m.yaml"); }),
            "m.yaml: meta: 65536 x 65536 cells; at most 4194304 are read");
  // 4096 x 1024 cells (the most there may be), each an alias of a stack of two: 8.4 million tiles.
  std::string row = "&r [&c [0, 0]";
  for (int c = 1; c < 4096; ++c) row += ", *c";
  row += "]";
  std::string rows = "[" + row;
  for (int r = 1; r < 1024; ++r) rows += ", *r";
  rows += "]";
  const std::string map = "meta: {width: 4096, height: 1024}\ntiles: [a]\nrows: " + rows + "\n";
  ASSERT_LT(map.size(), 40000u);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(error_of([&] { parse_paper_map_yaml(map, "m.yaml"); }),
            "m.yaml: rows[512][0]: more than 4194304 tiles are placed by here (aliases repeat what they name)");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 20.0 * test::kSlowdown);

  // One facing, anchored, then 1024 aliases of it.
  std::string facings = edited(kFlatYaml, "images:\n- zRotation", "images:\n- &f\n  zRotation");
  for (int i = 0; i < 1024; ++i) facings += "- *f\n";
  EXPECT_EQ(error_of([&] { parse_paper_sprite_yaml(facings, "s.yaml"); }), "s.yaml: images: 1025 facings; at most 1024 are read");
}

// ---- the JSON scene format ----------------------------------------------------------------------------

namespace {

Scene sample_scene() {
  Scene s;
  s.view = {45.0, 1e6 + 0.1, -2e6 / 3.0, 1.25, view::Placement::exact};
  s.output = {1920, 1080, {0.02, 0.03, 0.05}, 60.0};
  s.sprites = {{"tile", "../shared/seed-assets/sprites/tiles/grass01/flat"}, {"player", "sprites/player"}};
  s.objects.push_back({"tile", {1e6 + 1.0 / 3.0, -1e6 - 0.1, 1234567.890123456}, 0.0, std::nullopt});
  s.objects.push_back({"player", {0.1, 0.2, 0.3}, 95.5, ClipBox{{-45.5, -45.5, -22.2}, {45.5, 45.5, 22.2}}});
  s.lights.ambient = {0.1, 0.1, 0.1};
  s.lights.directional.push_back({{1.0, 0.0, 0.8}, {0.75, 0.75, 0.94}, 1.0, std::nullopt});
  s.lights.directional.push_back({{0.3, -0.4, 1.0}, {0.5, 0.25, 0.125}, 0.7, LightSpin{12.5}});
  s.lights.point.push_back(
      {{40.0, 200.0, 70.0}, {1.0, 0.0, 0.0}, Falloff::paper_linear, 0.01, std::nullopt, 1.0, std::nullopt});
  s.lights.point.push_back(
      {{1e6, 1e6, 70.0}, {1.0, 1.0, 0.0}, Falloff::inverse_square, 1e-4, 512.0, 2.5, std::nullopt});
  // Orbiting lights: the position is the orbit's at t = 0 (what parsing derives; the file has none).
  LightOrbit orbit{{1e6 + 0.1, -2e6 / 3.0, 70.0}, 333.25, 7.5, 12.345};
  s.lights.point.push_back(
      {orbit_position(orbit, 0.0), {0.0, 1.0, 0.5}, Falloff::paper_squared, 1.1, std::nullopt, 3.0, orbit});
  s.lights.spot.push_back({{0.0, 0.0, 300.0},
                           {0.0, 0.0, -1.0},
                           {2.0, 2.0, 2.0},
                           Falloff::paper_squared,
                           1.1,
                           800.0,
                           15.0,
                           25.0,
                           0.25,
                           std::nullopt});
  LightOrbit spot_orbit{{0.0, 0.0, 250.0}, 0.0, 1e-3, -90.0};
  s.lights.spot.push_back({orbit_position(spot_orbit, 0.0),
                           {1.0, -1.0, -1.0},
                           {0.5, 0.5, 0.5},
                           Falloff::inverse_square,
                           2e-4,
                           600.0,
                           0.0,
                           10.0,
                           0.0,
                           spot_orbit});
  s.lighting = {LightingModel::extended, 1.5, ToneMap::aces_fitted, false, {33.5, 250.25}};
  s.objects[1].animation = SceneAnimation{"Walk", -0.5, false, 0.125};
  s.lights.point[0].shadow = SceneShadow{2.5};
  s.lights.directional[0].shadow = SceneShadow{};
  return s;
}

// The reader's error for `scene` changed by `change`: bad values are written through to_json (which does
// not validate) and refused by the reader.
template <typename Change>
std::string refused_after(Scene scene, Change change) {
  change(scene);
  return error_of([&] { parse_scene_json(to_json(scene), "dir/scene.json"); });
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
  EXPECT_EQ(text.rfind("{\n  \"format\": \"relume-scene\",\n  \"version\": 1,\n  \"view\"", 0), 0u)
      << text.substr(0, 80);
  // Every new field survives bit for bit.
  EXPECT_EQ(back.output.background, glm::dvec3(0.02, 0.03, 0.05));
  EXPECT_EQ(back.output.fps, 60.0);
  EXPECT_FALSE(back.lighting.specular);
  EXPECT_EQ(back.lights.directional[1].spin, LightSpin{12.5});
  EXPECT_EQ(back.lights.directional[1].intensity, 0.7);
  ASSERT_TRUE(back.lights.point[2].orbit);
  EXPECT_EQ(back.lights.point[2].orbit->center.x, 1e6 + 0.1);
  EXPECT_EQ(back.lights.point[2].orbit->phase_deg, 12.345);
  EXPECT_EQ(back.lights.point[2].intensity, 3.0);
  EXPECT_EQ(back.lights.spot[1].orbit->period_s, 1e-3);
  EXPECT_EQ(back.lights.spot[0].intensity, 0.25);
  EXPECT_EQ(back.objects[1].animation, (SceneAnimation{"Walk", -0.5, false, 0.125}));
  EXPECT_FALSE(back.objects[0].animation);
  EXPECT_EQ(back.lights.point[0].shadow, SceneShadow{2.5});
  EXPECT_FALSE(back.lights.point[1].shadow);
  EXPECT_EQ(back.lighting.shadows.thickness, 33.5);
  EXPECT_EQ(back.lighting.shadows.reach, 250.25);
  // An orbiting light's position is not written (the orbit is the one answer) but derived on reading.
  std::size_t motion = text.find("\"orbit\"");
  ASSERT_NE(motion, std::string::npos) << text;
  std::size_t light_start = text.rfind("{", text.rfind("\"color\"", motion));
  EXPECT_EQ(text.substr(light_start, motion - light_start).find("\"position\""), std::string::npos)
      << text.substr(light_start, motion - light_start);
  EXPECT_EQ(back.lights.point[2].position, orbit_position(*back.lights.point[2].orbit, 0.0));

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
  EXPECT_EQ(s.view.placement, view::Placement::pixel);
  EXPECT_EQ(s.output.fps, 30.0);
  EXPECT_EQ(s.output.background, glm::dvec3(0.0));
  EXPECT_TRUE(s.lighting.specular);
  // A light written before intensity and motion existed: intensity 1, no motion; phase_deg defaults to 0.
  Scene l = parse_scene_json(R"({"format": "relume-scene", "version": 1, "sprites": [], "objects": [],
      "output": {"width": 64, "height": 32},
      "lights": {"directional": [{"direction": [0, 0, 1], "color": [1, 1, 1]}],
                 "point": [{"position": [1, 2, 3], "color": [1, 1, 1]},
                           {"color": [1, 1, 1], "motion": {"orbit": {"center": [0, 0, 9], "radius": 5, "period_s": 2}}}],
                 "spot": [{"position": [0, 0, 100], "direction": [0, 0, -1], "color": [1, 1, 1], "range": 300}]}})",
                             "s.json");
  EXPECT_EQ(l.output.fps, 30.0);
  EXPECT_EQ(l.lights.directional[0].intensity, 1.0);
  EXPECT_FALSE(l.lights.directional[0].spin);
  EXPECT_EQ(l.lights.point[0].intensity, 1.0);
  EXPECT_FALSE(l.lights.point[0].orbit);
  EXPECT_EQ(l.lights.point[1].orbit->phase_deg, 0.0);
  EXPECT_EQ(l.lights.point[1].position, glm::dvec3(5.0, 0.0, 9.0));
  EXPECT_EQ(l.lights.spot[0].intensity, 1.0);
}

TEST(SceneJson, ErrorsNameTheFileAndTheJsonPath) {
  std::string base = to_json(sample_scene());
  auto broken = [&](const std::string& from, const std::string& to) {
    return error_of([&] { parse_scene_json(edited(base, from, to), "scene.json"); });
  };
  EXPECT_EQ(broken("\"sprite\": \"player\"", "\"sprite\": \"tree\""),
            "scene.json: objects[1].sprite: no sprite named \"tree\"");
  EXPECT_EQ(broken("\"version\": 1", "\"version\": 2"), "scene.json: version: only version 1 is known");
  EXPECT_EQ(broken("\"format\": \"relume-scene\"", "\"format\": \"relume-sprite\""),
            "scene.json: format: expected \"relume-scene\"");
  EXPECT_EQ(broken("\"rotation_deg\": 95.5", "\"rotation_deg\": \"95.5\""),
            "scene.json: objects[1].rotation_deg: expected a number");
  EXPECT_EQ(broken("\"rotation_deg\": 95.5", "\"rotaton_deg\": 95.5"),
            "scene.json: objects[1].rotaton_deg: unknown key");
  EXPECT_EQ(
      broken("\"falloff\": \"paper-linear\"", "\"falloff\": \"linear\""),
      "scene.json: lights.point[0].falloff: expected one of \"paper-linear\", \"paper-squared\", \"inverse-square\"");
  EXPECT_EQ(broken("\"range\": 512.0", "\"range\": -1"), "scene.json: lights.point[1].range: expected a number > 0");
  EXPECT_EQ(broken("\"tonemap\": \"aces\"", "\"tonemap\": \"filmic\""),
            "scene.json: lighting.tonemap: expected one of \"none\", \"reinhard\", \"aces\"");
  EXPECT_EQ(broken("\"name\": \"player\"", "\"name\": \"tile\""),
            "scene.json: sprites[1].name: \"tile\" is named twice");
  EXPECT_EQ(broken("\"width\": 1920", "\"width\": 0"),
            "scene.json: output.width: expected a whole number in [1, 65536]");
  EXPECT_EQ(broken("\"zoom\": 1.25", "\"zoom\": 0"), "scene.json: view.zoom: expected a number > 0");
  EXPECT_EQ(broken("\"placement\": \"exact\"", "\"placement\": \"subpixel\""),
            "scene.json: view.placement: expected one of \"pixel\", \"exact\"");
  EXPECT_EQ(broken("\"placement\": \"exact\"", "\"placement\": 1"),
            "scene.json: view.placement: expected one of \"pixel\", \"exact\"");
  EXPECT_EQ(broken("\"softness\": 2.5", "\"softness\": -1"),
            "scene.json: lights.point[0].shadow.softness: expected a number >= 0");
  EXPECT_EQ(broken("\"shadow_thickness\": 33.5", "\"shadow_thickness\": 0"),
            "scene.json: lighting.shadow_thickness: expected a number > 0");
  EXPECT_EQ(broken("\"name\": \"Walk\"", "\"name\": 7"), "scene.json: objects[1].animation.name: expected a non-empty string");
  EXPECT_EQ(broken("\"loop\": false", "\"loop\": 0"), "scene.json: objects[1].animation.loop: expected true or false");
  EXPECT_EQ(
      error_of([] { parse_scene_json("{\"format\": ", "scene.json"); }).rfind("scene.json: format: not JSON", 0),
      0u)
      << "the text ends where format's value should be";
  // A NUL would cut the folder's path short where it is opened (loading "sprites/player" instead).
  EXPECT_EQ(broken("\"sprites/player\"", "\"sprites/player\\u0000.evil\""),
            "scene.json: sprites[1].path: holds a NUL or other control character");
  EXPECT_EQ(broken("\"sprites/player\"", "\"\""), "scene.json: sprites[1].path: expected a non-empty string");
  // Absolute folders are taken as they are (SCENE_FORMAT.md), relative ones from the scene's folder.
  Scene absolute = parse_scene_json(edited(base, "\"sprites/player\"", "\"/srv/assets/player\""), "scene.json");
  EXPECT_EQ(sprite_folder("/games/level/scene.json", absolute.sprites[1]), std::filesystem::path("/srv/assets/player"));
  EXPECT_EQ(sprite_folder("/games/level/scene.json", absolute.sprites[0]),
            std::filesystem::path("/games/level/../shared/seed-assets/sprites/tiles/grass01/flat"));
  // inverse-square without a range reaches every pixel: refused.
  Scene no_range = sample_scene();
  no_range.lights.point[1].range.reset();
  EXPECT_EQ(error_of([&] { parse_scene_json(to_json(no_range), "scene.json"); }),
            "scene.json: lights.point[1].range: required for \"inverse-square\"");
}

TEST(SceneJson, MotionIntensityOutputAndSpecularErrorsNameTheFileAndTheJsonPath) {
  // Bad values: written through to_json (which does not validate) and refused by the reader.
  auto refused = [](auto change) { return refused_after(sample_scene(), change); };
  const std::string f = "dir/scene.json: ";
  EXPECT_EQ(refused([](Scene& s) { s.lights.point[2].orbit->period_s = 0.0; }),
            f + "lights.point[2].motion.orbit.period_s: expected a number > 0");
  EXPECT_EQ(refused([](Scene& s) { s.lights.spot[1].orbit->period_s = -3.0; }),
            f + "lights.spot[1].motion.orbit.period_s: expected a number > 0");
  EXPECT_EQ(refused([](Scene& s) { s.lights.point[2].orbit->radius = -1.0; }),
            f + "lights.point[2].motion.orbit.radius: expected a number >= 0");
  EXPECT_EQ(refused([](Scene& s) { s.lights.directional[1].spin->period_s = 0.0; }),
            f + "lights.directional[1].motion.spin.period_s: expected a number > 0");
  EXPECT_EQ(refused([](Scene& s) { s.lights.directional[0].intensity = -0.5; }),
            f + "lights.directional[0].intensity: expected a number >= 0");
  EXPECT_EQ(refused([](Scene& s) { s.lights.point[1].intensity = -1.0; }),
            f + "lights.point[1].intensity: expected a number >= 0");
  EXPECT_EQ(refused([](Scene& s) { s.lights.spot[0].intensity = -1e-9; }),
            f + "lights.spot[0].intensity: expected a number >= 0");
  EXPECT_EQ(refused([](Scene& s) { s.output.fps = 0.0; }), f + "output.fps: expected a number > 0");
  EXPECT_EQ(refused([](Scene& s) { s.output.background.g = -0.1; }), f + "output.background: colours are not negative");

  // Bad shapes and keys: edits of the written text.
  std::string base = to_json(sample_scene());
  auto broken = [&](const std::string& from, const std::string& to) {
    return error_of([&] { parse_scene_json(edited(base, from, to), "dir/scene.json"); });
  };
  // JSON has no infinity; a number too large for a double is refused as the document's, naming the file.
  EXPECT_EQ(broken("\"period_s\": 7.5", "\"period_s\": 1e999"),
            f + "lights.point[2].motion.orbit.period_s: not JSON: a number outside the range of a double");
  EXPECT_EQ(broken("\"phase_deg\": 12.345", "\"phase_deg\": \"12\""),
            f + "lights.point[2].motion.orbit.phase_deg: expected a number");
  EXPECT_EQ(broken("\"phase_deg\": 12.345", "\"phase\": 12.345"),
            f + "lights.point[2].motion.orbit.phase: unknown key");
  EXPECT_EQ(broken("\"radius\": 333.25", "\"radius\": null"),
            f + "lights.point[2].motion.orbit.radius: expected a number");
  EXPECT_EQ(broken("\"radius\": 333.25,", ""), f + "lights.point[2].motion.orbit.radius: missing");
  EXPECT_EQ(broken("\"center\": [\n              1000000.1", "\"centre\": [\n              1000000.1"),
            f + "lights.point[2].motion.orbit.centre: unknown key");
  EXPECT_EQ(broken("\"center\": [\n              1000000.1,", "\"center\": [\n"),
            f + "lights.point[2].motion.orbit.center: expected [x, y, z]");
  EXPECT_EQ(broken("\"orbit\": {", "\"spin\": {"), f + "lights.point[2].motion.spin: unknown key");
  EXPECT_EQ(broken("\"spin\": {", "\"orbit\": {"), f + "lights.directional[1].motion.orbit: unknown key");
  EXPECT_EQ(broken("\"spin\": {\n            \"period_s\": 12.5\n          }", "\"spin\": {}"),
            f + "lights.directional[1].motion.spin.period_s: missing");
  EXPECT_EQ(broken("\"motion\": {\n          \"spin\": {\n            \"period_s\": 12.5\n          }\n        }",
                   "\"motion\": 5"),
            f + "lights.directional[1].motion: expected an object");
  // Either a position or an orbit: both is refused rather than one silently ignored.
  EXPECT_EQ(broken("\"intensity\": 3.0", "\"intensity\": 3.0, \"position\": [0, 0, 0]"),
            f + "lights.point[2].position: not allowed with \"motion\" (the orbit places the light)");
  EXPECT_EQ(broken("\"intensity\": 0.0", "\"intensity\": 0.0, \"position\": [0, 0, 0]"),
            f + "lights.spot[1].position: not allowed with \"motion\" (the orbit places the light)");
  EXPECT_EQ(broken("\"intensity\": 2.5", "\"intensity\": \"2.5\""), f + "lights.point[1].intensity: expected a number");
  auto with_lights = [](const std::string& lights) {
    return error_of([&] {
      parse_scene_json(
          R"({"format": "relume-scene", "version": 1, "sprites": [], "objects": [], "lights": )" + lights + "}",
          "dir/scene.json");
    });
  };
  EXPECT_EQ(with_lights(R"({"point": [{"color": [1, 1, 1], "motion": {}}]})"),
            f + "lights.point[0].motion.orbit: missing");
  EXPECT_EQ(with_lights(R"({"point": [{"color": [1, 1, 1]}]})"), f + "lights.point[0].position: missing");
  EXPECT_EQ(with_lights(R"({"spot": [{"direction": [0, 0, -1], "color": [1, 1, 1], "range": 9,
                                      "motion": {"orbit": {"center": [0, 0, 0], "radius": 1}}}]})"),
            f + "lights.spot[0].motion.orbit.period_s: missing");
  EXPECT_EQ(with_lights(R"({"directional": [{"direction": [1, 0, 0], "color": [1, 1, 1], "motion": {}}]})"),
            f + "lights.directional[0].motion.spin: missing");
  // Spot angles as the API takes them (docs/SCENE_FORMAT.md): inner past outer is a hard edge.
  auto spot_with = [&](const std::string& angles) {
    return with_lights(R"({"spot": [{"position": [0, 0, 9], "direction": [0, 0, -1], "color": [1, 1, 1], "range": 9, )" +
                       angles + "}]}");
  };
  EXPECT_EQ(spot_with(R"("inner_deg": -1, "outer_deg": 30)"), f + "lights.spot[0].inner_deg: expected a number in [0, 180]");
  EXPECT_EQ(spot_with(R"("inner_deg": 0, "outer_deg": 0)"), f + "lights.spot[0].outer_deg: expected a number in (0, 180]");
  EXPECT_EQ(spot_with(R"("inner_deg": 10, "outer_deg": 181)"), f + "lights.spot[0].outer_deg: expected a number in (0, 180]");
  EXPECT_EQ(spot_with(R"("inner_deg": 40, "outer_deg": 30)"), "(no error)");
  EXPECT_EQ(spot_with(R"("inner_deg": 0, "outer_deg": 135)"), "(no error)");
  EXPECT_EQ(broken("\"specular\": false", "\"specular\": \"no\""), f + "lighting.specular: expected true or false");
  EXPECT_EQ(broken("\"fps\": 60.0", "\"fps\": \"60\""), f + "output.fps: expected a number");
  EXPECT_EQ(broken("\"fps\": 60.0", "\"frame_rate\": 60.0"), f + "output.frame_rate: unknown key");
  EXPECT_EQ(broken("\"background\": [", "\"background\": [1, "), f + "output.background: expected [r, g, b]");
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

// Found by the map fuzzer: a map may list one folder twice; its scene has one sprite for it (two would
// be a scene that does not read back: "named twice"), and both tile indices draw it.
TEST(SceneJson, AMapListingAFolderTwiceMakesOneSprite) {
  const PaperMap map = parse_paper_map_yaml("meta: {width: 2, height: 1}\ntiles: [a, b, a]\nrows: [[[0], [2, 1]]]\n", "m.yaml");
  const Scene s = scene_from_paper_map(map);
  ASSERT_EQ(s.sprites.size(), 2u);
  ASSERT_EQ(s.objects.size(), 3u);
  for (const SceneObject& o : s.objects) EXPECT_TRUE(o.sprite == "a" || o.sprite == "b") << o.sprite;
  EXPECT_EQ(to_json(parse_scene_json(to_json(s), "again.json")), to_json(s));
}

TEST(SceneJson, ThePapersMapBecomesAScene) {
  PaperMap map = read_paper_map_yaml(kSeed / "maps/testMap.yaml");
  PaperSceneOptions options;
  options.seed_assets = kSeed.string();
  options.point_lights = 8;
  options.directional_lights = 4;
  options.cell_clip_boxes = true;
  Scene s = scene_from_paper_map(map, options);
  ASSERT_EQ(s.sprites.size(), map.tiles.size());
  ASSERT_EQ(s.objects.size(), map.placed.size());
  EXPECT_EQ(s.lights.directional.size(), 4u);
  EXPECT_EQ(s.lights.point.size(), 8u);
  // The demo's point lights start (t = 0) where the demo put them and orbit the map centre, each light on
  // its own radius and period.
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(s.lights.point[0].position[a], glm::dvec3(40.0, 200.0, 70.0)[a], 1e-9) << a;
    EXPECT_NEAR(s.lights.point[1].position[a], glm::dvec3(100.0, 400.0, 70.0)[a], 1e-9) << a;
  }
  std::set<double> radii, periods;
  for (const ScenePointLight& l : s.lights.point) {
    ASSERT_TRUE(l.orbit);
    EXPECT_EQ(l.orbit->center, glm::dvec3(s.view.center_x, s.view.center_y, 70.0));
    EXPECT_EQ(l.position, orbit_position(*l.orbit, 0.0));
    EXPECT_GT(l.orbit->radius, 0.0);
    radii.insert(l.orbit->radius);
    periods.insert(l.orbit->period_s);
  }
  EXPECT_EQ(radii.size(), 7u);  // 8 lights; made-up radii repeat every 5, the demo's two differ
  EXPECT_EQ(periods.size(), 8u);
  for (const SceneDirectionalLight& l : s.lights.directional) EXPECT_FALSE(l.spin);
  // Moving: a quarter of its period later light 0 is elsewhere, a whole period later back where it began.
  lighting::LightSet at0 = lights_at(s, 0.0), later = lights_at(s, s.lights.point[0].orbit->period_s / 4.0);
  EXPECT_GT(glm::length(later.point[0].position - at0.point[0].position), 10.0);
  glm::dvec3 full = lights_at(s, s.lights.point[0].orbit->period_s).point[0].position;
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(full[a], at0.point[0].position[a], 1e-9) << a;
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
  EXPECT_EQ(scene_from_paper_map(map).sprites[0].path, "../shared/seed-assets/sprites/tiles/grass01/flat");
}

// ---- the scene's lights as engine/lighting types ------------------------------------------------------

TEST(SceneLights, OrbitIsExactAtTheStartAndAtQuarterTurns) {
  LightOrbit o{{1e6 + 0.5, -250.25, 70.0}, 64.0, 8.0, 0.0};
  EXPECT_EQ(orbit_position(o, 0.0), glm::dvec3(1e6 + 64.5, -250.25, 70.0));
  EXPECT_EQ(orbit_position(o, 2.0), glm::dvec3(1e6 + 0.5, -186.25, 70.0));  // T/4: a quarter turn counter-clockwise
  EXPECT_EQ(orbit_position(o, 4.0), glm::dvec3(1e6 - 63.5, -250.25, 70.0));
  EXPECT_EQ(orbit_position(o, 6.0), glm::dvec3(1e6 + 0.5, -314.25, 70.0));
  EXPECT_EQ(orbit_position(o, 8.0), orbit_position(o, 0.0));
  // Late frames: whole turns are dropped before the angle, so a million periods on it is still exact.
  EXPECT_EQ(orbit_position(o, 8e6 + 2.0), orbit_position(o, 2.0));
  // The phase shifts the start: 90 degrees starts where phase 0 is at T/4.
  o.phase_deg = 90.0;
  EXPECT_EQ(orbit_position(o, 0.0), glm::dvec3(1e6 + 0.5, -186.25, 70.0));
  EXPECT_EQ(orbit_position(o, 2.0), glm::dvec3(1e6 - 63.5, -250.25, 70.0));
  o.phase_deg = -450.0;  // = -90: negative and beyond a turn
  EXPECT_EQ(orbit_position(o, 0.0), glm::dvec3(1e6 + 0.5, -314.25, 70.0));
  // In between: on the circle at the right angle.
  o.phase_deg = 0.0;
  glm::dvec3 p = orbit_position(o, 1.0);  // 45 degrees
  EXPECT_NEAR(p.x - o.center.x, 64.0 * std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(p.y - o.center.y, 64.0 * std::sqrt(0.5), 1e-12);
  p = orbit_position(o, 8.0 / 3.0);  // 120 degrees
  EXPECT_NEAR(p.x - o.center.x, -32.0, 1e-9);
  EXPECT_NEAR(p.y - o.center.y, 32.0 * std::sqrt(3.0), 1e-12);
}

TEST(SceneLights, LightsAtMovesOrbitsAndSpinsAndConvertsEveryField) {
  Scene s = sample_scene();
  s.lights.ambient = {0.1, 0.2, 0.3};
  s.lights.point[2].orbit = LightOrbit{{100.0, 200.0, 70.0}, 50.0, 8.0, 0.0};
  s.lights.spot[1].orbit = LightOrbit{{-10.0, 20.0, 250.0}, 30.0, 4.0, 180.0};
  s.lights.directional[1].direction = {1.0, 0.0, 0.8};
  s.lights.directional[1].spin = LightSpin{12.0};
  s = parse_scene_json(to_json(s), "s.json");  // what a renderer gets from the file

  lighting::LightSet l = lights_at(s, 0.0);
  EXPECT_EQ(l.ambient.colour, glm::vec3(0.1f, 0.2f, 0.3f));
  ASSERT_EQ(l.directional.size(), 2u);
  EXPECT_EQ(l.directional[0].toward, glm::dvec3(1.0, 0.0, 0.8));
  EXPECT_EQ(l.directional[0].colour, glm::vec3(0.75f, 0.75f, 0.94f));
  EXPECT_EQ(l.directional[0].intensity, 1.0f);
  EXPECT_EQ(l.directional[1].toward, glm::dvec3(1.0, 0.0, 0.8));
  EXPECT_EQ(l.directional[1].colour, glm::vec3(0.5f, 0.25f, 0.125f));
  EXPECT_EQ(l.directional[1].intensity, 0.7f);
  ASSERT_EQ(l.point.size(), 3u);
  const lighting::PointLight& p0 = l.point[0];
  EXPECT_EQ(p0.position, glm::dvec3(40.0, 200.0, 70.0));
  EXPECT_EQ(p0.colour, glm::vec3(1.0f, 0.0f, 0.0f));
  EXPECT_EQ(p0.intensity, 1.0f);
  EXPECT_EQ(p0.falloff, lighting::Falloff::paper_linear);
  EXPECT_EQ(p0.k, 0.01f);
  EXPECT_EQ(p0.range, 0.0f);  // absent range: no window
  EXPECT_EQ(l.point[1].position, glm::dvec3(1e6, 1e6, 70.0));
  EXPECT_EQ(l.point[1].falloff, lighting::Falloff::inverse_square);
  EXPECT_EQ(l.point[1].k, 1e-4f);
  EXPECT_EQ(l.point[1].range, 512.0f);
  EXPECT_EQ(l.point[1].intensity, 2.5f);
  EXPECT_EQ(l.point[2].position, glm::dvec3(150.0, 200.0, 70.0));
  EXPECT_EQ(l.point[2].colour, glm::vec3(0.0f, 1.0f, 0.5f));
  EXPECT_EQ(l.point[2].intensity, 3.0f);
  EXPECT_EQ(l.point[2].falloff, lighting::Falloff::paper_squared);
  EXPECT_EQ(l.point[2].k, 1.1f);
  ASSERT_EQ(l.spot.size(), 2u);
  const lighting::SpotLight& s0 = l.spot[0];
  EXPECT_EQ(s0.light.position, glm::dvec3(0.0, 0.0, 300.0));
  EXPECT_EQ(s0.direction, glm::dvec3(0.0, 0.0, -1.0));
  EXPECT_EQ(s0.light.colour, glm::vec3(2.0f));
  EXPECT_EQ(s0.light.intensity, 0.25f);
  EXPECT_EQ(s0.light.falloff, lighting::Falloff::paper_squared);
  EXPECT_EQ(s0.light.k, 1.1f);
  EXPECT_EQ(s0.light.range, 800.0f);
  EXPECT_EQ(s0.inner_deg, 15.0f);
  EXPECT_EQ(s0.outer_deg, 25.0f);
  EXPECT_EQ(l.spot[1].light.position, glm::dvec3(-40.0, 20.0, 250.0));  // phase 180
  EXPECT_EQ(l.spot[1].direction, glm::dvec3(1.0, -1.0, -1.0));
  EXPECT_EQ(l.spot[1].light.range, 600.0f);
  EXPECT_EQ(l.spot[1].light.falloff, lighting::Falloff::inverse_square);
  EXPECT_EQ(l.spot[1].inner_deg, 0.0f);
  EXPECT_EQ(l.spot[1].outer_deg, 10.0f);
  EXPECT_EQ(l.spot[1].light.intensity, 0.0f);

  // A quarter of each period later: orbits a quarter turn on, the spun direction turned 90 degrees about
  // Z, fixed lights where they were.
  lighting::LightSet q = lights_at(s, 2.0);
  EXPECT_EQ(q.point[2].position, glm::dvec3(100.0, 250.0, 70.0));
  EXPECT_EQ(q.point[0].position, glm::dvec3(40.0, 200.0, 70.0));
  EXPECT_EQ(lights_at(s, 1.0).spot[1].light.position, glm::dvec3(-10.0, -10.0, 250.0));  // 180 + 90 degrees
  EXPECT_EQ(lights_at(s, 1.0).spot[1].direction, glm::dvec3(1.0, -1.0, -1.0));           // the cone does not turn
  EXPECT_EQ(lights_at(s, 3.0).directional[1].toward, glm::dvec3(0.0, 1.0, 0.8));
  EXPECT_EQ(lights_at(s, 6.0).directional[1].toward, glm::dvec3(-1.0, 0.0, 0.8));
  EXPECT_EQ(lights_at(s, 9.0).directional[1].toward, glm::dvec3(0.0, -1.0, 0.8));
  EXPECT_EQ(lights_at(s, 3.0).directional[0].toward, glm::dvec3(1.0, 0.0, 0.8));
  EXPECT_EQ(spin_direction({0.3, -0.4, 1.0}, LightSpin{4.0}, 1.0), glm::dvec3(0.4, 0.3, 1.0));
  EXPECT_EQ(spin_direction({0.3, -0.4, 1.0}, LightSpin{4.0}, 2.0), glm::dvec3(-0.3, 0.4, 1.0));
  EXPECT_EQ(spin_direction({0.3, -0.4, 1.0}, LightSpin{4.0}, 0.0), glm::dvec3(0.3, -0.4, 1.0));
  // The spin keeps the length and the elevation.
  glm::dvec3 d = lights_at(s, 1.0).directional[1].toward;  // 30 degrees
  EXPECT_NEAR(d.x, std::cos(M_PI / 6.0), 1e-15);
  EXPECT_NEAR(d.y, 0.5, 1e-15);
  EXPECT_EQ(d.z, 0.8);
  // The same time always gives the same lights.
  EXPECT_EQ(lights_at(s, 1.2345).point[2].position, lights_at(s, 1.2345).point[2].position);
}

TEST(SceneLights, OptionsSpecularAndFrameTimes) {
  Scene s;
  lighting::Options o = lighting_options(s);
  EXPECT_EQ(o.mode, lighting::Mode::paper);
  EXPECT_EQ(o.view_angle_deg, 30.0);
  EXPECT_EQ(o.exposure, 1.0);
  EXPECT_EQ(o.tone_map, lighting::ToneMap::clamp);
  EXPECT_FALSE(specular_enabled(s));  // the paper's model has no specular, whatever the flag says
  s.view.angle_deg = 45.0;
  s.lighting = {LightingModel::extended, 2.5, ToneMap::reinhard, true};
  o = lighting_options(s);
  EXPECT_EQ(o.mode, lighting::Mode::extended);
  EXPECT_EQ(o.view_angle_deg, 45.0);
  EXPECT_EQ(o.exposure, 2.5);
  EXPECT_EQ(o.tone_map, lighting::ToneMap::reinhard);
  EXPECT_TRUE(specular_enabled(s));
  s.lighting.tonemap = ToneMap::aces_fitted;
  EXPECT_EQ(lighting_options(s).tone_map, lighting::ToneMap::aces_fitted);
  s.lighting.specular = false;
  EXPECT_FALSE(specular_enabled(s));

  EXPECT_EQ(frame_time_s(s, 0), 0.0);
  EXPECT_EQ(frame_time_s(s, 45), 1.5);  // 30 fps by default
  s.output.fps = 24.0;
  EXPECT_EQ(frame_time_s(s, 6), 0.25);
  EXPECT_EQ(frame_time_s(s, 4000000000u), 4e9 / 24.0);
  // Frames at the orbit's quarter periods land exactly on its axes.
  LightOrbit orbit{{0.0, 0.0, 10.0}, 100.0, 2.0, 0.0};
  EXPECT_EQ(orbit_position(orbit, frame_time_s(s, 12)), glm::dvec3(0.0, 100.0, 10.0));
}

TEST(SceneLights, FalloffIsTheLightingType) {
  static_assert(std::is_same_v<Falloff, lighting::Falloff>);
  EXPECT_STREQ(to_string(lighting::Falloff::inverse_square), "inverse-square");
  EXPECT_STREQ(to_string(Falloff::paper_linear), "paper-linear");
  EXPECT_STREQ(to_string(Falloff::paper_squared), "paper-squared");
}

// ---- paths, timelines, flicker ------------------------------------------------------------------

namespace {

Scene animated_scene() {
  Scene s = sample_scene();
  ObjectPath walk{{{0.0, 0.0, 0.0}, {100.0, 0.0, 0.0}, {100.0, 50.0, 36.352}}, 25.0, true, 0.5, true};
  s.objects[0].path = walk;
  s.objects[0].position = path_placement(walk, 0.0).position;
  s.lights.ambient_timeline = LightTimeline{8.0, {{0.0, 1.0, glm::dvec3(0.5, 0.6, 1.0), {}}, {4.0, 0.25, glm::dvec3(1.0), {}}}};
  LightTimeline sun{std::nullopt,
                    {{0.0, 1.0, std::nullopt, glm::dvec3(0.0, -1.0, 2.0)}, {6.0, 0.0, std::nullopt, glm::dvec3(1.0, 0.0, 0.1)}}};
  s.lights.directional[0].timeline = sun;
  s.lights.directional[0].direction = *timeline_at(sun, 0.0).direction;
  s.lights.point[1].timeline = LightTimeline{std::nullopt, {{2.0, 0.0, {}, {}}, {3.0, 1.0, {}, {}}}};
  s.lights.point[1].flicker = LightFlicker{0.3, 7.5, 4};
  s.lights.spot[0].flicker = LightFlicker{1.0, 0.5, 0};
  return s;
}

}  // namespace

TEST(ScenePath, ClosedPathsGoRoundAndOpenOnesThereAndBack) {
  // A 100 x 50 rectangle, 300 px round, walked at 50 px/s.
  ObjectPath rect{{{0.0, 0.0, 0.0}, {100.0, 0.0, 0.0}, {100.0, 50.0, 0.0}, {0.0, 50.0, 0.0}}, 50.0, true, 0.0, true};
  EXPECT_EQ(path_placement(rect, 0.0).position, glm::dvec3(0.0));
  EXPECT_EQ(path_placement(rect, 0.0).heading_deg, 0.0);
  EXPECT_EQ(path_placement(rect, 1.0).position, glm::dvec3(50.0, 0.0, 0.0));
  EXPECT_EQ(path_placement(rect, 2.5).position, glm::dvec3(100.0, 25.0, 0.0));
  EXPECT_DOUBLE_EQ(path_placement(rect, 2.5).heading_deg, 90.0);
  EXPECT_EQ(path_placement(rect, 4.0).position, glm::dvec3(50.0, 50.0, 0.0));
  EXPECT_DOUBLE_EQ(std::abs(path_placement(rect, 4.0).heading_deg), 180.0);
  EXPECT_DOUBLE_EQ(path_placement(rect, 5.5).heading_deg, -90.0);  // the closing segment, back to the start
  EXPECT_EQ(path_placement(rect, 5.5).position, glm::dvec3(0.0, 25.0, 0.0));
  EXPECT_EQ(path_placement(rect, 7.0).position, glm::dvec3(50.0, 0.0, 0.0)) << "the second round";
  EXPECT_EQ(path_placement(rect, -1.0).position, glm::dvec3(0.0, 50.0, 0.0)) << "before t = 0: the round before";
  rect.start_s = 1.0;
  EXPECT_EQ(path_placement(rect, 0.0).position, glm::dvec3(50.0, 0.0, 0.0));

  // Open: there (heading +X, then +Y up the rise) and back (headings reversed); z follows the points.
  ObjectPath open{{{0.0, 0.0, 0.0}, {100.0, 0.0, 0.0}, {100.0, 100.0, 40.0}}, 100.0, false, 0.0, true};
  const double rise = std::hypot(100.0, 40.0);
  EXPECT_EQ(path_placement(open, 0.5).position, glm::dvec3(50.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(path_placement(open, 0.5).heading_deg, 0.0);
  const PathPlacement climbing = path_placement(open, 1.0 + 0.5 * rise / 100.0);
  EXPECT_NEAR(climbing.position.y, 50.0, 1e-9);
  EXPECT_NEAR(climbing.position.z, 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(climbing.heading_deg, 90.0);
  const double there = (100.0 + rise) / 100.0;
  const PathPlacement returning = path_placement(open, there + 0.5 * rise / 100.0);
  EXPECT_NEAR(returning.position.y, 50.0, 1e-9);
  EXPECT_DOUBLE_EQ(returning.heading_deg, -90.0);
  EXPECT_DOUBLE_EQ(std::abs(path_placement(open, 2.0 * there - 0.5).heading_deg), 180.0);
  EXPECT_NEAR(path_placement(open, 2.0 * there).position.x, 0.0, 1e-9) << "back at the start after one round";
}

TEST(SceneTimeline, KeysInterpolateHoldOrRepeat) {
  LightTimeline once{std::nullopt, {{1.0, 2.0, glm::dvec3(1.0, 0.0, 0.0), {}}, {3.0, 4.0, glm::dvec3(0.0, 1.0, 0.0), {}}}};
  EXPECT_EQ(timeline_at(once, 0.0).intensity, 2.0) << "held before the first key";
  EXPECT_EQ(timeline_at(once, 2.0).intensity, 3.0);
  EXPECT_EQ(timeline_at(once, 2.0).color, glm::dvec3(0.5, 0.5, 0.0));
  EXPECT_EQ(timeline_at(once, 3.0).intensity, 4.0);
  EXPECT_EQ(timeline_at(once, 99.0).intensity, 4.0) << "held after the last";
  // Repeating every 4 s: from the last key (t = 3) to the first of the next round (t = 5).
  LightTimeline loop = once;
  loop.period_s = 4.0;
  EXPECT_EQ(timeline_at(loop, 4.0).intensity, 3.0);  // half way from 4 back to 2
  EXPECT_EQ(timeline_at(loop, 0.0).intensity, 3.0);  // the same moment of the round before
  EXPECT_EQ(timeline_at(loop, 0.5).intensity, 2.5);
  EXPECT_EQ(timeline_at(loop, 4.5).intensity, 2.5);
  EXPECT_EQ(timeline_at(loop, 10.0).intensity, 3.0);  // 10 mod 4 = 2
  EXPECT_EQ(timeline_at(loop, -2.0).intensity, 3.0);
  // Directions turn on the sphere: half way between +X and +Z is their bisector, unit length.
  LightTimeline turn{std::nullopt, {{0.0, {}, {}, glm::dvec3(2.0, 0.0, 0.0)}, {1.0, {}, {}, glm::dvec3(0.0, 0.0, 5.0)}}};
  glm::dvec3 mid = *timeline_at(turn, 0.5).direction;
  EXPECT_NEAR(mid.x, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(mid.z, std::sqrt(0.5), 1e-12);
  EXPECT_EQ(timeline_at(turn, 0.5).intensity, 1.0) << "values without keys are factors of 1";
}

TEST(SceneFlicker, StaysInItsRangeVariesAndDiffersBySeed) {
  LightFlicker a{0.4, 6.0, 1}, b{0.4, 6.0, 2};
  double lo = 2.0, hi = -1.0, differ = 0.0;
  for (int i = 0; i < 4000; ++i) {
    double t = i * 0.0037;
    double fa = flicker_factor(a, t);
    lo = std::min(lo, fa), hi = std::max(hi, fa);
    differ = std::max(differ, std::abs(fa - flicker_factor(b, t)));
    EXPECT_EQ(fa, flicker_factor(a, t));
  }
  EXPECT_GE(lo, 0.6 - 1e-12);
  EXPECT_LE(hi, 1.0 + 1e-12);
  EXPECT_GT(hi - lo, 0.25) << "it flickers";
  EXPECT_GT(differ, 0.1) << "two torches do not flicker in step";
  EXPECT_EQ(flicker_factor({0.0, 6.0, 1}, 1.234), 1.0);
}

TEST(SceneJson, PathsTimelinesAndFlickerRoundTripAndDriveTheLights) {
  Scene s = animated_scene();
  std::string text = to_json(s);
  Scene back = parse_scene_json(text, "scene.json");
  EXPECT_EQ(back, s);
  EXPECT_EQ(to_json(back), text);
  EXPECT_EQ(text.find("\"position\": [\n        0,"), std::string::npos) << "a path object's position is the path's";
  // lights_at applies them: ambient times its keys, the keyed sun turning, the torch keyed and flickering.
  lighting::LightSet at2 = lights_at(back, 2.0);
  EXPECT_NEAR(at2.ambient.colour.r, float(0.1 * (0.5 + 0.25) * (1.0 - 0.75 * 0.5)), 1e-6);
  glm::dvec3 sun = glm::normalize(*timeline_at(*s.lights.directional[0].timeline, 2.0).direction);
  EXPECT_NEAR(glm::normalize(at2.directional[0].toward).x, sun.x, 1e-12);
  EXPECT_NEAR(at2.directional[0].intensity, float(1.0 - 2.0 / 6.0), 1e-6);
  EXPECT_EQ(lights_at(back, 1.0).point[1].intensity, 0.0f) << "not lit before its first key";
  EXPECT_NEAR(lights_at(back, 2.5).point[1].intensity, float(2.5 * 0.5 * flicker_factor({0.3, 7.5, 4}, 2.5)), 1e-6);
  EXPECT_NEAR(lights_at(back, 1.0).spot[0].light.intensity, float(0.25 * flicker_factor({1.0, 0.5, 0}, 1.0)), 1e-7);
}

TEST(SceneJson, PathTimelineAndFlickerErrorsNameTheJsonPath) {
  auto refused = [](auto change) { return refused_after(animated_scene(), change); };
  const std::string f = "dir/scene.json: ";
  EXPECT_EQ(refused([](Scene& s) { s.objects[0].path->points.resize(1); }),
            f + "objects[0].path.points: expected at least two points");
  EXPECT_EQ(refused([](Scene& s) { s.objects[0].path->points[2] = s.objects[0].path->points[1]; }),
            f + "objects[0].path.points[2]: repeats the point before it");
  EXPECT_EQ(refused([](Scene& s) { s.objects[0].path->points.push_back(glm::dvec3(0.0)); }),
            f + "objects[0].path.points: a closed path returns to its first point by itself: leave out the repeat");
  EXPECT_EQ(refused([](Scene& s) { s.objects[0].path->speed = 0.0; }),
            f + "objects[0].path.speed: expected a number > 0");
  EXPECT_EQ(refused([](Scene& s) { s.lights.ambient_timeline->keys[1].t_s = 0.0; }),
            f + "lights.ambient_timeline.keys[1].t_s: keys must be in increasing time");
  EXPECT_EQ(refused([](Scene& s) { s.lights.ambient_timeline->period_s = 4.0; }),
            f + "lights.ambient_timeline.period_s: must be greater than the last key's t_s");
  EXPECT_EQ(refused([](Scene& s) { s.lights.ambient_timeline->keys[1].color.reset(); }),
            f + "lights.ambient_timeline.keys[1]: every key carries the same values as the first");
  EXPECT_EQ(refused([](Scene& s) { s.lights.point[1].timeline->keys[0].intensity = -1.0; }),
            f + "lights.point[1].timeline.keys[0].intensity: expected a number >= 0");
  EXPECT_EQ(refused([](Scene& s) { s.lights.point[1].timeline->keys[0].direction = glm::dvec3(1.0); }),
            f + "lights.point[1].timeline.keys[0].direction: unknown key");
  EXPECT_EQ(refused([](Scene& s) { s.lights.point[1].timeline->keys.clear(); }),
            f + "lights.point[1].timeline.keys: expected at least one key");
  EXPECT_EQ(refused([](Scene& s) { s.lights.point[1].flicker->amount = 1.5; }),
            f + "lights.point[1].flicker.amount: expected a number in [0, 1]");
  EXPECT_EQ(refused([](Scene& s) { s.lights.spot[0].flicker->rate_hz = 0.0; }),
            f + "lights.spot[0].flicker.rate_hz: expected a number > 0");
  // One source of truth: no position beside a path, no direction or spin beside direction keys.
  std::string base = to_json(animated_scene());
  auto broken = [&](const std::string& from, const std::string& to) {
    return error_of([&] { parse_scene_json(edited(base, from, to), "dir/scene.json"); });
  };
  EXPECT_EQ(broken("\"sprite\": \"tile\",", "\"sprite\": \"tile\", \"position\": [0, 0, 0],"),
            f + "objects[0].position: not allowed with \"path\" (the path places the object)");
  EXPECT_EQ(broken("\"directional\": [\n      {", "\"directional\": [\n      {\"direction\": [0, 0, 1],"),
            f + "lights.directional[0].direction: not allowed with direction keys (the timeline turns the light)");
}

// A folder, FIFO or device given as the scene: refused without reading (a FIFO would block forever).
TEST(SceneJson, ANonRegularFileIsRefusedWithoutReading) {
  TempDir tmp;
  fs::create_directories(tmp.path / "folder.json");
  ASSERT_EQ(::mkfifo((tmp.path / "fifo.json").c_str(), 0600), 0);
  for (const char* name : {"folder.json", "fifo.json"})
    EXPECT_EQ(error_of([&] { read_scene_json(tmp.path / name); }),
              (tmp.path / name).string() + ": (file): is not a regular file (a folder, FIFO or device)");
  EXPECT_EQ(error_of([&] { read_scene_json("/dev/zero"); }),
            "/dev/zero: (file): is not a regular file (a folder, FIFO or device)");
  EXPECT_EQ(error_of([&] { read_scene_json(tmp.path / "none.json"); }),
            (tmp.path / "none.json").string() + ": (file): cannot be opened");
}

TEST(SceneJson, HostileDocumentsAreRefusedNamingThePlace) {
  const std::string base = to_json(sample_scene());
  auto message = [](const std::string& text) { return error_of([&] { parse_scene_json(text, "dir/scene.json"); }); };
  const std::string deep = edited(base, "\"view\":", "\"deep\": " + std::string(100000, '[') + std::string(100000, ']') + ", \"view\":");
  EXPECT_EQ(message(deep), "dir/scene.json: (document): nested deeper than 64 levels");
  EXPECT_EQ(message(edited(base, "\"sprite\": \"player\",", "\"sprite\": \"player\", \"sprite\": \"tile\",")),
            "dir/scene.json: objects[1].sprite: appears twice in this object");
  EXPECT_EQ(message(edited(base, "\"ambient\":", "\"point\": [], \"ambient\":")),
            "dir/scene.json: lights.point: appears twice in this object");
  EXPECT_EQ(message(edited(base, "\"format\": \"relume-scene\",", "\"format\": \"relume-scene\", \"format\": \"x\",")),
            "dir/scene.json: format: appears twice in this object");
  EXPECT_EQ(message(edited(base, "\"zoom\": 1.25", "\"zoom\": 1e999")),
            "dir/scene.json: view.zoom: not JSON: a number outside the range of a double");
}
