#include "cli/output_guard.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/image/cpu_image.h"
#include "engine/scene/scene.h"
#include "engine/sprite/sprite_meta.h"

namespace relume::cli {

namespace {

namespace fs = std::filesystem;

// Absolute and free of `.`, `..` and symbolic links where the path exists, so that two spellings of
// one folder compare equal.
fs::path resolved(const fs::path& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  return ec ? fs::absolute(path).lexically_normal() : p;
}

// True when `inner` is `outer` or lies inside it.
bool within(const fs::path& inner, const fs::path& outer) {
  auto [o, i] = std::mismatch(outer.begin(), outer.end(), inner.begin(), inner.end());
  return o == outer.end() || (std::next(o) == outer.end() && o->empty());  // "a/b/" matches "a/b/c"
}

// A JSON file whose top-level "format" is `format`: the marker Relume writes into its own folders.
bool has_format_marker(const fs::path& file, const char* format) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec) || fs::file_size(file, ec) > (64u << 20)) return false;
  std::ifstream in(file, std::ios::binary);
  nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return j.is_object() && j.contains("format") && j["format"] == format;
}

bool folder_is_empty(const fs::path& folder) {
  std::error_code ec;
  return fs::directory_iterator(folder, ec) == fs::directory_iterator();
}

[[noreturn]] void refuse(const OutputRequest& r, const std::string& problem, bool force_helps) {
  std::string message = std::string(r.option) + " " + r.path.string() + ": " + problem;
  message += force_helps ? "; choose another path, or add --force to replace it"
                         : " (refused even with --force); choose another path";
  throw Error(ErrorKind::input, message);
}

}  // namespace

void check_output(const OutputRequest& r) {
  if (r.path.empty()) throw Error(ErrorKind::usage, std::string(r.option) + ": the path is empty");
  const fs::path out = resolved(r.path);

  // Paths no flag unlocks: what replacing them would delete is never Relume's.
  if (out == out.root_path()) refuse(r, "is the root of the file system", false);
  if (const char* home = std::getenv("HOME"); home && *home && out == resolved(home))
    refuse(r, "is your home folder", false);
  if (within(resolved(fs::current_path()), out)) refuse(r, "is the current folder or one that contains it", false);
  for (const fs::path& input : r.inputs) {
    const fs::path in = resolved(input);
    if (out == in) refuse(r, "is the command's input " + input.string(), false);
    if (r.kind != OutputKind::image_file && (within(in, out) || out == in.parent_path()))
      refuse(r, "holds the command's input " + input.string(), false);
  }

  std::error_code ec;
  const fs::file_status status = fs::symlink_status(r.path, ec);
  if (!fs::exists(status)) return;

  if (r.kind == OutputKind::image_file) {
    if (fs::is_directory(status)) refuse(r, "is a folder, not an image file", false);
    if (!r.force && !is_png_written_by_relume(r.path))
      refuse(r, "exists and is not an image Relume wrote (its PNG Software chunk does not say Relume)", true);
    return;
  }

  if (!fs::is_directory(status)) {
    if (!r.force) refuse(r, "exists and is not a folder", true);
    return;
  }
  if (r.force || folder_is_empty(r.path)) return;
  if (r.kind == OutputKind::sprite_folder && !has_format_marker(r.path / "sprite.json", sprite::kFormatName))
    refuse(r,
           std::string("is a folder Relume did not write (no sprite.json of format \"") + sprite::kFormatName +
               "\"), and pre-rendering replaces the whole folder",
           true);
  if (r.kind == OutputKind::demo_folder && !has_format_marker(r.path / "scene.json", scene::kSceneFormatName))
    refuse(r,
           std::string("is a folder Relume did not write (no scene.json of format \"") + scene::kSceneFormatName +
               "\"), and the demo writes its models, sprites and frames into it",
           true);
}

}  // namespace relume::cli
