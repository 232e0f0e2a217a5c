#include "engine/sprite/paper_sprite.h"

#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

namespace relume::sprite {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("paper sprite: " + what); }

// The original stored every real as a 32-bit float; rounding first reproduces its digits exactly.
float as_float(double v, const char* what) {
  const auto f = float(v);
  if (!std::isfinite(f)) fail(std::string(what) + " is not a finite float");
  return f + 0.0f;  // -0 -> +0: no "-0.000000" or "_-0.png"
}

std::string printf_real(const char* format, double v, const char* what) {
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, format, double(as_float(v, what)));
  if (n < 0 || size_t(n) >= sizeof buf) {
    // %f of a float near FLT_MAX has 39 integer digits: still fits; anything else is a bug.
    fail(std::string(what) + " cannot be formatted");
  }
  return std::string(buf, size_t(n));
}

// A restricted set keeps the name a plain YAML scalar and a portable file name without quoting.
void check_model_name(std::string_view name) {
  auto alnum = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); };
  bool ok = !name.empty() && alnum(name.front());
  for (char c : name) ok = ok && (alnum(c) || c == '.' || c == '_' || c == '-');
  if (!ok) fail("model name \"" + std::string(name) + "\" must be [A-Za-z0-9] then [A-Za-z0-9._-]");
}

}  // namespace

std::string_view paper_layer_key(PaperLayer layer) {
  switch (layer) {
    case PaperLayer::diffuse: return "diffuse";
    case PaperLayer::normal: return "normal";
    case PaperLayer::offset: return "offset";
  }
  fail("unknown layer");
}

std::string paper_layer_file_name(std::string_view model_name, PaperLayer layer, double z_rotation) {
  check_model_name(model_name);
  std::string name(model_name);
  name += '_';
  name += paper_layer_key(layer);
  name += '_';
  name += printf_real("%g", z_rotation, "zRotation");
  name += ".png";
  return name;
}

std::string paper_sprite_yaml(const PaperSprite& s) {
  check_model_name(s.model_name);
  if (s.width == 0 || s.height == 0) fail("size must be non-zero");
  if (s.z_rotations.empty()) fail("no zRotation: a sprite needs at least one image");
  for (int i = 0; i < 3; ++i) {
    if (!(s.pos_min[i] <= s.pos_max[i])) fail("posExtents min > max (or NaN) on axis " + std::to_string(i));
  }

  auto real = [](double v, const char* what) { return printf_real("%f", v, what); };
  std::string y;
  y += "\xEF\xBB\xBF%YAML 1.1\n---\n";
  y += "sprite:\n";
  y += "  verticalAngle: " + real(s.vertical_angle, "verticalAngle") + "\n";
  y += "  size:\n";
  y += "  - " + std::to_string(s.width) + "\n";
  y += "  - " + std::to_string(s.height) + "\n";
  y += "  offsetScale: " + real(s.offset_scale, "offsetScale") + "\n";
  y += "  posExtents:\n";
  y += "    min:\n";
  for (int i = 0; i < 3; ++i) y += "    - " + real(s.pos_min[i], "posExtents.min") + "\n";
  y += "    max:\n";
  for (int i = 0; i < 3; ++i) y += "    - " + real(s.pos_max[i], "posExtents.max") + "\n";
  y += "images:\n";
  std::set<std::string> files;
  for (double z : s.z_rotations) {
    y += "- zRotation: " + real(z, "zRotation") + "\n";
    y += "  layers:\n";
    for (PaperLayer layer : {PaperLayer::diffuse, PaperLayer::normal, PaperLayer::offset}) {
      std::string file = paper_layer_file_name(s.model_name, layer, z);
      if (!files.insert(file).second) fail("two zRotations share the file name " + file);
      y += "    ";
      y += paper_layer_key(layer);
      y += ": " + file + "\n";
    }
  }
  return y;
}

}  // namespace relume::sprite
