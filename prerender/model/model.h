// A loaded glTF model, ready to pose and render: what the loader hands the layer renderer.
// Everything here is validated: indices are in range, images decoded, the node graph acyclic.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "relume/error.h"
#include "engine/image/cpu_image.h"

namespace relume::prerender {

// A bad model: names the file and the glTF path of what is wrong, e.g.
// "Duck.glb: meshes[2].primitives[0].attributes.NORMAL: accessor 7 reads past the end of bufferView 3".
class ModelError : public Error {
 public:
  ModelError(const std::filesystem::path& file, const std::string& gltf_path, const std::string& problem)
      : Error(ErrorKind::input,
              file.filename().string() + ": " + (gltf_path.empty() ? "" : gltf_path + ": ") + problem) {}
};

enum class UpAxis : uint8_t { y, z };  // glTF's +Y up (the standard), or +Z up (the seed's tile models)
enum class AlphaMode : uint8_t { opaque, mask, blend };
enum class Wrap : uint8_t { repeat, clamp_to_edge, mirrored_repeat };
enum class Filter : uint8_t { nearest, linear };

struct Texture {
  CpuImage image;  // RGBA8 as stored in the file (sRGB-encoded for colour textures)
  Wrap wrap_s = Wrap::repeat;
  Wrap wrap_t = Wrap::repeat;
  Filter mag_filter = Filter::linear;
  Filter min_filter = Filter::linear;
};

struct TextureRef {
  int32_t texture = -1;  // index into Model::textures; -1 = none
  // The vertex attribute that feeds this texture is MeshVertex::uv[slot] (texCoord set and
  // KHR_texture_transform already applied by the loader).
  uint32_t uv_slot = 0;
};

struct Material {
  std::string name;
  glm::vec4 base_color_factor{1.0f};  // linear
  TextureRef base_color;
  float metallic_factor = 1.0f;
  float roughness_factor = 1.0f;
  TextureRef metallic_roughness;  // G = roughness, B = metallic (glTF)
  AlphaMode alpha_mode = AlphaMode::opaque;
  float alpha_cutoff = 0.5f;
  bool double_sided = false;
  bool unlit = false;  // KHR_materials_unlit
};

struct MeshVertex {
  glm::vec3 position{0.0f};                              // model space (root of the scene, up axis converted to +Z)
  glm::vec3 normal{0.0f, 0.0f, 1.0f};                    // unit length, model space
  glm::vec4 color{1.0f};                                 // COLOR_0 (linear), white when absent
  glm::vec2 uv[2] = {glm::vec2(0.0f), glm::vec2(0.0f)};  // base colour, metallic-roughness
};

// Triangles of one material, counter-clockwise front faces in model space (winding already fixed
// for negative-scale nodes).
struct DrawBatch {
  uint32_t material = 0;  // index into Model::materials (a default material is appended when needed)
  std::vector<MeshVertex> vertices;
  std::vector<uint32_t> indices;  // triangle list
};

struct PosedModel {
  std::vector<DrawBatch> batches;
  glm::vec3 bounds_min{0.0f};  // of all vertex positions
  glm::vec3 bounds_max{0.0f};
};

struct AnimationInfo {
  std::string name;  // glTF name, or "animation<i>" when unnamed
  double duration_s = 0.0;
};

struct LoadOptions {
  UpAxis up_axis = UpAxis::y;
  uint64_t max_file_bytes = current_limits().file_bytes;        // any single file the model references
  uint32_t max_image_dimension = current_limits().image_side;  // each side of a texture
};

class Model {
 public:
  virtual ~Model() = default;
  virtual const std::vector<Material>& materials() const = 0;
  virtual const std::vector<Texture>& textures() const = 0;
  virtual const std::vector<AnimationInfo>& animations() const = 0;
  virtual const std::vector<std::string>& warnings() const = 0;
  // The default scene at time `time_s` of `animation` (nullopt = rest pose): node transforms,
  // skinning and morph targets applied on the CPU.
  virtual PosedModel pose(std::optional<size_t> animation, double time_s) const = 0;
};

// Loads .gltf (external or embedded buffers) or .glb; throws ModelError for anything invalid.
std::unique_ptr<Model> load_gltf(const std::filesystem::path& file, const LoadOptions& options = {});

}  // namespace relume::prerender
