// The paper's own sprite format (`sprite.yaml`, written by the original pre-renderer, see
// docs/SCENE_FORMAT.md), loaded unchanged into the runtime's sprite description
// (sprite::SpriteMeta, the same struct our sprite.json fills), so the rest of the runtime never
// needs to know which format a sprite came from.
#pragma once

#include <filesystem>
#include <string>

#include "engine/sprite/sprite_meta.h"

namespace relume::scene {

// Parses the text of a sprite.yaml (BOM and `%YAML 1.1` directive allowed: yaml-cpp 0.7 accepts both,
// the tests check it). `file_for_errors` names the file in every sprite::SpriteFormatError, together
// with the YAML field, e.g. "sprites/player/sprite.yaml: sprite.size: expected [w, h]".
// Mapping (docs/SCENE_FORMAT.md, "Seed sprites"):
//   view_angle_deg = sprite.verticalAngle, width/height = sprite.size, pixels_per_unit = offsetScale,
//   origin = image centre (w/2, h/2), box = offsetScale * posExtents (world px),
//   one View per images[] entry (facing_deg = zRotation, whole-image rects),
//   layers: diffuse "srgb8", normal "rgb8", offset "rgb8-box".
sprite::SpriteMeta parse_seed_sprite_yaml(const std::string& text, const std::filesystem::path& file_for_errors);
sprite::SpriteMeta read_seed_sprite_yaml(const std::filesystem::path& file);

// A sprite folder in whichever format it holds: `sprite.json` (ours) if present, else `sprite.yaml`
// (the paper's). Neither present: SpriteFormatError naming the folder.
sprite::SpriteMeta read_sprite_folder(const std::filesystem::path& folder);

}  // namespace relume::scene
