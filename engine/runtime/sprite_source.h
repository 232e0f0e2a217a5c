// A sprite folder (ours: sprite.json, or the paper's sprite.yaml) read and decoded into the texel
// formats of the runtime's sprite pages, on the CPU: one decoder for every layer encoding, so the GPU
// shaders read one format only, and the tests can light the very same texels in double precision.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "engine/image/cpu_image.h"

namespace relume::runtime {

// One facing of a sprite, trimmed to the bounding box of its covered texels (the rest of the image
// is transparent: not stored, not rasterized).
struct FacingTexels {
  double facing_deg = 0.0;
  uint32_t x = 0, y = 0;           // trimmed rect in the sprite's image coordinates (row 0 at the top)
  uint32_t width = 0, height = 0;  // 0 x 0 when nothing is covered
  CpuImage color;                  // RGBA u8: sRGB codes as stored, straight alpha; (0,0,0,0) for background
  CpuImage normal;                 // RGBA u16: round(65535 (n*0.5 + 0.5)), a = round(65535 gloss)
  CpuImage offset;  // RGBA u16: round(65535 (p - box_min)/(box_max - box_min)), a = round(65535 metallic)
};

// One pose of the model (the rest pose, or one frame of an animation) seen from every pre-rendered
// rotation: a run of `facing_count` facings starting at `first_facing`, in the order the metadata lists them.
struct Pose {
  uint32_t first_facing = 0, facing_count = 0;
};

struct AnimationClip {
  std::string name;
  double fps = 0.0;
  uint32_t frames = 0;
  uint32_t first_pose = 0;  // frame f is poses[first_pose + f]
  double duration_s = 0.0;  // the source animation's length (playback loops every frames / fps)
};

struct SpriteTexels {
  std::filesystem::path folder;
  double view_angle_deg = 30.0;
  uint32_t width = 0, height = 0;         // untrimmed image size
  double origin_x = 0.0, origin_y = 0.0;  // continuous image coordinates of the object origin
  glm::dvec3 box_min{0.0}, box_max{0.0};  // world px relative to the origin
  bool glossy = false;                    // some texel has gloss > 0
  std::vector<FacingTexels> facings;      // every view: the rest pose's, then each animation frame's
  // poses[0] is the rest pose (a sprite with animated views only: its first animation's frame 0); then
  // every frame of every animation. Empty means one pose of all facings (sprites made in code).
  std::vector<Pose> poses;
  std::vector<AnimationClip> animations;
};

// The clip named `name` among `clips` (index), if any; and every name quoted, for a message that lists them.
std::optional<uint32_t> find_animation(const std::vector<AnimationClip>& clips, const std::string& name);
std::string animation_names(const std::vector<AnimationClip>& clips);

// The poses of a sprite: its own, or one pose of all facings when it states none.
std::vector<Pose> sprite_poses(const SpriteTexels& sprite);

// The frame an animation shows at `time_s` on its own clock: frame floor(time_s * fps), wrapped when it
// loops (negative times too), else held at the first and last frames.
uint32_t animation_frame_at(double time_s, double fps, uint32_t frames, bool loop);

// Throws sprite::SpriteFormatError (file + field) or ImageFileError for anything unreadable: a missing
// layer, an unknown encoding, a layer image of the wrong size, channel count or bit depth.
SpriteTexels load_sprite_texels(const std::filesystem::path& folder);

// Decoded values of one stored texel, the way the shaders decode it (tests, CPU reference).
struct DecodedTexel {
  bool covered = false;
  glm::dvec3 albedo_code{0.0};  // sRGB codes / 255
  double alpha = 0.0;
  glm::dvec3 normal{0.0, 0.0, 1.0};  // unit
  glm::dvec3 offset{0.0};            // world px from the object origin
  double gloss = 0.0, metallic = 0.0;
};
DecodedTexel decode_texel(const SpriteTexels& sprite, const FacingTexels& facing, uint32_t x, uint32_t y);

}  // namespace relume::runtime
