// Decoding a validated glTF into the plain structs of gltf_scene.h: accessors read (normalized
// integers mapped as the spec says, sparse values applied, index values checked), materials with
// their UV sets and KHR_texture_transform, strips and fans turned into triangle lists, nodes, skins
// and animation channels.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>

#include <tiny_gltf.h>
#include <glm/gtc/type_ptr.hpp>

#include "prerender/model/gltf_scene.h"

namespace relume::prerender::gltf {
namespace {

std::string n(size_t value) { return std::to_string(value); }

template <class T>
T load(const unsigned char* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  return value;
}

// glTF's mapping of normalized integers to floats (signed values clamp at -1).
float to_float(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return load<float>(p);
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return normalized ? std::max(float(load<int8_t>(p)) / 127.0f, -1.0f) : float(load<int8_t>(p));
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? float(load<uint8_t>(p)) / 255.0f : float(load<uint8_t>(p));
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return normalized ? std::max(float(load<int16_t>(p)) / 32767.0f, -1.0f) : float(load<int16_t>(p));
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return normalized ? float(load<uint16_t>(p)) / 65535.0f : float(load<uint16_t>(p));
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return float(load<uint32_t>(p));
    default: return 0.0f;
  }
}

uint32_t to_uint(const unsigned char* p, int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return load<uint8_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return load<uint16_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return load<uint32_t>(p);
    default: return 0;
  }
}

struct Reader {
  const tinygltf::Model& m;
  const Context& ctx;
  uint64_t decoded = 0;  // values read so far: accessors may alias one bufferView many times

  // All components of accessor `index` (validated), count * components values.
  template <class T, class Convert>
  std::vector<T> read(int index, const std::string& path, Convert convert) {
    const tinygltf::Accessor& a = m.accessors[size_t(index)];
    size_t comp = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType)));
    size_t components = size_t(tinygltf::GetNumComponentsInType(uint32_t(a.type)));
    // Matrix columns start on 4-byte boundaries; a vector or scalar is one column.
    size_t rows = a.type == TINYGLTF_TYPE_MAT2   ? 2
                  : a.type == TINYGLTF_TYPE_MAT3 ? 3
                  : a.type == TINYGLTF_TYPE_MAT4 ? 4
                                                 : components;
    size_t column = rows == components ? rows * comp : (rows * comp + 3) / 4 * 4;
    auto offset = [&](size_t c) { return c / rows * column + c % rows * comp; };
    size_t element = components / rows * column;

    decoded += uint64_t(a.count) * components;
    if (decoded > kMaxDecodedValues)
      ctx.fail(path, "the file's accessors decode to more than " + n(kMaxDecodedValues) + " values");
    std::vector<T> out(a.count * components, T(0));
    if (a.bufferView >= 0) {
      const tinygltf::BufferView& view = m.bufferViews[size_t(a.bufferView)];
      const unsigned char* base = m.buffers[size_t(view.buffer)].data.data() + view.byteOffset + a.byteOffset;
      size_t stride = view.byteStride ? view.byteStride : element;
      for (size_t i = 0; i < a.count; ++i)
        for (size_t c = 0; c < components; ++c) out[i * components + c] = convert(base + i * stride + offset(c), a);
    }
    if (a.sparse.isSparse) {
      auto view_data = [&](int view_index, int byte_offset) {
        const tinygltf::BufferView& view = m.bufferViews[size_t(view_index)];
        return m.buffers[size_t(view.buffer)].data.data() + view.byteOffset + size_t(byte_offset);
      };
      const unsigned char* indices = view_data(a.sparse.indices.bufferView, a.sparse.indices.byteOffset);
      const unsigned char* values = view_data(a.sparse.values.bufferView, a.sparse.values.byteOffset);
      size_t index_size = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.sparse.indices.componentType)));
      for (size_t k = 0; k < size_t(a.sparse.count); ++k) {
        uint32_t target = to_uint(indices + k * index_size, a.sparse.indices.componentType);
        uint32_t previous = k ? to_uint(indices + (k - 1) * index_size, a.sparse.indices.componentType) : 0;
        if (target >= a.count || (k > 0 && target <= previous))
          ctx.fail(path, "accessor " + std::to_string(index) + ": sparse index " + std::to_string(target) +
                             " at position " + n(k) +
                             (target >= a.count ? " is not below count " + n(a.count) : " does not increase"));
        for (size_t c = 0; c < components; ++c)
          out[size_t(target) * components + c] = convert(values + k * element + offset(c), a);
      }
    }
    return out;
  }

  std::vector<float> floats(int index, const std::string& path) {
    return read<float>(index, path, [](const unsigned char* p, const tinygltf::Accessor& a) {
      return to_float(p, a.componentType, a.normalized);
    });
  }

  std::vector<uint32_t> uints(int index, const std::string& path) {
    return read<uint32_t>(
        index, path, [](const unsigned char* p, const tinygltf::Accessor& a) { return to_uint(p, a.componentType); });
  }

  template <int N>
  std::vector<glm::vec<N, float>> vecs(int index, const std::string& path) {
    std::vector<float> flat = floats(index, path);
    size_t components = size_t(tinygltf::GetNumComponentsInType(uint32_t(m.accessors[size_t(index)].type)));
    std::vector<glm::vec<N, float>> out(flat.size() / components, glm::vec<N, float>(1.0f));
    for (size_t i = 0; i < out.size(); ++i)
      for (size_t c = 0; c < std::min(components, size_t(N)); ++c) out[i][int(c)] = flat[i * components + c];
    for (float v : flat)
      if (!std::isfinite(v)) ctx.fail(path, "accessor " + std::to_string(index) + " holds a value that is not finite");
    return out;
  }
};

