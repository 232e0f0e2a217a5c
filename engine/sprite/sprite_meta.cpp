#include "engine/sprite/sprite_meta.h"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace relume::sprite {

using Json = nlohmann::ordered_json;

namespace {

Json rect_json(const PixelRect& r) { return Json::array({r.x, r.y, r.w, r.h}); }

}  // namespace

std::string to_json(const SpriteMeta& meta) {
  Json j;
  j["format"] = kFormatName;
  j["version"] = meta.version;
  j["generator"] = meta.generator;
  j["source"] = meta.source;
  j["view"] = {{"angle_deg", meta.view_angle_deg}, {"pixels_per_unit", meta.pixels_per_unit}, {"up_axis", meta.up_axis}};
  j["size"] = {meta.width, meta.height};
  j["origin"] = meta.origin;
  j["box"] = {{"min", meta.box_min}, {"max", meta.box_max}, {"unit", "world px, relative to the origin"}};
  j["supersample"] = meta.supersample;
  j["normal_convention"] = meta.normal_convention;
  Json layers = Json::object();
  for (const auto& [name, info] : meta.layers)
    layers[name] = {{"encoding", info.encoding}, {"channels", info.channels}, {"bits", info.bits},
                    {"max_error", info.max_error}, {"error_unit", info.error_unit}};
  j["layers"] = layers;
  Json animations = Json::array();
  for (const Animation& a : meta.animations)
    animations.push_back({{"name", a.name}, {"fps", a.fps}, {"frames", a.frames}, {"duration_s", a.duration_s}});
  j["animations"] = animations;
  Json views = Json::array();
  for (const View& v : meta.views) {
    Json view = {{"facing_deg", v.facing_deg}};
    if (v.animation) view["animation"] = *v.animation;
    view["frame"] = v.frame;
    view["time_s"] = v.time_s;
    Json images = Json::object();
    for (const auto& [layer, image] : v.layers) images[layer] = {{"file", image.file}, {"rect", rect_json(image.rect)}};
    view["layers"] = images;
    views.push_back(view);
  }
  j["views"] = views;
  if (meta.texturepacker) j["texturepacker"] = *meta.texturepacker;
  return j.dump(2) + "\n";
}

namespace {

// Field access that names the JSON path of whatever is missing or malformed.
struct Reader {
  const std::filesystem::path& file;

  const Json& at(const Json& j, const std::string& key, const std::string& path) const {
    if (!j.is_object()) throw SpriteFormatError(file, path, "expected an object");
    auto it = j.find(key);
    if (it == j.end()) throw SpriteFormatError(file, path.empty() ? key : path + "." + key, "missing");
    return *it;
  }
  template <typename T>
  T get(const Json& j, const std::string& key, const std::string& path) const {
    const Json& value = at(j, key, path);
    try {
      return value.get<T>();
    } catch (const nlohmann::json::exception& e) {
      throw SpriteFormatError(file, path.empty() ? key : path + "." + key, std::string("wrong type: ") + e.what());
    }
  }
};

}  // namespace

