#include "engine/runtime/scene_runtime.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include <glm/common.hpp>

#include "engine/lighting/reference.h"
#include "engine/scene/paper_map.h"
#include "engine/scene/scene_lights.h"

namespace relume::runtime {

scene::Scene read_scene_file(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  if (ext == ".yaml" || ext == ".yml") {
    scene::PaperMap map = scene::read_paper_map_yaml(file);
    scene::PaperSceneOptions options;
    options.seed_assets = "..";  // maps/testMap.yaml: tile paths are relative to seed-assets/
    return scene::scene_from_paper_map(map, options);
  }
  return scene::read_scene_json(file);
}

SceneRuntime::SceneRuntime(const gpu::Device& device, const std::filesystem::path& scene_file, const PageDesc& pages)
    : SceneRuntime(device, read_scene_file(scene_file), scene_file, pages) {}

SceneRuntime::SceneRuntime(const gpu::Device& device, scene::Scene scene, const std::filesystem::path& scene_file,
                           const PageDesc& pages)
    : scene_(std::move(scene)), pages_(std::make_unique<SpritePages>(device, pages)) {
  load(scene_file);
}

void SceneRuntime::load(const std::filesystem::path& scene_file) {
  std::map<std::string, SpriteId> by_name;
  for (size_t i = 0; i < scene_.sprites.size(); ++i) {
    const scene::SceneSprite& s = scene_.sprites[i];
    const std::string field = "sprites[" + std::to_string(i) + "]";
    SpriteTexels texels;
    try {
      texels = load_sprite_texels(scene::sprite_folder(scene_file, s));
    } catch (const std::exception& e) {
      throw scene::SceneFormatError(scene_file, field, "sprite \"" + s.name + "\": " + e.what());
    }
    if (std::abs(texels.view_angle_deg - scene_.view.angle_deg) > 1e-6)
      throw scene::SceneFormatError(scene_file, field,
                                    "sprite \"" + s.name + "\" was pre-rendered at a view angle of " +
                                        std::to_string(texels.view_angle_deg) + " degrees, the scene's view is at " +
                                        std::to_string(scene_.view.angle_deg) + " (re-render it with --angle)");
    SpriteId id;
    try {
      id = pages_->add(s.name, texels);
    } catch (const std::invalid_argument& e) {
      throw scene::SceneFormatError(scene_file, field, e.what());
    }
    sprite_ids_.push_back(id);
    by_name[s.name] = id;
    texels_.push_back(std::move(texels));
  }
  for (size_t i = 0; i < scene_.objects.size(); ++i) {
    const scene::SceneObject& o = scene_.objects[i];
    auto it = by_name.find(o.sprite);
    if (it == by_name.end())  // parse_scene_json checks references already; a hand-built scene may not
      throw scene::SceneFormatError(scene_file, "objects[" + std::to_string(i) + "].sprite",
                                    "no sprite named \"" + o.sprite + "\"");
    DrawObject d{it->second, o.position, o.rotation_deg, {}};
    if (o.clip_box) d.clip = ClipBox{o.clip_box->min, o.clip_box->max};
    objects_.push_back(d);
    int32_t clip = -1;
    if (o.animation) {
      const PagedSprite& sprite = pages_->sprite(it->second);
      const std::optional<uint32_t> found = find_animation(sprite.animations, o.animation->name);
      if (!found) {
        const std::string names = animation_names(sprite.animations);
        throw scene::SceneFormatError(scene_file, "objects[" + std::to_string(i) + "].animation.name",
                                      "sprite \"" + o.sprite + "\" has no animation \"" + o.animation->name +
                                          "\" (it has " + (names.empty() ? std::string("none") : names) + ")");
      }
      clip = int32_t(*found);
    }
    object_clips_.push_back(clip);
  }
  lights_ = scene::lights_at(scene_, 0.0);
}

FrameDesc SceneRuntime::frame(uint32_t frame_number) { return frame_at(scene::frame_time_s(scene_, frame_number)); }

FrameDesc SceneRuntime::frame_at(double time_s) {
  lights_ = scene::lights_at(scene_, time_s);
  // Objects the viewer added or removed (objects() is editable) have no scene animation or path.
  for (size_t i = 0; i < objects_.size() && i < object_clips_.size() && i < scene_.objects.size(); ++i) {
    if (const std::optional<scene::ObjectPath>& path = scene_.objects[i].path) {
      const scene::PathPlacement at = scene::path_placement(*path, time_s);
      objects_[i].position = at.position;
      objects_[i].rotation_deg = scene_.objects[i].rotation_deg + (path->face_travel ? at.heading_deg : 0.0);
    }
    if (object_clips_[i] < 0) continue;
    const scene::SceneAnimation& a = *scene_.objects[i].animation;
    const AnimationClip& clip = pages_->sprite(objects_[i].sprite).animations[size_t(object_clips_[i])];
    objects_[i].pose = clip.first_pose + animation_frame_at(a.start_s + a.speed * time_s, clip.fps, clip.frames, a.loop);
  }
  FrameDesc f;
  f.view = {scene_.view.angle_deg, {scene_.view.center_x, scene_.view.center_y, 0.0}, scene_.view.zoom,
            scene_.view.placement};
  f.lights = &lights_;
  f.options = scene::lighting_options(scene_);
  f.specular = scene::specular_enabled(scene_);
  f.background = display_background(scene_);
  f.objects = objects_;
  return f;
}

CpuFrameDesc SceneRuntime::cpu_frame(const FrameDesc& frame, uint32_t width, uint32_t height) {
  cpu_objects_.clear();
  for (const DrawObject& d : frame.objects) {
    auto it = std::find(sprite_ids_.begin(), sprite_ids_.end(), d.sprite);
    if (it == sprite_ids_.end()) throw std::invalid_argument("scene runtime: an object's sprite is not this scene's");
    cpu_objects_.push_back({&texels_[size_t(it - sprite_ids_.begin())], d.position, d.rotation_deg, d.clip, d.pose});
  }
  CpuFrameDesc c;
  c.width = width, c.height = height;
  c.view = frame.view;
  c.lights = frame.lights;
  c.options = frame.options;
  c.specular = frame.specular;
  c.background = frame.background;
  c.objects = cpu_objects_;
  return c;
}

glm::vec3 display_background(const glm::dvec3& linear, bool extended_model) {
  glm::dvec3 b = linear;
  if (extended_model)
    for (int i = 0; i < 3; ++i) b[i] = lighting::srgb_encode(b[i]);
  return glm::clamp(glm::vec3(b), glm::vec3(0.0f), glm::vec3(1.0f));
}

glm::vec3 display_background(const scene::Scene& scene) {
  return display_background(scene.output.background, scene.lighting.model == scene::LightingModel::extended);
}

}  // namespace relume::runtime
