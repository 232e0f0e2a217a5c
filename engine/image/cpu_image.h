// Images on the CPU: what render targets are read back into and what layer files are made of.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/core/limits.h"
#include "relume/error.h"

namespace relume {

enum class PixelType : uint8_t { u8, u16, f32 };

size_t pixel_type_size(PixelType type);

struct CpuImage {
  uint32_t width = 0;
  uint32_t height = 0;
  uint32_t channels = 0;
  PixelType type = PixelType::u8;
  std::vector<std::byte> pixels;  // rows top to bottom, tightly packed, channels interleaved

  static CpuImage make(uint32_t width, uint32_t height, uint32_t channels, PixelType type);
  size_t pixel_bytes() const { return channels * pixel_type_size(type); }
  size_t row_bytes() const { return width * pixel_bytes(); }
  const std::byte* pixel(uint32_t x, uint32_t y) const { return pixels.data() + y * row_bytes() + x * pixel_bytes(); }
  std::byte* pixel(uint32_t x, uint32_t y) { return pixels.data() + y * row_bytes() + x * pixel_bytes(); }
  uint8_t u8(uint32_t x, uint32_t y, uint32_t c) const { return uint8_t(pixel(x, y)[c]); }
};

// File errors name the file and what was wrong with it: bad data is input, a failed write is I/O.
class ImageFileError : public Error {
 public:
  ImageFileError(const std::filesystem::path& path, const std::string& problem, ErrorKind kind = ErrorKind::input)
      : Error(kind, path.string() + ": " + problem) {}
};

struct ImageWriteOptions {
  // zlib level for PNG, 0-9 (-1: OpenImageIO's default, 6). Frame sequences use a low level: most of
  // a frame's time went into compressing it.
  int png_compression = -1;
};

// Writes PNG (8 or 16 bit) or EXR (float) chosen by the extension, through a temporary file and a
// rename, so a failure never leaves a half-written image behind.
void write_image_file(const std::filesystem::path& path, const CpuImage& image, const ImageWriteOptions& options = {});

// The same PNG bytes write_image_file would put in a file (8 or 16 bit, straight alpha), in memory: for
// images embedded in generated glTF files.
std::vector<std::byte> encode_png_memory(const CpuImage& image, const std::string& label);

// Every image Relume writes says so in its "Software" text chunk (no version: output stays identical
// across releases), which is how an --out file is known to be Relume's to overwrite.
inline constexpr const char* kWriterTag = "Relume";

// True when `path` is a PNG whose "Software" chunk is kWriterTag; false for anything else, unreadable
// files included (never throws).
bool is_png_written_by_relume(const std::filesystem::path& path);

// Reads a PNG after checking that it is a regular file (a FIFO or device would block or never end),
// its signature and its size, with OpenImageIO's PNG reader only (no fallback to other readers, see
// docs/MEASURED.md).
// The header states a size beyond ReadLimits' max_width/max_height (nothing was decoded).
class ImageTooLargeError : public ImageFileError {
 public:
  ImageTooLargeError(const std::filesystem::path& path, uint32_t stated_width, uint32_t stated_height,
                     uint32_t max_width, uint32_t max_height)
      : ImageFileError(path, "image size " + std::to_string(stated_width) + "x" + std::to_string(stated_height) +
                                 " is larger than the " + std::to_string(max_width) + "x" +
                                 std::to_string(max_height) + " expected (refused before decoding)"),
        width(stated_width),
        height(stated_height) {}
  uint32_t width, height;  // what the header states
};

struct ReadLimits {
  uint32_t max_dimension = current_limits().image_side;  // each side
  // When not 0, the size the header states may not exceed these: checked before any pixel is decoded,
  // so a small file that inflates to gigabytes (a deflate bomb) costs nothing. A sprite layer's reader
  // sets them from the size its sprite.json states.
  uint32_t max_width = 0, max_height = 0;
};
CpuImage read_png_file(const std::filesystem::path& path, const ReadLimits& limits = {});

// Decodes a PNG or JPEG held in memory (an image inside a glTF buffer or data URI) to RGBA8 (u8, 4
// channels, straight alpha). The format is chosen by the magic bytes, only OpenImageIO's PNG or JPEG
// reader is used, and the size is checked before any pixel is read. `label` names the image in errors.
CpuImage decode_image_memory(std::span<const std::byte> bytes, const std::string& label, const ReadLimits& limits = {});

}  // namespace relume