SpriteMeta parse_sprite_json(const std::string& text, const std::filesystem::path& file) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw SpriteFormatError(file, "(document)", std::string("not valid JSON: ") + e.what());
  }
  Reader r{file};
  if (r.get<std::string>(j, "format", "") != kFormatName)
    throw SpriteFormatError(file, "format", std::string("expected \"") + kFormatName + "\"");
  SpriteMeta meta;
  meta.version = r.get<int>(j, "version", "");
  if (meta.version != kFormatVersion)
    throw SpriteFormatError(file, "version", "version " + std::to_string(meta.version) + " is not supported (this build reads " +
                                                 std::to_string(kFormatVersion) + ")");
  meta.generator = r.get<std::string>(j, "generator", "");
  meta.source = r.get<std::string>(j, "source", "");
  const Json& view = r.at(j, "view", "");
  meta.view_angle_deg = r.get<double>(view, "angle_deg", "view");
  if (!(meta.view_angle_deg >= 0.0 && meta.view_angle_deg <= 90.0))
    throw SpriteFormatError(file, "view.angle_deg", "must lie in 0..90");
  meta.pixels_per_unit = r.get<double>(view, "pixels_per_unit", "view");
  meta.up_axis = r.get<std::string>(view, "up_axis", "view");
  auto size = r.get<std::array<uint32_t, 2>>(j, "size", "");
  meta.width = size[0];
  meta.height = size[1];
  if (meta.width == 0 || meta.height == 0) throw SpriteFormatError(file, "size", "must be positive");
  meta.origin = r.get<std::array<double, 2>>(j, "origin", "");
  const Json& box = r.at(j, "box", "");
  meta.box_min = r.get<std::array<double, 3>>(box, "min", "box");
  meta.box_max = r.get<std::array<double, 3>>(box, "max", "box");
  for (int i = 0; i < 3; ++i)
    if (!(meta.box_max[i] > meta.box_min[i])) throw SpriteFormatError(file, "box", "max must exceed min on every axis");
  meta.supersample = r.get<uint32_t>(j, "supersample", "");
  meta.normal_convention = r.get<std::string>(j, "normal_convention", "");

  const Json& layers = r.at(j, "layers", "");
  if (!layers.is_object() || layers.empty()) throw SpriteFormatError(file, "layers", "expected a non-empty object");
  for (const auto& [name, info] : layers.items()) {
    std::string path = "layers." + name;
    meta.layers[name] = {r.get<std::string>(info, "encoding", path), r.get<uint32_t>(info, "channels", path),
                         r.get<uint32_t>(info, "bits", path), r.get<double>(info, "max_error", path),
                         r.get<std::string>(info, "error_unit", path)};
  }
  const Json& animations = r.at(j, "animations", "");
  for (size_t i = 0; i < animations.size(); ++i) {
    std::string path = "animations[" + std::to_string(i) + "]";
    meta.animations.push_back({r.get<std::string>(animations[i], "name", path), r.get<double>(animations[i], "fps", path),
                               r.get<uint32_t>(animations[i], "frames", path),
                               r.get<double>(animations[i], "duration_s", path)});
  }
  const Json& views = r.at(j, "views", "");
  if (!views.is_array() || views.empty()) throw SpriteFormatError(file, "views", "expected a non-empty array");
  for (size_t i = 0; i < views.size(); ++i) {
    std::string path = "views[" + std::to_string(i) + "]";
    const Json& v = views[i];
    View out;
    out.facing_deg = r.get<double>(v, "facing_deg", path);
    if (v.contains("animation")) out.animation = r.get<std::string>(v, "animation", path);
    out.frame = r.get<uint32_t>(v, "frame", path);
    out.time_s = r.get<double>(v, "time_s", path);
    const Json& images = r.at(v, "layers", path);
    for (const auto& [layer, image] : images.items()) {
      std::string image_path = path + ".layers." + layer;
      if (!meta.layers.count(layer)) throw SpriteFormatError(file, image_path, "layer is not declared in \"layers\"");
      auto rect = r.get<std::array<uint32_t, 4>>(image, "rect", image_path);
      if (rect[2] != meta.width || rect[3] != meta.height)
        throw SpriteFormatError(file, image_path + ".rect", "must be " + std::to_string(meta.width) + "x" +
                                                                std::to_string(meta.height) + " (the sprite size)");
      std::string file_name = r.get<std::string>(image, "file", image_path);
      std::filesystem::path relative(file_name);
      if (file_name.empty() || relative.is_absolute() || relative.lexically_normal().string().starts_with(".."))
        throw SpriteFormatError(file, image_path + ".file", "must be a path inside the sprite folder");
      out.layers[layer] = {file_name, {rect[0], rect[1], rect[2], rect[3]}};
    }
    meta.views.push_back(std::move(out));
  }
  if (j.contains("texturepacker")) meta.texturepacker = r.get<std::string>(j, "texturepacker", "");
  return meta;
}

SpriteMeta read_sprite_json(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SpriteFormatError(file, "(file)", "cannot open");
  std::stringstream text;
  text << in.rdbuf();
  return parse_sprite_json(text.str(), file);
}

}  // namespace relume::sprite
