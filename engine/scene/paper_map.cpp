#include "engine/scene/paper_map.h"

#include "engine/core/limits.h"
#include "engine/core/utf8.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "engine/core/text_file.h"
#include "engine/core/yaml_member.h"
#include "engine/sprite/sprite_meta.h"

namespace relume::scene {

using sprite::SpriteFormatError;

glm::dvec3 paper_cell_position(uint32_t column, uint32_t row, uint32_t level, const PaperMapGeometry& g) {
  // Strips in signed arithmetic: x goes negative on upper rows.
  double c = double(column);
  double x_strip = c - double(row / 2);
  double y_strip = c + double((row + 1) / 2);
  return {x_strip * g.cell_world, y_strip * g.cell_world, double(level) * g.level_world};
}

namespace {

uint32_t whole(const YAML::Node& node, const std::filesystem::path& file, const std::string& path, uint32_t max) {
  if (!node || !node.IsScalar()) throw SpriteFormatError(file, path, "expected a whole number");
  try {
    long long v = node.as<long long>();
    if (v < 0 || v > (long long)max)
      throw SpriteFormatError(file, path, "out of range [0, " + std::to_string(max) + "]");
    return uint32_t(v);
  } catch (const YAML::Exception&) {
    throw SpriteFormatError(file, path, "expected a whole number, got '" + node.Scalar() + "'");
  }
}

}  // namespace

PaperMap parse_paper_map_yaml(const std::string& text, const std::filesystem::path& file,
                              const PaperMapGeometry& geometry) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw SpriteFormatError(file, "line " + std::to_string(e.mark.line + 1), "not YAML: " + e.msg);
  }
  if (!root.IsMap()) throw SpriteFormatError(file, "(document)", "expected a mapping with 'meta', 'tiles' and 'rows'");
  YAML::Node meta = yaml_member<SpriteFormatError>(root, "meta", file, "");
  if (!meta || !meta.IsMap()) throw SpriteFormatError(file, "meta", "missing");
  if (YAML::Node v = yaml_member<SpriteFormatError>(meta, "formatVersion", file, "meta");
      v && whole(v, file, "meta.formatVersion", 1u << 30) != 0)
    throw SpriteFormatError(file, "meta.formatVersion", "only version 0 (the paper's) is known");
  PaperMap map;
  map.width = whole(yaml_member<SpriteFormatError>(meta, "width", file, "meta"), file, "meta.width", 1u << 16);
  map.height = whole(yaml_member<SpriteFormatError>(meta, "height", file, "meta"), file, "meta.height", 1u << 16);
  if (uint64_t(map.width) * map.height > kMaxPaperMapCells)
    throw SpriteFormatError(file, "meta", std::to_string(map.width) + " x " + std::to_string(map.height) +
                                              " cells; at most " + std::to_string(kMaxPaperMapCells) + " are read");

  YAML::Node tiles = yaml_member<SpriteFormatError>(root, "tiles", file, "");
  if (!tiles || !tiles.IsSequence()) throw SpriteFormatError(file, "tiles", "expected a list of sprite folders");
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    if (!tiles[i].IsScalar() || tiles[i].Scalar().empty())
      throw SpriteFormatError(file, "tiles[" + std::to_string(i) + "]", "expected a sprite folder");
    const std::string& tile = tiles[i].Scalar();
    if (!is_valid_utf8(tile) || has_control_character(tile))
      throw SpriteFormatError(file, "tiles[" + std::to_string(i) + "]",
                              "is not a sprite folder name (not UTF-8, or holds a control character)");
    map.tiles.push_back(tile);
  }

  YAML::Node rows = yaml_member<SpriteFormatError>(root, "rows", file, "");
  if (!rows || !rows.IsSequence()) throw SpriteFormatError(file, "rows", "expected a list of rows");
  if (rows.size() != map.height)
    throw SpriteFormatError(
        file, "rows", "has " + std::to_string(rows.size()) + " rows, meta.height says " + std::to_string(map.height));
  uint32_t max_tile = map.tiles.empty() ? 0 : uint32_t(map.tiles.size() - 1);
  uint64_t placed = 0;
  for (uint32_t r = 0; r < map.height; ++r) {
    std::string rpath = "rows[" + std::to_string(r) + "]";
    YAML::Node row = rows[r];
    if (!row.IsSequence() || row.size() != map.width)
      throw SpriteFormatError(file, rpath, "expected " + std::to_string(map.width) + " cells (meta.width)");
    std::vector<std::vector<uint32_t>> cells_of_row;
    for (uint32_t c = 0; c < map.width; ++c) {
      std::string cpath = rpath + "[" + std::to_string(c) + "]";
      YAML::Node cell = row[c];
      if (!cell.IsSequence()) throw SpriteFormatError(file, cpath, "expected a list of tile indices");
      std::vector<uint32_t> stack;
      placed += cell.size();
      if (placed > kMaxPaperMapTiles)
        throw SpriteFormatError(file, cpath, "more than " + std::to_string(kMaxPaperMapTiles) +
                                                 " tiles are placed by here (aliases repeat what they name)");
      if (placed > current_limits().objects)  // each placed tile becomes an object
        throw SpriteFormatError(file, cpath, "more than " + std::to_string(current_limits().objects) +
                                                 " tiles are placed by here, above " +
                                                 limit_hint("objects", current_limits().objects));
      for (std::size_t l = 0; l < cell.size(); ++l) {
        std::string lpath = cpath + "[" + std::to_string(l) + "]";
        if (map.tiles.empty()) throw SpriteFormatError(file, lpath, "no tiles are listed");
        stack.push_back(whole(cell[l], file, lpath, max_tile));
      }
      cells_of_row.push_back(std::move(stack));
    }
    map.cells.push_back(std::move(cells_of_row));
  }

  // The paper's draw order: far rows (top of the screen) first, so nearer tiles overdraw them.
  for (uint32_t r = map.height; r-- > 0;)
    for (uint32_t c = 0; c < map.width; ++c)
      for (uint32_t l = 0; l < map.cells[r][c].size(); ++l)
        map.placed.push_back({map.cells[r][c][l], c, r, l, paper_cell_position(c, r, l, geometry)});
  return map;
}

