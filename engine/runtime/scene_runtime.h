// A scene file on the GPU: every sprite it names loaded into sprite pages, its objects as draw
// objects, and per frame the view and the lights at that frame's time. What `relume render`,
// `relume view` and `relume demo` draw.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "engine/lighting/lights.h"
#include "engine/runtime/reference_frame.h"
#include "engine/runtime/renderer.h"
#include "engine/runtime/sprite_pages.h"
#include "engine/scene/scene.h"

namespace relume::runtime {

// Reads a JSON scene (docs/SCENE_FORMAT.md) or, for a .yaml file, the paper's map (testMap.yaml) as a
// scene whose sprite paths resolve against the map's seed-assets folder. Errors name file and field.
scene::Scene read_scene_file(const std::filesystem::path& file);

class SceneRuntime {
 public:
  // Loads every sprite (errors: scene::SceneFormatError naming the scene file, the sprite entry and
  // the underlying problem; a sprite rendered at another view angle than the scene's is refused).
  SceneRuntime(const gpu::Device& device, const std::filesystem::path& scene_file, const PageDesc& pages = {});
  SceneRuntime(const gpu::Device& device, scene::Scene scene, const std::filesystem::path& scene_file,
               const PageDesc& pages = {});

  // The frame at frame_number / fps seconds: lights moved along their paths. The returned FrameDesc
  // points into this object (lights, objects); it stays valid until the next call.
  FrameDesc frame(uint32_t frame_number);
  FrameDesc frame_at(double time_s);

  scene::Scene& scene() { return scene_; }
  const scene::Scene& scene() const { return scene_; }
  const SpritePages& pages() const { return *pages_; }
  std::vector<DrawObject>& objects() { return objects_; }
  // Lights as the scene states them at time_s, before any interactive edits (the viewer adds its own).
  lighting::LightSet& lights() { return lights_; }

  // The sprites' texels as loaded, on the CPU (by scene.sprites index), and a frame's CPU twin for the
  // double-precision reference and the GL2 path. The CpuFrameDesc points into this object and `frame`.
  const std::vector<SpriteTexels>& texels() const { return texels_; }
  CpuFrameDesc cpu_frame(const FrameDesc& frame, uint32_t width, uint32_t height);

 private:
  void load(const std::filesystem::path& scene_file);

  scene::Scene scene_;
  std::unique_ptr<SpritePages> pages_;
  std::vector<SpriteId> sprite_ids_;  // by scene.sprites index
  std::vector<SpriteTexels> texels_;  // by scene.sprites index
  std::vector<CpuObject> cpu_objects_;
  std::vector<DrawObject> objects_;
  std::vector<int32_t> object_clips_;  // by scene.objects index: the animation it plays, -1 none
  lighting::LightSet lights_;
};

// The background colour the renderer writes (display-encoded) for a linear background colour: sRGB-encoded
// in the extended model, as it is in the paper's; clamped to [0, 1].
glm::vec3 display_background(const glm::dvec3& linear, bool extended_model);
glm::vec3 display_background(const scene::Scene& scene);

}  // namespace relume::runtime