// The UV set a material slot samples and its KHR_texture_transform (uv' = T * R * S * uv).
struct UvSlot {
  int set = 0;
  bool transformed = false;
  glm::mat3 matrix{1.0f};
};

UvSlot uv_slot(const tinygltf::TextureInfo& info, const std::string& path, const Context& ctx) {
  UvSlot slot;
  slot.set = info.texCoord;
  auto it = info.extensions.find("KHR_texture_transform");
  if (it == info.extensions.end()) return slot;
  const tinygltf::Value& t = it->second;
  std::string tpath = path + ".extensions.KHR_texture_transform";
  if (!t.IsObject()) ctx.fail(tpath, "is not an object");
  auto number = [&](const tinygltf::Value& v, const std::string& what) {
    if (!v.IsNumber() || !std::isfinite(v.GetNumberAsDouble())) ctx.fail(tpath + "." + what, "is not a finite number");
    return float(v.GetNumberAsDouble());
  };
  auto vec2 = [&](const char* key, glm::vec2 value) {
    if (!t.Has(key)) return value;
    const tinygltf::Value& v = t.Get(key);
    if (!v.IsArray() || v.ArrayLen() != 2) ctx.fail(tpath + "." + key, "is not 2 numbers");
    return glm::vec2(number(v.Get(0), key), number(v.Get(1), key));
  };
  glm::vec2 offset = vec2("offset", glm::vec2(0.0f)), scale = vec2("scale", glm::vec2(1.0f));
  float rotation = t.Has("rotation") ? number(t.Get("rotation"), "rotation") : 0.0f;
  if (t.Has("texCoord")) {
    const tinygltf::Value& v = t.Get("texCoord");
    if (!v.IsInt() || v.GetNumberAsInt() < 0) ctx.fail(tpath + ".texCoord", "is not a non-negative integer");
    slot.set = v.GetNumberAsInt();
  }
  float c = std::cos(rotation), s = std::sin(rotation);
  glm::mat3 translate(1.0f), rotate(1.0f), scaling(1.0f);
  translate[2] = glm::vec3(offset, 1.0f);
  rotate[0] = glm::vec3(c, -s, 0.0f);  // glm columns: the spec's rows are (c, s, 0) and (-s, c, 0)
  rotate[1] = glm::vec3(s, c, 0.0f);
  scaling[0][0] = scale.x;
  scaling[1][1] = scale.y;
  slot.transformed = true;
  slot.matrix = translate * rotate * scaling;
  return slot;
}