PaperMap read_paper_map_yaml(const std::filesystem::path& file, const PaperMapGeometry& geometry) {
  return parse_paper_map_yaml(read_text_file<SpriteFormatError>(file), file, geometry);
}

PaperMap benchmark_map(const PaperMap& source, uint32_t columns, uint32_t rows, const PaperMapGeometry& geometry) {
  if (source.width == 0 || source.height == 0 || source.tiles.empty())
    throw std::invalid_argument("benchmark_map: the source map has no cells or no tiles");
  std::vector<uint32_t> upper;  // tiles the source stacks above its ground, in order of first use
  for (const auto& row : source.cells)
    for (const auto& stack : row)
      for (size_t l = 1; l < stack.size(); ++l)
        if (std::find(upper.begin(), upper.end(), stack[l]) == upper.end()) upper.push_back(stack[l]);
  if (upper.empty())
    for (uint32_t t = 0; t < source.tiles.size(); ++t) upper.push_back(t);

  PaperMap m;
  m.width = columns;
  m.height = rows;
  m.tiles = source.tiles;
  m.cells.assign(rows, std::vector<std::vector<uint32_t>>(columns));
  for (uint32_t r = 0; r < rows; ++r)
    for (uint32_t c = 0; c < columns; ++c) {
      const std::vector<uint32_t>& ground = source.cells[r % source.height][c % source.width];
      m.cells[r][c].push_back(ground.empty() ? 0u : ground.front());
      if ((2 * c + r) % 5 == 0) m.cells[r][c].push_back(upper[(c + r) % upper.size()]);
    }
  for (uint32_t r = rows; r-- > 0;)  // the paper's draw order: far rows first, levels bottom up
    for (uint32_t c = 0; c < columns; ++c)
      for (uint32_t l = 0; l < m.cells[r][c].size(); ++l)
        m.placed.push_back({m.cells[r][c][l], c, r, l, paper_cell_position(c, r, l, geometry)});
  return m;
}

}  // namespace relume::scene
