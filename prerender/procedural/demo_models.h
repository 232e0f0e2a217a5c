// The glTF models `relume demo` pre-renders and lights, generated in code so the demo needs no files:
// the paper's map tiles (flat and sloped, same size as seed-assets/tile-models) and a few props with
// distinct materials. Each is written as a self-contained .gltf (JSON, one base64 data-URI buffer).
//
// Tiles (Z up, like the seed's tile models; origin at the tile's centre):
//   x, y in [-1, 1], z in [-0.4, 0.4] model units; at 45.44 px per unit that is the paper's map cell
//   (64 sqrt(2) world px, engine/scene/paper_map.h) and one stack level (36.352 px). Closed solids:
//   grass on the upward faces, earth on the others.
//   tile-flat       a 2 x 2 x 0.8 slab
//   tile-slope-ne   a ramp from the top (z 0.4) at y = -1 down to the bottom (z -0.4) at y = +1:
//                   its slope faces +Y (north-east on screen, as the seed's slope-ne)
//   tile-slope-se   the same ramp facing +X (south-east); tile-slope-sw faces -Y; tile-slope-nw -X
// Props (glTF's standard Y up in the file; the loader turns them Z up): they stand on z = 0 with the
// origin at the centre of their foot, inside x, y in [-0.5, 0.5], z in [0, 1.6], so one fits a cell
// and is placed on a tile by putting its origin on the tile's top face.
//   pillar   stone cylinder, 24 segments, flat caps, rough (roughness 0.9)
//   sphere   glossy red UV sphere (roughness 0.25: a strong gloss layer)
//   crate    wooden box, frame and panel colours as vertex colours (COLOR_0)
//   ring     gold torus standing upright, metallic 1, roughness 0.4
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "prerender/model/model.h"
#include "prerender/prerender.h"

namespace relume::prerender {

// The view angle the sprite sizes below are chosen for (the paper's, and the demo's).
inline constexpr double kDemoViewAngleDeg = 30.0;
// Model units -> world px for every demo model: the seed tiles' scale, so props are in proportion to
// the map (a tile is 2 units = 90.88 px wide).
inline constexpr double kDemoPixelsPerUnit = 45.44;

struct DemoModel {
  std::string name;        // "tile-flat", "tile-slope-ne", ..., "pillar", "sphere", "crate", "ring"
  std::string file_name;   // "<name>.gltf"
  UpAxis up_axis;          // what to load and pre-render it with
  double pixels_per_unit;  // kDemoPixelsPerUnit
  uint32_t width, height;  // sprite size: tiles 128 x 96 (the paper's); props just fit every facing
  uint32_t facings;        // 1 for tiles, 8 for props (evenly_spaced_facings)
};

// Tiles first, then props; always the same list in the same order.
std::vector<DemoModel> demo_model_list();

// The model's glTF JSON text; deterministic bytes. Throws std::invalid_argument for an unknown name.
std::string demo_model_gltf(const DemoModel& model);

// What `relume prerender` is told for a demo model: its up axis, the demo's view angle, its facings,
// sprite size and scale (supersampling is the caller's choice).
PrerenderOptions demo_prerender_options(const DemoModel& model, const std::filesystem::path& model_file,
                                        const std::filesystem::path& out);

// Writes every model of demo_model_list() as `folder / file_name` (creating the folder); returns the
// paths written, in list order.
std::vector<std::filesystem::path> write_demo_models(const std::filesystem::path& folder);

}  // namespace relume::prerender
