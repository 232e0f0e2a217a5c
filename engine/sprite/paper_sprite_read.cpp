#include "engine/sprite/paper_sprite.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "engine/core/text_file.h"
#include "engine/core/yaml_member.h"

namespace relume::sprite {

namespace {

// Field access that names the YAML path of whatever is missing or malformed.
struct YamlReader {
  const std::filesystem::path& file;

  YAML::Node at(const YAML::Node& node, const std::string& key, const std::string& path) const {
    if (!node.IsMap()) throw SpriteFormatError(file, path, "expected a mapping");
    YAML::Node value = yaml_member<SpriteFormatError>(node, key, file, path);
    if (!value) throw SpriteFormatError(file, path + "." + key, "missing");
    return value;
  }
  double number(const YAML::Node& node, const std::string& path) const {
    double v = 0.0;
    // as<double> throws YAML::BadConversion for non-scalars and for text that is not a number.
    try {
      if (!node.IsScalar()) throw SpriteFormatError(file, path, "expected a number");
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      throw SpriteFormatError(file, path, "expected a number, got '" + (node.IsScalar() ? node.Scalar() : "") + "'");
    }
    if (!std::isfinite(v)) throw SpriteFormatError(file, path, "not a finite number");
    return v;
  }
  std::string text(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar() || node.Scalar().empty()) throw SpriteFormatError(file, path, "expected a file name");
    return node.Scalar();
  }
  std::array<double, 3> vec3(const YAML::Node& node, const std::string& path) const {
    if (!node.IsSequence() || node.size() != 3) throw SpriteFormatError(file, path, "expected [x, y, z]");
    return {number(node[0], path + "[0]"), number(node[1], path + "[1]"), number(node[2], path + "[2]")};
  }
};

}  // namespace

SpriteMeta parse_paper_sprite_yaml(const std::string& text, const std::filesystem::path& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    // e.mark is 0-based; editors count from 1.
    throw SpriteFormatError(file, "line " + std::to_string(e.mark.line + 1), "not YAML: " + e.msg);
  }
  if (!root.IsMap()) throw SpriteFormatError(file, "(document)", "expected a mapping with 'sprite' and 'images'");
  YamlReader r{file};

  YAML::Node spr = r.at(root, "sprite", "");
  SpriteMeta meta;
  meta.generator = "awesome2D pre-renderer (sprite.yaml)";
  meta.source = file.parent_path().filename().string();
  meta.up_axis = "z";  // the paper's models are Z up; the field only documents how they were rendered
  meta.view_angle_deg = r.number(r.at(spr, "verticalAngle", "sprite"), "sprite.verticalAngle");
  if (!(meta.view_angle_deg >= 0.0 && meta.view_angle_deg <= 90.0))
    throw SpriteFormatError(file, "sprite.verticalAngle", "expected degrees in [0, 90]");

  YAML::Node size = r.at(spr, "size", "sprite");
  if (!size.IsSequence() || size.size() != 2) throw SpriteFormatError(file, "sprite.size", "expected [w, h]");
  for (int i = 0; i < 2; ++i) {
    double v = r.number(size[i], "sprite.size[" + std::to_string(i) + "]");
    if (!(v >= 1.0 && v <= 65536.0 && v == std::floor(v)))
      throw SpriteFormatError(file, "sprite.size[" + std::to_string(i) + "]", "expected a whole number of pixels >= 1");
    (i == 0 ? meta.width : meta.height) = uint32_t(v);
  }
  // The paper's sprites put the object origin at the image centre (docs/CONVENTIONS.md, "Pixels").
  meta.origin = {meta.width / 2.0, meta.height / 2.0};

  meta.pixels_per_unit = r.number(r.at(spr, "offsetScale", "sprite"), "sprite.offsetScale");
  if (!(meta.pixels_per_unit > 0.0)) throw SpriteFormatError(file, "sprite.offsetScale", "expected a number > 0");

  YAML::Node extents = r.at(spr, "posExtents", "sprite");
  std::array<double, 3> lo = r.vec3(r.at(extents, "min", "sprite.posExtents"), "sprite.posExtents.min");
  std::array<double, 3> hi = r.vec3(r.at(extents, "max", "sprite.posExtents"), "sprite.posExtents.max");
  for (int i = 0; i < 3; ++i) {
    if (!(hi[i] > lo[i]))
      throw SpriteFormatError(file, "sprite.posExtents", "axis " + std::to_string(i) + ": expected max > min");
    // Model units to world pixels: the original runtime scaled the box exactly so.
    meta.box_min[i] = meta.pixels_per_unit * lo[i];
    meta.box_max[i] = meta.pixels_per_unit * hi[i];
  }

  // The paper's encodings (README "Decoding"): 8-bit sRGB colour, rgb = n*0.5+0.5, offset in the box.
  // Bounds are the quantisation bounds: normals half a code (1/255 of [-1, 1]) on each axis, offsets
  // half a code of each axis's extent.
  double half_code_deg = std::sqrt(3.0) / 255.0 * (180.0 / M_PI);
  double d2 = 0.0;
  for (int i = 0; i < 3; ++i) d2 += std::pow(0.5 / 255.0 * (meta.box_max[i] - meta.box_min[i]), 2.0);
  meta.layers["diffuse"] = {"srgb8", 4, 8, 0.5, "1/255"};
  meta.layers["normal"] = {"rgb8", 3, 8, half_code_deg, "deg"};
  meta.layers["offset"] = {"rgb8-box", 3, 8, std::sqrt(d2), "px"};

  YAML::Node images = r.at(root, "images", "");
  if (!images.IsSequence() || images.size() == 0) throw SpriteFormatError(file, "images", "expected a list of facings");
  if (images.size() > kMaxPaperSpriteFacings)
    throw SpriteFormatError(file, "images", std::to_string(images.size()) + " facings; at most " +
                                                std::to_string(kMaxPaperSpriteFacings) + " are read");
  for (std::size_t i = 0; i < images.size(); ++i) {
    std::string path = "images[" + std::to_string(i) + "]";
    const YAML::Node& image = images[i];
    View view;
    view.facing_deg = r.number(r.at(image, "zRotation", path), path + ".zRotation");
    YAML::Node layers = r.at(image, "layers", path);
    for (const char* layer : {"diffuse", "normal", "offset"}) {
      std::string name = r.text(r.at(layers, layer, path + ".layers"), path + ".layers." + layer);
      if (!is_file_inside_folder(name))
        throw SpriteFormatError(file, path + ".layers." + layer, "must be a file inside the sprite folder");
      view.layers[layer] = {name, {0, 0, meta.width, meta.height}};
    }
    meta.views.push_back(std::move(view));
  }
  return meta;
}

SpriteMeta read_paper_sprite_yaml(const std::filesystem::path& file) {
  return parse_paper_sprite_yaml(read_text_file<SpriteFormatError>(file), file);
}

SpriteMeta read_sprite_folder(const std::filesystem::path& folder) {
  if (std::filesystem::exists(folder / "sprite.json")) return read_sprite_json(folder / "sprite.json");
  if (std::filesystem::exists(folder / "sprite.yaml")) return read_paper_sprite_yaml(folder / "sprite.yaml");
  throw SpriteFormatError(folder, "(folder)", "holds neither sprite.json nor sprite.yaml");
}

}  // namespace relume::sprite
