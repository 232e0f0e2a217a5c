// TexturePacker's "JSON (Hash)" sheet description, the format Phaser, PixiJS and the Godot/Unity
// importers read, written for our colour sheet. Returns text; the caller writes the file next to
// the sheet PNG it names.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "engine/atlas/rect.h"

namespace relume::prerender {

struct AtlasFrame {
  std::string name;       // the frame's key; unique within a sheet
  atlas::Rect rect;       // where the frame's pixels are on the sheet
  uint32_t source_w = 0;  // size of the untrimmed sprite image
  uint32_t source_h = 0;
  // Where rect's pixels sit inside the untrimmed image. With 0, 0 and rect.w x rect.h ==
  // source_w x source_h the frame is untrimmed ("trimmed": false), what the pre-renderer writes.
  uint32_t source_x = 0;
  uint32_t source_y = 0;
  // Sprite origin as a fraction of the untrimmed size, x right, y down (TexturePacker's convention);
  // see pivot_of_pixel_centre().
  double pivot_x = 0.5;
  double pivot_y = 0.5;
};

struct SheetMeta {
  std::string image;   // file name of the sheet PNG, relative to the JSON file
  uint32_t width = 0;  // sheet size in pixels
  uint32_t height = 0;
  std::string version = "1.0";  // our writer's version, informational
};

// The pivot that puts the engine's sprite anchor on the centre of origin pixel `pixel` of an image
// `size` pixels wide (or tall): (pixel + 0.5) / size.
inline double pivot_of_pixel_centre(int32_t pixel, uint32_t size) { return (pixel + 0.5) / size; }

// The JSON text, frames in the given order. Throws std::invalid_argument for an empty or duplicate
// name, a frame outside the sheet or outside its source image, a zero size or a non-finite pivot.
std::string texturepacker_json(std::span<const AtlasFrame> frames, const SheetMeta& meta);

}  // namespace relume::prerender
