// The glTF models `relume demo` pre-renders and lights, generated in code so the demo needs no files:
// a village at the paper's scale. Each is written as a self-contained .gltf (JSON, one base64 data-URI
// buffer holding the geometry and, as PNG, the procedural textures of demo_textures.h).
//
// Tiles (Z up, like the seed's tile models; origin at the tile's centre): x, y in [-1, 1], z in
// [-0.4, 0.4] model units; at 45.44 px per unit that is the paper's map cell (64 sqrt(2) world px,
// engine/scene/paper_map.h) and one stack level (36.352 px). Closed solids, textured soil sides.
//   tile-flat       grass                          tile-dirt     a trodden path
//   tile-cobble     bevelled paving stones in mortar, their tops at z = 0.4
//   tile-slope-ne   a grass ramp from the top (z 0.4) at y = -1 down to the bottom (z -0.4) at y = +1:
//                   its slope faces +Y (north-east on screen, as the seed's slope-ne); -se faces +X,
//                   -sw -Y, -nw -X
//   tile-stairs-ne  four stone steps down the same way as slope-ne; -sw faces -Y
// Structures and props (glTF's standard Y up in the file; the loader turns them Z up) stand on z = 0
// with the origin at the centre of their foot, and are placed by putting the origin on a tile's top:
//   wall    a dry-stone wall along X over one cell (2 units; 4 facings, so 90 degrees runs it along Y)
//   house   a timber-framed cottage two cells square, doorway in its -Y wall, windows in +X, gabled
//           tiled roof (3.95 units to the chimney top)
//   well    a stone well with posts and a little roof
//   crate, barrel, tree, bush, torch (flame at z 1.14-1.56), lamp (lantern at z 1.94-2.28)
//   walker  the skinned character of demo_character.h with its walk animation (8 facings)
// Tiles are resolved without supersampling (hard edges: neighbours meet without seams); everything
// else with 3 x 3 samples (smooth, translucent silhouettes that the runtime blends).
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

enum class DemoModelKind : uint8_t { tile, structure, prop, character };

// The character's walk is sampled at this many frames per second (a 1 s stride: 8 frames).
inline constexpr double kDemoCharacterWalkFps = 8.0;

struct DemoModel {
  std::string name;        // "tile-flat", ..., "house", ..., "walker"
  std::string file_name;   // "<name>.gltf"
  DemoModelKind kind = DemoModelKind::prop;
  UpAxis up_axis = UpAxis::y;  // what to load and pre-render it with
  double pixels_per_unit = kDemoPixelsPerUnit;
  uint32_t width = 0, height = 0;  // sprite size: tiles 128 x 96 (the paper's); others just fit every facing
  uint32_t facings = 1;            // evenly_spaced_facings
  uint32_t supersample = 1;
  std::vector<std::string> animations;  // pre-rendered besides the rest pose (the walker's walk)
  double animation_fps = 0.0;
};

// Tiles first, then structures, props and the character; always the same list in the same order.
std::vector<DemoModel> demo_model_list();

// The model's glTF JSON text; deterministic bytes. Throws std::invalid_argument for an unknown name.
std::string demo_model_gltf(const DemoModel& model);

// What `relume prerender` is told for a demo model: its up axis, the demo's view angle, its facings,
// sprite size, scale, supersampling and animations.
PrerenderOptions demo_prerender_options(const DemoModel& model, const std::filesystem::path& model_file,
                                        const std::filesystem::path& out);

// Writes every model of demo_model_list() as `folder / file_name` (creating the folder); returns the
// paths written, in list order.
std::vector<std::filesystem::path> write_demo_models(const std::filesystem::path& folder);

}  // namespace relume::prerender