struct Decoder {
  const tinygltf::Model& m;
  const Context& ctx;
  GltfModel& out;
  Reader reader{m, ctx};
  std::vector<std::array<UvSlot, 2>> uv_slots;  // per material
  std::map<int, int> texture_remap;             // glTF texture -> index into out.textures_
  std::vector<int> used_textures;
  bool default_material_used = false;

  TextureRef texture(const tinygltf::TextureInfo& info, uint32_t slot, const std::string& path) {
    if (info.index < 0) return {-1, slot};
    if (m.textures[size_t(info.index)].source < 0) {
      ctx.warn(path + ": texture " + std::to_string(info.index) + " has no PNG/JPEG source; ignored");
      return {-1, slot};
    }
    auto [it, added] = texture_remap.emplace(info.index, int(used_textures.size()));
    if (added) used_textures.push_back(info.index);
    return {it->second, slot};
  }

  void materials() {
    for (size_t i = 0; i < m.materials.size(); ++i) {
      const tinygltf::Material& src = m.materials[i];
      const tinygltf::PbrMetallicRoughness& pbr = src.pbrMetallicRoughness;
      std::string path = "materials[" + n(i) + "].pbrMetallicRoughness.";
      Material mat;
      mat.name = src.name;
      mat.base_color_factor = glm::vec4(float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]),
                                        float(pbr.baseColorFactor[2]), float(pbr.baseColorFactor[3]));
      mat.metallic_factor = float(pbr.metallicFactor);
      mat.roughness_factor = float(pbr.roughnessFactor);
      mat.base_color = texture(pbr.baseColorTexture, 0, path + "baseColorTexture");
      mat.metallic_roughness = texture(pbr.metallicRoughnessTexture, 1, path + "metallicRoughnessTexture");
      mat.alpha_mode = src.alphaMode == "MASK"    ? AlphaMode::mask
                       : src.alphaMode == "BLEND" ? AlphaMode::blend
                                                  : AlphaMode::opaque;
      mat.alpha_cutoff = float(src.alphaCutoff);
      mat.double_sided = src.doubleSided;
      mat.unlit = src.extensions.count("KHR_materials_unlit") > 0;
      out.materials_.push_back(mat);
      uv_slots.push_back({uv_slot(pbr.baseColorTexture, path + "baseColorTexture", ctx),
                          uv_slot(pbr.metallicRoughnessTexture, path + "metallicRoughnessTexture", ctx)});
    }
  }

  // Triangle list from the primitive's vertex order (its indices, or 0..count-1).
  std::vector<uint32_t> triangles(const std::vector<uint32_t>& order, int mode) const {
    std::vector<uint32_t> list;
    size_t count = order.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      list.assign(order.begin(), order.begin() + long(count / 3 * 3));
    } else if (count >= 3) {
      list.reserve((count - 2) * 3);
      for (size_t i = 0; i + 2 < count; ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_STRIP)  // {v_i, v_i+(1+i%2), v_i+(2-i%2)}
          list.insert(list.end(), {order[i], order[i + 1 + i % 2], order[i + 2 - i % 2]});
        else  // fan: {v_i+1, v_i+2, v_0}
          list.insert(list.end(), {order[i + 1], order[i + 2], order[0]});
      }
    }
    return list;
  }

  void meshes() {
    for (size_t mi = 0; mi < m.meshes.size(); ++mi) {
      const tinygltf::Mesh& src = m.meshes[mi];
      Mesh mesh;
      mesh.target_count = src.primitives.empty() ? 0 : uint32_t(src.primitives[0].targets.size());
      for (double w : src.weights) mesh.weights.push_back(float(w));
      mesh.weights.resize(mesh.target_count, 0.0f);
      for (size_t pi = 0; pi < src.primitives.size(); ++pi) {
        const tinygltf::Primitive& p = src.primitives[pi];
        std::string path = "meshes[" + n(mi) + "].primitives[" + n(pi) + "]";
        int mode = p.mode == -1 ? TINYGLTF_MODE_TRIANGLES : p.mode;
        static const char* kModeNames[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
        if (mode < TINYGLTF_MODE_TRIANGLES) {
          ctx.warn(path + ": mode " + kModeNames[mode] + " is not triangles; skipped");
          continue;
        }
        auto attribute = [&](const std::string& name) {
          auto it = p.attributes.find(name);
          return it == p.attributes.end() ? -1 : it->second;
        };
        std::string apath = path + ".attributes.";
        if (attribute("POSITION") < 0) {
          ctx.warn(path + ": no POSITION attribute; skipped");
          continue;
        }
        Primitive prim;
        if (p.material >= 0) {
          prim.material = uint32_t(p.material);
        } else {
          prim.material = uint32_t(m.materials.size());  // the default material, appended later
          default_material_used = true;
        }
        prim.positions = reader.vecs<3>(attribute("POSITION"), apath + "POSITION");
        size_t count = prim.positions.size();
        if (int a = attribute("NORMAL"); a >= 0) prim.normals = reader.vecs<3>(a, apath + "NORMAL");
        if (int a = attribute("COLOR_0"); a >= 0) prim.colors = reader.vecs<4>(a, apath + "COLOR_0");

        const Material* mat = p.material >= 0 ? &out.materials_[size_t(p.material)] : nullptr;
        for (uint32_t slot = 0; slot < 2; ++slot) {
          UvSlot uv = p.material >= 0 ? uv_slots[size_t(p.material)][slot] : UvSlot{};
          std::string name = "TEXCOORD_" + std::to_string(uv.set);
          int a = attribute(name);
          bool textured = mat && (slot == 0 ? mat->base_color : mat->metallic_roughness).texture >= 0;
          if (a < 0) {
            if (textured) ctx.warn(path + ": its material samples " + name + ", which the primitive lacks; UVs are 0");
            continue;
          }
          prim.uv[slot] = reader.vecs<2>(a, apath + name);
          if (uv.transformed)
            for (glm::vec2& t : prim.uv[slot]) t = glm::vec2(uv.matrix * glm::vec3(t, 1.0f));
        }

        int joints = attribute("JOINTS_0"), weights = attribute("WEIGHTS_0");
        if ((joints >= 0) != (weights >= 0))
          ctx.warn(path + ": JOINTS_0 without WEIGHTS_0 (or the reverse); not skinned");
        if (joints >= 0 && weights >= 0) {
          std::vector<uint32_t> j = reader.uints(joints, apath + "JOINTS_0");
          prim.joints.resize(count);
          for (size_t v = 0; v < count; ++v) {
            prim.joints[v] = glm::uvec4(j[v * 4], j[v * 4 + 1], j[v * 4 + 2], j[v * 4 + 3]);
            for (int c = 0; c < 4; ++c) prim.max_joint = std::max(prim.max_joint, prim.joints[v][c]);
          }
          prim.weights = reader.vecs<4>(weights, apath + "WEIGHTS_0");
        }
        if (attribute("JOINTS_1") >= 0)
          ctx.warn(path + ": JOINTS_1/WEIGHTS_1 ignored (4 influences per vertex are used)");

        for (size_t ti = 0; ti < p.targets.size(); ++ti) {
          MorphTarget target;
          std::string tpath = path + ".targets[" + n(ti) + "].";
          if (auto it = p.targets[ti].find("POSITION"); it != p.targets[ti].end())
            target.position = reader.vecs<3>(it->second, tpath + "POSITION");
          if (auto it = p.targets[ti].find("NORMAL"); it != p.targets[ti].end())
            target.normal = reader.vecs<3>(it->second, tpath + "NORMAL");
          prim.targets.push_back(std::move(target));
        }

        std::vector<uint32_t> order;
        if (p.indices >= 0) {
          order = reader.uints(p.indices, path + ".indices");
          for (size_t k = 0; k < order.size(); ++k)
            if (order[k] >= count)
              ctx.fail(path + ".indices", "index " + std::to_string(order[k]) + " at position " + n(k) +
                                              " is not below the vertex count " + n(count));
        } else {
          order.resize(count);
          for (size_t k = 0; k < count; ++k) order[k] = uint32_t(k);
        }
        prim.indices = triangles(order, mode);
        mesh.primitives.push_back(std::move(prim));
      }
      out.scene_.meshes.push_back(std::move(mesh));
    }
  }

  void nodes() {
    for (size_t i = 0; i < m.nodes.size(); ++i) {
      const tinygltf::Node& src = m.nodes[i];
      Node node;
      if (src.matrix.size() == 16) {
        float values[16];
        for (int k = 0; k < 16; ++k) values[k] = float(src.matrix[size_t(k)]);
        node.has_matrix = true;
        node.matrix = glm::make_mat4(values);  // glTF matrices are column-major, like glm's
      }
      if (src.translation.size() == 3)
        node.translation = glm::vec3(float(src.translation[0]), float(src.translation[1]), float(src.translation[2]));
      if (src.scale.size() == 3) node.scale = glm::vec3(float(src.scale[0]), float(src.scale[1]), float(src.scale[2]));
      if (src.rotation.size() == 4) {  // glTF stores x, y, z, w
        glm::quat q(float(src.rotation[3]), float(src.rotation[0]), float(src.rotation[1]), float(src.rotation[2]));
        node.rotation = glm::length(q) > 0.0f ? glm::normalize(q) : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
      }
      node.mesh = src.mesh;
      node.skin = src.skin;
      for (int c : src.children) node.children.push_back(uint32_t(c));
      if (src.mesh >= 0) {
        for (double w : src.weights) node.weights.push_back(float(w));
        if (node.weights.empty()) node.weights = out.scene_.meshes[size_t(src.mesh)].weights;
      }
      out.scene_.nodes.push_back(std::move(node));
    }
  }

  void skins() {
    for (size_t s = 0; s < m.skins.size(); ++s) {
      const tinygltf::Skin& src = m.skins[s];
      Skin skin;
      for (int j : src.joints) skin.joints.push_back(uint32_t(j));
      skin.inverse_bind.assign(skin.joints.size(), glm::mat4(1.0f));
      if (src.inverseBindMatrices >= 0) {
        std::string path = "skins[" + n(s) + "].inverseBindMatrices";
        std::vector<float> flat = reader.floats(src.inverseBindMatrices, path);
        for (size_t j = 0; j < skin.joints.size(); ++j) {
          skin.inverse_bind[j] = glm::make_mat4(flat.data() + j * 16);
          for (int k = 0; k < 16; ++k)
            if (!std::isfinite(flat[j * 16 + size_t(k)])) ctx.fail(path, "matrix " + n(j) + " is not finite");
        }
      }
      out.scene_.skins.push_back(std::move(skin));
    }
    // A mesh's joint indices must exist in the skin of every node that uses it.
    for (size_t i = 0; i < m.nodes.size(); ++i) {
      const Node& node = out.scene_.nodes[i];
      if (node.mesh < 0) continue;
      for (const Primitive& prim : out.scene_.meshes[size_t(node.mesh)].primitives) {
        if (prim.joints.empty()) continue;
        if (node.skin < 0) {
          ctx.warn("nodes[" + n(i) + "]: mesh " + std::to_string(node.mesh) +
                   " has joints but the node has no skin; not skinned");
          break;
        }
        size_t joints = out.scene_.skins[size_t(node.skin)].joints.size();
        if (prim.max_joint >= joints)
          ctx.fail("nodes[" + n(i) + "]", "mesh " + std::to_string(node.mesh) + " uses joint " +
                                              std::to_string(prim.max_joint) + " but skin " +
                                              std::to_string(node.skin) + " has " + n(joints) + " joints");
      }
    }
  }

  void animations() {
    for (size_t ai = 0; ai < m.animations.size(); ++ai) {
      const tinygltf::Animation& src = m.animations[ai];
      Animation anim;
      AnimationInfo info{src.name.empty() ? "animation" + n(ai) : src.name, 0.0};
      for (size_t ci = 0; ci < src.channels.size(); ++ci) {
        const tinygltf::AnimationChannel& c = src.channels[ci];
        if (c.target_node < 0) continue;
        const tinygltf::AnimationSampler& s = src.samplers[size_t(c.sampler)];
        std::string spath = "animations[" + n(ai) + "].samplers[" + std::to_string(c.sampler) + "]";
        Channel channel;
        channel.node = uint32_t(c.target_node);
        channel.path = c.target_path == "translation" ? Path::translation
                       : c.target_path == "rotation"  ? Path::rotation
                       : c.target_path == "scale"     ? Path::scale
                                                      : Path::weights;
        channel.interpolation = s.interpolation == "STEP"          ? Interpolation::step
                                : s.interpolation == "CUBICSPLINE" ? Interpolation::cubic_spline
                                                                   : Interpolation::linear;
        channel.width = channel.path == Path::rotation ? 4
                        : channel.path == Path::weights
                            ? out.scene_.meshes[size_t(out.scene_.nodes[channel.node].mesh)].target_count
                            : 3;
        channel.times = reader.floats(s.input, spath + ".input");
        for (size_t k = 0; k < channel.times.size(); ++k) {
          if (!std::isfinite(channel.times[k]) || channel.times[k] < 0.0f)
            ctx.fail(spath + ".input", "time " + n(k) + " is negative or not finite");
          if (k > 0 && channel.times[k] < channel.times[k - 1])
            ctx.fail(spath + ".input", "times decrease at keyframe " + n(k));
        }
        channel.values = reader.floats(s.output, spath + ".output");
        for (float v : channel.values)
          if (!std::isfinite(v)) ctx.fail(spath + ".output", "holds a value that is not finite");
        info.duration_s = std::max(info.duration_s, double(channel.times.back()));
        anim.channels.push_back(std::move(channel));
      }
      out.scene_.animations.push_back(std::move(anim));
      out.animations_.push_back(info);
    }
  }

  // The rendered scene: the default one, else the first, else every root node.
  void roots_and_limits() {
    if (!m.scenes.empty()) {
      const tinygltf::Scene& scene = m.scenes[size_t(std::max(m.defaultScene, 0))];
      for (int r : scene.nodes) out.scene_.roots.push_back(uint32_t(r));
    } else {
      std::vector<bool> child(m.nodes.size(), false);
      for (const tinygltf::Node& node : m.nodes)
        for (int c : node.children) child[size_t(c)] = true;
      for (size_t i = 0; i < m.nodes.size(); ++i)
        if (!child[i]) out.scene_.roots.push_back(uint32_t(i));
    }
    // Instancing multiplies vertices: bound what pose() will allocate.
    uint64_t vertices = 0, triangles = 0;
    std::vector<uint32_t> stack(out.scene_.roots.rbegin(), out.scene_.roots.rend());
    while (!stack.empty()) {
      const Node& node = out.scene_.nodes[stack.back()];
      stack.pop_back();
      if (node.mesh >= 0)
        for (const Primitive& prim : out.scene_.meshes[size_t(node.mesh)].primitives) {
          vertices += prim.normals.empty() ? prim.indices.size() : prim.positions.size();
          triangles += prim.indices.size() / 3;
        }
      if (vertices > kMaxSceneVertices)
        ctx.fail("", "the scene has more than " + n(kMaxSceneVertices) + " vertices (mesh instances together)");
      if (triangles > current_limits().triangles)
        ctx.fail("", "the scene has more than " + n(current_limits().triangles) + " triangles (mesh instances together), " +
                         limit_hint("triangles", current_limits().triangles));
      stack.insert(stack.end(), node.children.rbegin(), node.children.rend());
    }
    if (triangles == 0) ctx.fail("", "the scene has no triangles to render");
  }
};

}  // namespace

std::vector<int> decode(const tinygltf::Model& model, const Context& ctx, GltfModel& out) {
  Decoder d{model, ctx, out};
  out.scene_.up_axis = ctx.up_axis;
  d.materials();
  d.meshes();
  if (d.default_material_used) {
    Material fallback;  // glTF's default: white, metallic 1, roughness 1
    fallback.name = "default";
    fallback.metallic_roughness.uv_slot = 1;
    out.materials_.push_back(fallback);
  }
  d.nodes();
  d.skins();
  d.animations();
  d.roots_and_limits();
  return d.used_textures;
}

}  // namespace relume::prerender::gltf
