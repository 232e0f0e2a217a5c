// The limits Relume holds every input to: what a file, a model, a scene or a frame may ask of the
// machine. Each refusal names the limit, so a studio with bigger assets knows which one to raise:
// `relume --limit NAME=VALUE` (or RELUME_LIMITS="NAME=VALUE,..."), or relume::set_limits() in a game.
// They are process-wide: set them once, before loading anything.
#pragma once

#include <cstdint>

namespace relume {

struct Limits {
  uint32_t image_side = 16384;             // px, each side of a frame, window, sprite layer or model texture
  uint64_t file_bytes = 512ull << 20;      // any model, buffer, image or sprite layer file
  uint64_t text_file_bytes = 64ull << 20;  // a scene, sprite or map description
  uint64_t triangles = 1ull << 24;         // a model's, mesh instances together
  uint32_t lights = 1u << 20;              // in one scene, or alive at once in a runtime
  uint32_t objects = 1u << 22;             // likewise
  uint32_t sprite_pages = 1024;            // texture pages alive at once (each page_size^2 x 20 bytes)
};

}  // namespace relume
