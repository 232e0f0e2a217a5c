#include "prerender/procedural/gltf_writer.h"

#include <algorithm>
#include <cstring>

namespace relume::prerender::gltf {

namespace {

std::string base64(const std::string& bytes) {
  static const char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 2]));
    out += kDigits[v >> 18 & 63];
    out += kDigits[v >> 12 & 63];
    out += i + 1 < bytes.size() ? kDigits[v >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

constexpr int kFloat = 5126, kUnsignedShort = 5123, kUnsignedInt = 5125;

}  // namespace

size_t Buffer::add_view(const void* data, size_t bytes, std::optional<int> target) {
  size_t offset = bin_.size();
  bin_.append(static_cast<const char*>(data), bytes);
  bin_.resize((bin_.size() + 3) / 4 * 4, '\0');
  json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}};
  if (target) view["target"] = *target;
  views_.push_back(std::move(view));
  return views_.size() - 1;
}

size_t Buffer::add_accessor(json accessor) {
  accessors_.push_back(std::move(accessor));
  return accessors_.size() - 1;
}

size_t Buffer::add_scalars(const std::vector<float>& values, bool with_bounds, std::optional<int> target) {
  size_t view = add_view(values.data(), values.size() * sizeof(float), target);
  json a = {{"bufferView", view}, {"componentType", kFloat}, {"count", values.size()}, {"type", "SCALAR"}};
  if (with_bounds && !values.empty()) {
    auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    a["min"] = {double(*lo)};
    a["max"] = {double(*hi)};
  }
  return add_accessor(std::move(a));
}

size_t Buffer::add_vec2s(const std::vector<glm::vec2>& values, std::optional<int> target) {
  size_t view = add_view(values.data(), values.size() * sizeof(glm::vec2), target);
  return add_accessor({{"bufferView", view}, {"componentType", kFloat}, {"count", values.size()}, {"type", "VEC2"}});
}

size_t Buffer::add_vec3s(const std::vector<glm::vec3>& values, bool with_bounds, std::optional<int> target) {
  size_t view = add_view(values.data(), values.size() * sizeof(glm::vec3), target);
  json a = {{"bufferView", view}, {"componentType", kFloat}, {"count", values.size()}, {"type", "VEC3"}};
  if (with_bounds && !values.empty()) {
    glm::vec3 lo = values[0], hi = values[0];
    for (const glm::vec3& v : values) {
      lo = glm::min(lo, v);
      hi = glm::max(hi, v);
    }
    a["min"] = {double(lo.x), double(lo.y), double(lo.z)};
    a["max"] = {double(hi.x), double(hi.y), double(hi.z)};
  }
  return add_accessor(std::move(a));
}

size_t Buffer::add_vec4s(const std::vector<glm::vec4>& values, std::optional<int> target) {
  size_t view = add_view(values.data(), values.size() * sizeof(glm::vec4), target);
  return add_accessor({{"bufferView", view}, {"componentType", kFloat}, {"count", values.size()}, {"type", "VEC4"}});
}

size_t Buffer::add_mat4s(const std::vector<glm::mat4>& values) {
  size_t view = add_view(values.data(), values.size() * sizeof(glm::mat4), std::nullopt);
  return add_accessor({{"bufferView", view}, {"componentType", kFloat}, {"count", values.size()}, {"type", "MAT4"}});
}

size_t Buffer::add_joints(const std::vector<glm::u16vec4>& values) {
  size_t view = add_view(values.data(), values.size() * sizeof(glm::u16vec4), kArrayBuffer);
  return add_accessor(
      {{"bufferView", view}, {"componentType", kUnsignedShort}, {"count", values.size()}, {"type", "VEC4"}});
}

size_t Buffer::add_indices(const std::vector<uint32_t>& indices, size_t vertex_count) {
  bool shorts = vertex_count <= 65535;
  std::string bytes;
  for (uint32_t i : indices) {
    if (shorts) {
      auto s = uint16_t(i);
      bytes.append(reinterpret_cast<const char*>(&s), 2);
    } else {
      bytes.append(reinterpret_cast<const char*>(&i), 4);
    }
  }
  size_t view = add_view(bytes.data(), bytes.size(), kElementArrayBuffer);
  return add_accessor({{"bufferView", view},
                       {"componentType", shorts ? kUnsignedShort : kUnsignedInt},
                       {"count", indices.size()},
                       {"type", "SCALAR"}});
}

json Buffer::add_png_image(const CpuImage& image, const std::string& name) {
  std::vector<std::byte> png = encode_png_memory(image, name);
  size_t view = add_view(png.data(), png.size(), std::nullopt);
  return {{"name", name}, {"bufferView", view}, {"mimeType", "image/png"}};
}

json Buffer::buffer() const {
  return {{"byteLength", bin_.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin_)}};
}

std::string to_text(const json& gltf) { return gltf.dump(1) + "\n"; }

}  // namespace relume::prerender::gltf
