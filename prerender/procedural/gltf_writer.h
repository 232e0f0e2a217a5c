// Building blocks for writing glTF 2.0 files in code (the demo's procedural models): one binary buffer,
// embedded as a base64 data URI, with its buffer views and accessors; images stored as PNG in the buffer.
// The caller assembles nodes, meshes, materials, skins and animations as JSON around it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/gtc/type_precision.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <nlohmann/json.hpp>

#include "engine/image/cpu_image.h"

namespace relume::prerender::gltf {

using nlohmann::json;

inline constexpr int kArrayBuffer = 34962;         // bufferView.target for vertex attributes
inline constexpr int kElementArrayBuffer = 34963;  // ... for indices

class Buffer {
 public:
  // Appends one bufferView, padded to 4 bytes (every accessor's component alignment); no target for
  // animation, skin and image data.
  size_t add_view(const void* data, size_t bytes, std::optional<int> target);
  size_t add_accessor(json accessor);

  // Float accessors (componentType FLOAT). With bounds, min/max are written as doubles equal to the
  // stored floats, so they are exact (glTF requires them on POSITION and animation inputs).
  size_t add_scalars(const std::vector<float>& values, bool with_bounds, std::optional<int> target = std::nullopt);
  size_t add_vec2s(const std::vector<glm::vec2>& values, std::optional<int> target = kArrayBuffer);
  size_t add_vec3s(const std::vector<glm::vec3>& values, bool with_bounds, std::optional<int> target = kArrayBuffer);
  size_t add_vec4s(const std::vector<glm::vec4>& values, std::optional<int> target = kArrayBuffer);
  size_t add_mat4s(const std::vector<glm::mat4>& values);  // column-major, as glm and glTF store them
  // JOINTS_0: unsigned short joint indices.
  size_t add_joints(const std::vector<glm::u16vec4>& values);
  // Triangle indices: unsigned short when every vertex index fits, else unsigned int.
  size_t add_indices(const std::vector<uint32_t>& indices, size_t vertex_count);
  // An image (RGBA8 or RGB8) encoded as PNG into the buffer: returns its images[] entry.
  json add_png_image(const CpuImage& image, const std::string& name);

  json buffer() const;  // the one buffers[] entry
  const json& views() const { return views_; }
  const json& accessors() const { return accessors_; }

 private:
  std::string bin_;
  json views_ = json::array();
  json accessors_ = json::array();
};

// A file's text: keys sorted (nlohmann's default), so the bytes depend only on the content.
std::string to_text(const json& gltf);

}  // namespace relume::prerender::gltf
