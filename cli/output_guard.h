// What `--out` may name. Relume replaces only what it wrote itself: a path that is absent, an empty
// folder, a sprite folder (sprite.json of format relume-sprite), a demo folder (its kDemoFolderMarker
// file) or a PNG whose Software chunk says Relume. Anything else is the user's and is refused
// unless --force. Some paths are refused even with --force: replacing them would delete the folder the
// user stands in, their home, the file system root, or the command's own input.
#pragma once

#include <filesystem>
#include <span>
#include <vector>

namespace relume::cli {

// The file `relume demo` writes first into its folder: a scene.json alone cannot say whose folder it
// is, since users write scenes of that format themselves.
inline constexpr const char* kDemoFolderMarker = ".relume-demo";

enum class OutputKind {
  sprite_folder,  // replaced whole by `relume prerender`
  demo_folder,    // written into by `relume demo` (models, sprites, scene.json, frames)
  image_file,     // a PNG written by `relume render` / `relume demo` (the name must end in .png)
};

struct OutputRequest {
  std::filesystem::path path;
  OutputKind kind = OutputKind::image_file;
  bool force = false;                         // --force: replace what Relume did not write
  std::vector<std::filesystem::path> inputs;  // files the command reads: never replaced, nor their folders
  const char* option = "--out";               // how the user named the path, for messages
};

// Throws relume::Error (input) saying why the path is refused and how to proceed; returns when it may be
// written. Call before any work, so a refusal costs nothing and leaves nothing behind.
void check_output(const OutputRequest& request);
// The same for several paths of one kind (the frames of `relume render`); request.path is ignored.
void check_outputs(const OutputRequest& request, std::span<const std::filesystem::path> paths);

}  // namespace relume::cli
