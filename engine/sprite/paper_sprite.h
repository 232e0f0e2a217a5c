// The paper's own sprite format (kiith-sa/awesome2D; docs/SCENE_FORMAT.md): a folder with sprite.yaml
// and per-facing PNG layers <model>_<layer>_<zRotation>.png. Read unchanged into SpriteMeta (the struct
// our sprite.json fills, so the runtime never needs to know which format a sprite came from), and
// written by `relume prerender --compat paper` so our sprites load in the original demo and in tools
// built for the paper's assets.
//
// Output is byte-for-byte what the original pre-renderer wrote (checked against the paper's files):
// UTF-8 byte-order mark, `%YAML 1.1`, `---`, block sequences (not the flow `[128, 96]` of the
// summary in docs/SCENE_FORMAT.md), layers in the order diffuse, normal, offset, and every real number
// rounded to float (the original's type) and printed with printf's %f (six decimals), so 45.44
// reads back as 45.439999.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "engine/sprite/sprite_meta.h"

namespace relume::sprite {

// ---- reading ---------------------------------------------------------------------------------------
// Parses the text of a sprite.yaml (BOM and `%YAML 1.1` directive allowed: yaml-cpp 0.7 accepts both,
// the tests check it). `file_for_errors` names the file in every SpriteFormatError, together
// with the YAML field, e.g. "sprites/player/sprite.yaml: sprite.size: expected [w, h]".
// Mapping (docs/SCENE_FORMAT.md, "Paper sprites"):
//   view_angle_deg = sprite.verticalAngle, width/height = sprite.size, pixels_per_unit = offsetScale,
//   origin = image centre (w/2, h/2), box = offsetScale * posExtents (world px),
//   one View per images[] entry (facing_deg = zRotation, whole-image rects),
//   layers: diffuse "srgb8", normal "rgb8", offset "rgb8-box".
// At most kMaxPaperSpriteFacings images[] (the paper's sprites have 1 to 8; YAML aliases could repeat one
// facing thousands of times in a few bytes).
inline constexpr size_t kMaxPaperSpriteFacings = 1024;
SpriteMeta parse_paper_sprite_yaml(const std::string& text, const std::filesystem::path& file_for_errors);
SpriteMeta read_paper_sprite_yaml(const std::filesystem::path& file);

// ---- writing ---------------------------------------------------------------------------------------
struct PaperSprite {
  std::string model_name;      // file-name prefix: [A-Za-z0-9] first, then [A-Za-z0-9._-]
  double vertical_angle = 30;  // degrees, the dimetric view angle
  uint32_t width = 0;          // pixels, every layer of every facing
  uint32_t height = 0;
  double offset_scale = 1;  // pixels per model unit
  // Model-space box the offset layer is encoded in: offset rgb 0 -> pos_min, 1 -> pos_max. Written
  // as given: the caller must pass the box its offset images were encoded with. (The paper's
  // pre-renderer used a cube centred on the origin, half side = the largest vertex distance.)
  glm::dvec3 pos_min{0.0};
  glm::dvec3 pos_max{0.0};
  std::vector<double> z_rotations;  // degrees about Z, one image entry (three PNGs) each, in order
};

enum class PaperLayer { diffuse, normal, offset };

std::string_view paper_layer_key(PaperLayer layer);  // "diffuse", "normal", "offset"

// "<model>_<layer>_<rotation>.png" with the rotation as the original wrote it (D's "%s" of a float,
// i.e. printf "%g" of the float value): 0 -> "0", 10 -> "10", 22.5 -> "22.5", -0.0 -> "0".
// Throws std::invalid_argument for a bad model name or a non-finite rotation.
std::string paper_layer_file_name(std::string_view model_name, PaperLayer layer, double z_rotation);

// The sprite.yaml text. Throws std::invalid_argument for a bad model name, zero size, a non-finite
// number, pos_min > pos_max on an axis, no rotations, or two rotations that share a file name.
std::string paper_sprite_yaml(const PaperSprite& sprite);

// ---- either format -----------------------------------------------------------------------------------
// A sprite folder in whichever format it holds: `sprite.json` (ours) if present, else `sprite.yaml`
// (the paper's). Neither present: SpriteFormatError naming the folder.
SpriteMeta read_sprite_folder(const std::filesystem::path& folder);

}  // namespace relume::sprite
