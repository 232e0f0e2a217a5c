// Internal to prerender/model: the validated, decoded glTF scene that pose() works from, and the
// steps of load_gltf() that live in separate translation units. tiny_gltf.h stays out of here: its
// types are only forward-declared.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "prerender/model/model.h"

namespace tinygltf {
class Model;
}

namespace relume::prerender::gltf {

// Caps on what a file can make us allocate beyond its own bytes (accessors with a bufferView are
// already bounded by the buffer they read).
inline constexpr uint64_t kMaxZeroAccessorValues = 1u << 24;  // count * components without a bufferView
inline constexpr uint64_t kMaxDecodedValues = 1u << 28;       // all accessor reads (they may alias one view)
inline constexpr uint64_t kMaxSceneVertices = 1u << 23;       // vertices of all mesh instances together

struct Context {
  std::filesystem::path file;  // for ModelError
  std::vector<std::string>* warnings = nullptr;
  bool quantization = false;  // KHR_mesh_quantization in extensionsUsed: wider attribute types allowed
  UpAxis up_axis = UpAxis::y;

  [[noreturn]] void fail(const std::string& gltf_path, const std::string& problem) const {
    throw ModelError(file, gltf_path, problem);
  }
  void warn(const std::string& message) const { warnings->push_back(message); }
};

struct MorphTarget {
  std::vector<glm::vec3> position;  // deltas; empty when the target has none
  std::vector<glm::vec3> normal;
};

// One glTF triangle primitive, decoded. Attributes are per vertex; `indices` is a triangle list.
struct Primitive {
  uint32_t material = 0;  // into Model::materials
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // empty: flat normals are computed after posing (glTF spec)
  std::vector<glm::vec4> colors;   // empty: white
  std::vector<glm::vec2> uv[2];    // MeshVertex::uv slots, texCoord set and KHR_texture_transform applied
  std::vector<glm::uvec4> joints;  // empty unless JOINTS_0/WEIGHTS_0 are present
  std::vector<glm::vec4> weights;
  uint32_t max_joint = 0;
  std::vector<MorphTarget> targets;
  std::vector<uint32_t> indices;
};

struct Mesh {
  std::vector<Primitive> primitives;
  std::vector<float> weights;  // default morph weights, one per target
  uint32_t target_count = 0;
};

struct Node {
  bool has_matrix = false;  // matrix nodes are never animated (validated)
  glm::mat4 matrix{1.0f};
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 scale{1.0f};
  std::vector<float> weights;  // morph weights: the node's, else the mesh's
  std::vector<uint32_t> children;
  int32_t mesh = -1;
  int32_t skin = -1;
};

struct Skin {
  std::vector<uint32_t> joints;
  std::vector<glm::mat4> inverse_bind;  // one per joint (identity when the file has none)
};

enum class Path : uint8_t { translation, rotation, scale, weights };
enum class Interpolation : uint8_t { linear, step, cubic_spline };

struct Channel {
  uint32_t node = 0;
  Path path = Path::translation;
  Interpolation interpolation = Interpolation::linear;
  uint32_t width = 3;        // floats per value: 3, 4 (rotation) or the morph target count
  std::vector<float> times;  // non-decreasing, finite
  // times.size() * width floats; CUBICSPLINE stores (in-tangent, value, out-tangent) per key.
  std::vector<float> values;
};

struct Animation {
  std::vector<Channel> channels;
};

struct Scene {
  std::vector<Node> nodes;
  std::vector<uint32_t> roots;  // of the scene that is rendered
  std::vector<Mesh> meshes;
  std::vector<Skin> skins;
  std::vector<Animation> animations;  // parallel to GltfModel::animations()
  UpAxis up_axis = UpAxis::y;
};

class GltfModel final : public Model {
 public:
  std::vector<Material> materials_;
  std::vector<Texture> textures_;
  std::vector<AnimationInfo> animations_;
  std::vector<std::string> warnings_;
  Scene scene_;

  const std::vector<Material>& materials() const override { return materials_; }
  const std::vector<Texture>& textures() const override { return textures_; }
  const std::vector<AnimationInfo>& animations() const override { return animations_; }
  const std::vector<std::string>& warnings() const override { return warnings_; }
  PosedModel pose(std::optional<size_t> animation, double time_s) const override;  // pose.cpp
};

// gltf_validate.cpp: every index, byte range, attribute format and the node graph; throws ModelError.
// After it, decoding can index and read without further range checks (values are checked there).
void validate(const tinygltf::Model& model, const Context& ctx);

// gltf_decode.cpp: materials, meshes, nodes, skins and animations into `out`; returns the glTF
// texture indices that out.textures_ must hold, in order (only textures our materials use).
std::vector<int> decode(const tinygltf::Model& model, const Context& ctx, GltfModel& out);

}  // namespace relume::prerender::gltf
