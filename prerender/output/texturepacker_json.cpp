#include "prerender/output/texturepacker_json.h"

#include <cmath>
#include <stdexcept>
#include <unordered_set>

#include <nlohmann/json.hpp>

namespace relume::prerender {
namespace {

// ordered_json keeps keys in insertion order: frames in the caller's order, fields in the order
// TexturePacker writes them, so the output is stable and diffs cleanly.
using Json = nlohmann::ordered_json;

[[noreturn]] void fail(const std::string& frame, const std::string& what) {
  throw std::invalid_argument("texturepacker json: frame \"" + frame + "\": " + what);
}

Json size_json(uint32_t w, uint32_t h) { return Json{{"w", w}, {"h", h}}; }

}  // namespace

std::string texturepacker_json(std::span<const AtlasFrame> frames, const SheetMeta& meta) {
  if (meta.width == 0 || meta.height == 0) throw std::invalid_argument("texturepacker json: empty sheet size");
  if (meta.image.empty()) throw std::invalid_argument("texturepacker json: no sheet image name");

  Json frames_json = Json::object();
  std::unordered_set<std::string> names;
  for (const AtlasFrame& f : frames) {
    if (f.name.empty()) fail(f.name, "empty name");
    if (!names.insert(f.name).second) fail(f.name, "duplicate name");
    const atlas::Rect& r = f.rect;
    if (r.w == 0 || r.h == 0) fail(f.name, "zero-sized frame");
    // 64-bit sums: a corrupt rect must not wrap around into "inside".
    if (uint64_t(r.x) + r.w > meta.width || uint64_t(r.y) + r.h > meta.height) fail(f.name, "outside the sheet");
    if (uint64_t(f.source_x) + r.w > f.source_w || uint64_t(f.source_y) + r.h > f.source_h) {
      fail(f.name, "frame larger than its source image");
    }
    if (!std::isfinite(f.pivot_x) || !std::isfinite(f.pivot_y)) fail(f.name, "non-finite pivot");

    const bool trimmed = f.source_x != 0 || f.source_y != 0 || r.w != f.source_w || r.h != f.source_h;
    frames_json[f.name] = Json{
        {"frame", Json{{"x", r.x}, {"y", r.y}, {"w", r.w}, {"h", r.h}}},
        {"rotated", false},  // the packer never rotates
        {"trimmed", trimmed},
        {"spriteSourceSize", Json{{"x", f.source_x}, {"y", f.source_y}, {"w", r.w}, {"h", r.h}}},
        {"sourceSize", size_json(f.source_w, f.source_h)},
        {"pivot", Json{{"x", f.pivot_x}, {"y", f.pivot_y}}},
    };
  }

  Json doc{
      {"frames", std::move(frames_json)},
      {"meta",
       Json{
           {"app", "relume"},
           {"version", meta.version},
           {"image", meta.image},
           {"format", "RGBA8888"},
           {"size", size_json(meta.width, meta.height)},
           {"scale", "1"},  // a string in TexturePacker's own output
       }},
  };
  try {
    return doc.dump(2) + "\n";
  } catch (const Json::type_error& e) {  // invalid UTF-8 in a name or in meta
    throw std::invalid_argument(std::string("texturepacker json: ") + e.what());
  }
}

}  // namespace relume::prerender
