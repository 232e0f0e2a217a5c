// The paper's map (`seed-assets/maps/testMap.yaml`): a grid of cells in staggered (isometric) order,
// each cell a stack of tiles, read into plain data with every tile's world position worked out.
// Geometry and its derivation: docs/SCENE_FORMAT.md, "The paper's map".
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace relume::scene {

// World size of one map cell, derived from the paper's tile geometry at view angle 30 (dimetric
// formulas: docs/CONVENTIONS.md). A flat tile's top face is a square of side s on the ground; projected,
//   width  = (s/2 + s/2)/sqrt(2) * 2          = sqrt(2) s
//   height = sqrt(2) s * sin(30 deg)           = s/sqrt(2)
// and the paper's top face is 128 x 64 px, so s = 128/sqrt(2) = 64 sqrt(2) = 90.51 world px (both
// equations agree because sin 30 = 1/2). The tile model (tile-models/flat.obj, x and y in [-1, 1],
// 45.44 px per unit) is 90.88 px wide: 0.37 px (0.4%) more than the cell, so neighbouring tiles
// overlap by that much instead of leaving gaps, and every tile lands on whole screen pixels (steps of
// exactly 64 x 32 px), as in the paper's renderer. (The original runtime used 89 px, a larger overlap.)
inline const double kPaperCellWorld = 64.0 * std::sqrt(2.0);
// Vertical step of one stack level: the tile model's height, z in [-0.4, 0.4] model units, so
// 0.8 * 45.44 = 36.352 world px (31.48 screen px at 30 degrees): stacked tiles meet exactly, the bottom
// face of level n+1 on the top face of level n. (The paper's tiles reserve 32 screen px = 36.95 world px
// for it; that would open a 0.6 px gap.)
inline constexpr double kPaperTileHeightWorld = 0.8 * 45.44;
// A flat tile's top face above its own origin (the model's centre): half the height.
inline constexpr double kPaperTileTopWorld = 0.4 * 45.44;

struct PaperMapGeometry {
  double cell_world = kPaperCellWorld;         // world px between neighbouring strips (see above)
  double level_world = kPaperTileHeightWorld;  // world px between stack levels
};

// One tile placed on the map.
struct PlacedTile {
  uint32_t sprite = 0;           // index into PaperMap::tiles
  uint32_t column = 0, row = 0;  // the cell; row 0 is the bottom (nearest) row on screen
  uint32_t level = 0;            // position in the cell's stack, 0 = the ground
  glm::dvec3 position{0.0};      // world px of the tile's origin (its sprite's origin)
};

struct PaperMap {
  uint32_t width = 0, height = 0;                         // cells per row, rows
  std::vector<std::string> tiles;                         // sprite folders relative to the seed-assets folder
  std::vector<std::vector<std::vector<uint32_t>>> cells;  // [row][column] -> stack of tile indices, bottom first
  std::vector<PlacedTile> placed;  // every tile of every stack, rows from the top (farthest) of the screen
                                   // down, columns left to right, levels bottom up: the paper's draw order
};

// Staggered order (the paper's Figure 3.1b and its renderer): row r lies 32 screen px above row r-1
// (screen y up, so row 0 is nearest the viewer) and odd rows are shifted right by half a cell (64 px).
// In world space the map is laid out in "strips": cell (c, r) sits at strip (c - floor(r/2), c + ceil(r/2))
// on the world X and Y axes, times cell_world; cell (0, 0) is at the world origin, level l at
// z = l * level_world. Projected at 30 degrees: screen (128 c + 64 (r mod 2), 32 r + 31.48 l).
glm::dvec3 paper_cell_position(uint32_t column, uint32_t row, uint32_t level, const PaperMapGeometry& geometry = {});

// YAML aliases let a small file repeat a row or a stack any number of times, so the map is bounded by
// what it expands to, not by its bytes: at most this many cells (width x height) and placed tiles.
inline constexpr uint64_t kMaxPaperMapCells = uint64_t(1) << 22;
inline constexpr uint64_t kMaxPaperMapTiles = uint64_t(1) << 22;

// Errors: sprite::SpriteFormatError naming the file and the YAML field (e.g. "rows[3][2][1]").
PaperMap parse_paper_map_yaml(const std::string& text, const std::filesystem::path& file_for_errors,
                              const PaperMapGeometry& geometry = {});
PaperMap read_paper_map_yaml(const std::filesystem::path& file, const PaperMapGeometry& geometry = {});

// DESIGN.md's benchmark scene: `columns` x `rows` cells in staggered order, every cell a ground tile,
// plus a second, sparse layer drawn over it (level 1), so most pixels of those tiles' quads are
// transparent or hidden. The tiles are `source`'s (the paper's testMap.yaml): the ground of cell (c, r) is
// the bottom tile of source cell (c mod width, r mod height), i.e. the map's ground repeated; the cells
// with (2c + r) mod 5 == 0 (one in five, in diagonal bands, no two side by side in a row) get one more
// tile on level 1, taken in turn ((c + r) mod n) from the n tiles `source` stacks above its ground
// (its walls and bridges; the ground tiles when it stacks none). Draw order as read_paper_map_yaml:
// far rows first, levels bottom up. With the paper's 128 x 32 px cell steps, columns = W/128 + 2 and
// rows = H/32 + 4 cover a W x H screen centred on the map (the view scene_from_paper_map chooses).
PaperMap benchmark_map(const PaperMap& source, uint32_t columns, uint32_t rows, const PaperMapGeometry& geometry = {});

}  // namespace relume::scene
