#include "cli/output_guard.h"

#include <algorithm>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "relume/error.h"
#include "engine/core/json_reader.h"
#include "engine/core/text_file.h"
#include "engine/image/cpu_image.h"
#include "engine/sprite/sprite_meta.h"

namespace relume::cli {

namespace {

namespace fs = std::filesystem;

// Absolute, free of `.`, `..`, symbolic links (where the path exists) and a trailing separator, so
// that two spellings of one folder compare equal.
fs::path resolved(const fs::path& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) p = fs::absolute(path).lexically_normal();
  return p.has_filename() || p == p.root_path() ? p : p.parent_path();
}

// True when `inner` is `outer` or lies inside it (both resolved).
bool within(const fs::path& inner, const fs::path& outer) {
  return std::mismatch(outer.begin(), outer.end(), inner.begin(), inner.end()).first == outer.end();
}

// A sprite.json whose top-level "format" is Relume's.
bool is_sprite_meta(const fs::path& file) {
  const std::optional<std::string> text = try_read_text_file(file);
  if (!text) return false;
  try {  // the same depth and duplicate-key limits as the reader: a hostile file is simply not ours
    const nlohmann::ordered_json j = parse_json_document<sprite::SpriteFormatError>(*text, file);
    return j.is_object() && j.contains("format") && j["format"] == sprite::kFormatName;
  } catch (const Error&) {
    return false;
  }
}

bool folder_is_empty(const fs::path& folder) {
  std::error_code ec;
  return fs::directory_iterator(folder, ec) == fs::directory_iterator();
}

// What no flag unlocks, resolved once for every path of a request.
struct Protected {
  fs::path home, current;
  std::vector<fs::path> inputs;  // resolved, in the order of OutputRequest::inputs
};

Protected protected_paths(const OutputRequest& r) {
  Protected p;
  if (const char* home = std::getenv("HOME"); home && *home) p.home = resolved(home);
  p.current = resolved(fs::current_path());
  for (const fs::path& input : r.inputs) p.inputs.push_back(resolved(input));
  return p;
}

void check_one(const OutputRequest& r, const Protected& keep, const fs::path& path) {
  auto refuse = [&](const std::string& problem, bool force_helps) {
    std::string message = std::string(r.option) + " " + path.string() + ": " + problem;
    message += force_helps ? "; choose another path, or add --force to replace it"
                           : " (refused even with --force); choose another path";
    throw Error(ErrorKind::input, message);
  };
  if (path.empty()) throw Error(ErrorKind::usage, std::string(r.option) + ": the path is empty");
  const fs::path out = resolved(path);

  // Paths no flag unlocks: what replacing them would delete is never Relume's.
  if (out == out.root_path()) refuse("is the root of the file system", false);
  if (!keep.home.empty() && within(keep.home, out)) refuse("is your home folder or one that contains it", false);
  if (within(keep.current, out)) refuse("is the current folder or one that contains it", false);
  for (size_t i = 0; i < keep.inputs.size(); ++i) {
    if (out == keep.inputs[i]) refuse("is the command's input " + r.inputs[i].string(), false);
    if (r.kind != OutputKind::image_file && within(keep.inputs[i], out))
      refuse("holds the command's input " + r.inputs[i].string(), false);
  }

  std::error_code ec;
  const fs::file_status status = fs::symlink_status(path, ec);
  const bool exists = fs::exists(status);
  if (r.kind == OutputKind::image_file) {
    if (exists && fs::is_directory(status)) refuse("is a folder, not an image file", false);
    if (exists && !r.force && !is_png_written_by_relume(path))
      refuse("exists and is not an image Relume wrote (its PNG Software chunk does not say Relume)", true);
    if (path.extension() != ".png" && path.extension() != ".PNG")
      throw Error(ErrorKind::usage,
                  std::string(r.option) + " " + path.string() + ": images are written as PNG; name a .png file");
    return;
  }
  if (!exists) return;
  if (!fs::is_directory(status)) {
    if (!r.force) refuse("exists and is not a folder", true);
    return;
  }
  if (r.force || folder_is_empty(path)) return;
  if (r.kind == OutputKind::sprite_folder && !is_sprite_meta(path / "sprite.json"))
    refuse(std::string("is a folder Relume did not write (no sprite.json of format \"") + sprite::kFormatName +
               "\"), and pre-rendering replaces the whole folder",
           true);
  if (r.kind == OutputKind::demo_folder && !fs::is_regular_file(path / kDemoFolderMarker, ec))
    refuse(std::string("is a folder Relume did not write (no ") + kDemoFolderMarker +
               "), and the demo writes its models, sprites and frames into it",
           true);
}

}  // namespace

void check_output(const OutputRequest& request) { check_outputs(request, {&request.path, 1}); }

void check_outputs(const OutputRequest& request, std::span<const std::filesystem::path> paths) {
  const Protected keep = protected_paths(request);
  for (const fs::path& path : paths) check_one(request, keep, path);
}

}  // namespace relume::cli
