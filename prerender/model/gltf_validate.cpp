// Structural validation of a parsed glTF (tinygltf 2.7 checks none of this): object indices, byte
// ranges of bufferViews and accessors, attribute formats, and the node graph. Errors name the glTF
// path where the problem is seen, e.g. "meshes[2].primitives[0].attributes.NORMAL".
#include <algorithm>
#include <cmath>
#include <limits>

#include <tiny_gltf.h>

#include "prerender/model/gltf_scene.h"

namespace relume::prerender::gltf {
namespace {

// An accessor format: component type plus the normalized flag.
struct Format {
  int component;
  bool normalized;
};
constexpr Format kFloat{TINYGLTF_COMPONENT_TYPE_FLOAT, false};
constexpr Format kByte{TINYGLTF_COMPONENT_TYPE_BYTE, false}, kByteN{TINYGLTF_COMPONENT_TYPE_BYTE, true};
constexpr Format kUByte{TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, false},
    kUByteN{TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, true};
constexpr Format kShort{TINYGLTF_COMPONENT_TYPE_SHORT, false}, kShortN{TINYGLTF_COMPONENT_TYPE_SHORT, true};
constexpr Format kUShort{TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, false},
    kUShortN{TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, true};
constexpr Format kUInt{TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, false};

size_t component_size(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;  // INT and DOUBLE are not glTF 2.0 accessor types
  }
}

const char* type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT2: return "MAT2";
    case TINYGLTF_TYPE_MAT3: return "MAT3";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return "?";
  }
}

std::string n(size_t value) { return std::to_string(value); }

struct Validator {
  const tinygltf::Model& m;
  const Context& ctx;
  std::vector<bool> accessor_ok;

  template <class Array>
  void index(int i, const Array& array, const std::string& path, const char* what) const {
    if (i < 0 || size_t(i) >= array.size())
      ctx.fail(path,
               std::string(what) + " " + std::to_string(i) + " does not exist (the file has " + n(array.size()) + ")");
  }

  void buffer_views() const {
    for (size_t i = 0; i < m.bufferViews.size(); ++i) {
      const tinygltf::BufferView& view = m.bufferViews[i];
      std::string path = "bufferViews[" + n(i) + "]";
      index(view.buffer, m.buffers, path + ".buffer", "buffer");
      size_t size = m.buffers[size_t(view.buffer)].data.size();
      if (view.byteLength == 0) ctx.fail(path + ".byteLength", "is 0");
      if (view.byteOffset > size || view.byteLength > size - view.byteOffset)
        ctx.fail(path, "bytes " + n(view.byteOffset) + ".." + n(view.byteOffset) + "+" + n(view.byteLength) +
                           " run past the end of buffer " + n(size_t(view.buffer)) + " (" + n(size) + " bytes)");
      if (view.byteStride != 0 && (view.byteStride < 4 || view.byteStride > 252 || view.byteStride % 4 != 0))
        ctx.fail(path + ".byteStride", n(view.byteStride) + " is not a multiple of 4 in 4..252");
    }
  }

  // Byte ranges of one accessor, checked once; `path` is where it is used, for the message.
  void accessor(int i, const std::string& path) {
    index(i, m.accessors, path, "accessor");
    if (accessor_ok[size_t(i)]) return;
    const tinygltf::Accessor& a = m.accessors[size_t(i)];
    std::string name = "accessor " + std::to_string(i);
    size_t comp = component_size(a.componentType);
    int components = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    if (comp == 0) ctx.fail(path, name + " has invalid componentType " + std::to_string(a.componentType));
    if (components <= 0) ctx.fail(path, name + " has an invalid type");
    if (a.count == 0) ctx.fail(path, name + " has count 0");
    size_t element = comp * size_t(components);
    // Matrix columns start on 4-byte boundaries (MAT2/MAT3 of bytes, MAT3 of shorts).
    if (a.type == TINYGLTF_TYPE_MAT2 && comp == 1) element = 8;
    if (a.type == TINYGLTF_TYPE_MAT3 && comp == 1) element = 12;
    if (a.type == TINYGLTF_TYPE_MAT3 && comp == 2) element = 24;
    if (a.normalized &&
        (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT || a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
      ctx.fail(path, name + " is normalized but its components are not 8 or 16-bit integers");

    if (a.bufferView >= 0) {
      index(a.bufferView, m.bufferViews, path, (name + " refers to bufferView").c_str());
      const tinygltf::BufferView& view = m.bufferViews[size_t(a.bufferView)];
      if (view.byteStride != 0 && view.byteStride < element)
        ctx.fail(path, name + ": byteStride " + n(view.byteStride) + " of bufferView " + std::to_string(a.bufferView) +
                           " is smaller than its element size " + n(element));
      size_t stride = view.byteStride ? view.byteStride : element;
      // offset + stride * (count - 1) + element <= byteLength, without overflow for any count.
      bool fits = a.byteOffset <= view.byteLength && element <= view.byteLength - a.byteOffset &&
                  (a.count - 1) <= (view.byteLength - a.byteOffset - element) / stride;
      if (!fits) ctx.fail(path, name + " reads past the end of bufferView " + std::to_string(a.bufferView));
    } else if (a.count > kMaxZeroAccessorValues / size_t(components)) {
      ctx.fail(path, name + " has no bufferView and count " + n(a.count) + " (limit " +
                         n(kMaxZeroAccessorValues / size_t(components)) + ")");
    }

    if (a.sparse.isSparse) {
      int count = a.sparse.count;
      if (count < 1 || size_t(count) > a.count)
        ctx.fail(path, name + ": sparse.count " + std::to_string(count) + " is outside 1.." + n(a.count));
      auto fits = [&](int view_index, int offset, size_t bytes, const char* what) {
        index(view_index, m.bufferViews, path, (name + ": sparse." + what + " refers to bufferView").c_str());
        const tinygltf::BufferView& view = m.bufferViews[size_t(view_index)];
        if (offset < 0 || size_t(offset) > view.byteLength || bytes > view.byteLength - size_t(offset))
          ctx.fail(path, name + ": sparse." + what + " read past the end of bufferView " + std::to_string(view_index));
      };
      int index_type = a.sparse.indices.componentType;
      if (index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
          index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        ctx.fail(path, name + ": sparse.indices.componentType " + std::to_string(index_type) +
                           " is not an unsigned integer type");
      fits(a.sparse.indices.bufferView, a.sparse.indices.byteOffset, size_t(count) * component_size(index_type),
           "indices");
      fits(a.sparse.values.bufferView, a.sparse.values.byteOffset, size_t(count) * element, "values");
    }
    accessor_ok[size_t(i)] = true;
  }

  // An accessor used with a given meaning: its type and one of the allowed formats.
  void typed(int i, const std::string& path, std::initializer_list<int> types, std::initializer_list<Format> formats) {
    accessor(i, path);
    const tinygltf::Accessor& a = m.accessors[size_t(i)];
    if (std::find(types.begin(), types.end(), a.type) == types.end())
      ctx.fail(path, "accessor " + std::to_string(i) + " has type " + type_name(a.type) + ", expected " +
                         type_name(*types.begin()));
    for (Format f : formats)
      if (f.component == a.componentType && f.normalized == a.normalized) return;
    ctx.fail(path, "accessor " + std::to_string(i) + " has componentType " + std::to_string(a.componentType) +
                       (a.normalized ? " (normalized)" : "") + ", which this attribute does not allow");
  }

  void attribute(const std::string& semantic, int i, const std::string& path) {
    bool q = ctx.quantization;
    if (semantic == "POSITION") {
      if (q)
        typed(i, path, {TINYGLTF_TYPE_VEC3},
              {kFloat, kByte, kByteN, kUByte, kUByteN, kShort, kShortN, kUShort, kUShortN});
      else
        typed(i, path, {TINYGLTF_TYPE_VEC3}, {kFloat});
    } else if (semantic == "NORMAL") {
      if (q)
        typed(i, path, {TINYGLTF_TYPE_VEC3}, {kFloat, kByteN, kShortN});
      else
        typed(i, path, {TINYGLTF_TYPE_VEC3}, {kFloat});
    } else if (semantic == "TANGENT") {
      if (q)
        typed(i, path, {TINYGLTF_TYPE_VEC4}, {kFloat, kByteN, kShortN});
      else
        typed(i, path, {TINYGLTF_TYPE_VEC4}, {kFloat});
    } else if (semantic.rfind("TEXCOORD_", 0) == 0) {
      if (q)
        typed(i, path, {TINYGLTF_TYPE_VEC2},
              {kFloat, kUByteN, kUShortN, kByte, kByteN, kUByte, kShort, kShortN, kUShort});
      else
        typed(i, path, {TINYGLTF_TYPE_VEC2}, {kFloat, kUByteN, kUShortN});
    } else if (semantic.rfind("COLOR_", 0) == 0) {
      typed(i, path, {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4}, {kFloat, kUByteN, kUShortN});
    } else if (semantic.rfind("JOINTS_", 0) == 0) {
      typed(i, path, {TINYGLTF_TYPE_VEC4}, {kUByte, kUShort});
    } else if (semantic.rfind("WEIGHTS_", 0) == 0) {
      typed(i, path, {TINYGLTF_TYPE_VEC4}, {kFloat, kUByteN, kUShortN});
    } else {
      accessor(i, path);  // application-specific (_NAME) attributes: only the byte range matters
    }
  }

  void meshes() {
    for (size_t mi = 0; mi < m.meshes.size(); ++mi) {
      const tinygltf::Mesh& mesh = m.meshes[mi];
      size_t targets = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
      for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
        const tinygltf::Primitive& p = mesh.primitives[pi];
        std::string path = "meshes[" + n(mi) + "].primitives[" + n(pi) + "]";
        if (p.mode < -1 || p.mode > TINYGLTF_MODE_TRIANGLE_FAN)
          ctx.fail(path + ".mode", std::to_string(p.mode) + " is not a glTF mode");
        if (p.material != -1) index(p.material, m.materials, path + ".material", "material");
        size_t count = 0;
        for (const auto& [semantic, i] : p.attributes) {
          std::string apath = path + ".attributes." + semantic;
          attribute(semantic, i, apath);
          size_t c = m.accessors[size_t(i)].count;
          if (count != 0 && c != count)
            ctx.fail(apath,
                     "accessor " + std::to_string(i) + " has " + n(c) + " elements, other attributes have " + n(count));
          count = c;
        }
        if (p.indices != -1) typed(p.indices, path + ".indices", {TINYGLTF_TYPE_SCALAR}, {kUByte, kUShort, kUInt});
        if (p.targets.size() != targets)
          ctx.fail(path + ".targets", n(p.targets.size()) + " morph targets, the first primitive has " + n(targets));
        for (size_t ti = 0; ti < p.targets.size(); ++ti) {
          for (const auto& [semantic, i] : p.targets[ti]) {
            std::string tpath = path + ".targets[" + n(ti) + "]." + semantic;
            bool q = ctx.quantization;
            if (semantic == "POSITION" && q)
              typed(i, tpath, {TINYGLTF_TYPE_VEC3}, {kFloat, kByte, kByteN, kShort, kShortN});
            else if ((semantic == "NORMAL" || semantic == "TANGENT") && q)
              typed(i, tpath, {TINYGLTF_TYPE_VEC3}, {kFloat, kByteN, kShortN});
            else if (semantic == "POSITION" || semantic == "NORMAL" || semantic == "TANGENT")
              typed(i, tpath, {TINYGLTF_TYPE_VEC3}, {kFloat});
            else
              accessor(i, tpath);
            if (count != 0 && m.accessors[size_t(i)].count != count)
              ctx.fail(tpath, "accessor " + std::to_string(i) + " has " + n(m.accessors[size_t(i)].count) +
                                  " elements, the primitive has " + n(count));
          }
        }
      }
      if (!mesh.weights.empty() && mesh.weights.size() != targets)
        ctx.fail("meshes[" + n(mi) + "].weights",
                 n(mesh.weights.size()) + " weights for " + n(targets) + " morph targets");
    }
  }

  static bool finite(const std::vector<double>& values) {
    return std::all_of(values.begin(), values.end(), [](double v) {
      return std::isfinite(v) && std::fabs(v) <= double(std::numeric_limits<float>::max());
    });
  }

  void nodes() {
    std::vector<int> parent(m.nodes.size(), -1);
    for (size_t i = 0; i < m.nodes.size(); ++i) {
      const tinygltf::Node& node = m.nodes[i];
      std::string path = "nodes[" + n(i) + "]";
      if (node.mesh != -1) index(node.mesh, m.meshes, path + ".mesh", "mesh");
      if (node.skin != -1) index(node.skin, m.skins, path + ".skin", "skin");
      if (node.camera != -1) index(node.camera, m.cameras, path + ".camera", "camera");
      auto sized = [&](const std::vector<double>& v, std::initializer_list<size_t> sizes, const char* what) {
        if (std::find(sizes.begin(), sizes.end(), v.size()) == sizes.end())
          ctx.fail(path + "." + what, n(v.size()) + " values");
        if (!finite(v)) ctx.fail(path + "." + what, "a value is not a finite float");
      };
      sized(node.matrix, {0, 16}, "matrix");
      sized(node.translation, {0, 3}, "translation");
      sized(node.rotation, {0, 4}, "rotation");
      sized(node.scale, {0, 3}, "scale");
      if (!node.weights.empty()) {
        if (!finite(node.weights)) ctx.fail(path + ".weights", "a value is not a finite float");
        size_t targets = node.mesh >= 0 && !m.meshes[size_t(node.mesh)].primitives.empty()
                             ? m.meshes[size_t(node.mesh)].primitives[0].targets.size()
                             : 0;
        if (node.weights.size() != targets)
          ctx.fail(path + ".weights", n(node.weights.size()) + " weights for " + n(targets) + " morph targets");
      }
      for (size_t c = 0; c < node.children.size(); ++c) {
        int child = node.children[c];
        index(child, m.nodes, path + ".children[" + n(c) + "]", "node");
        if (parent[size_t(child)] != -1)
          ctx.fail(path + ".children[" + n(c) + "]", "node " + std::to_string(child) + " already has parent node " +
                                                         std::to_string(parent[size_t(child)]) +
                                                         " (a node may have one parent)");
        parent[size_t(child)] = int(i);
      }
    }
    // With at most one parent each, a node that no root reaches lies on (or below) a cycle.
    std::vector<bool> reached(m.nodes.size(), false);
    std::vector<size_t> stack;
    for (size_t i = 0; i < m.nodes.size(); ++i)
      if (parent[i] == -1) stack.push_back(i);
    while (!stack.empty()) {
      size_t i = stack.back();
      stack.pop_back();
      reached[i] = true;
      for (int child : m.nodes[i].children) stack.push_back(size_t(child));
    }
    for (size_t i = 0; i < m.nodes.size(); ++i)
      if (!reached[i]) ctx.fail("nodes[" + n(i) + "]", "is part of a cycle in the node hierarchy");

    for (size_t s = 0; s < m.scenes.size(); ++s) {
      const std::vector<int>& roots = m.scenes[s].nodes;
      for (size_t r = 0; r < roots.size(); ++r) {
        std::string path = "scenes[" + n(s) + "].nodes[" + n(r) + "]";
        index(roots[r], m.nodes, path, "node");
        // Against the spec, but exporters write it (cakeBirthday.glb): render the subtree from there,
        // as three.js does.
        if (parent[size_t(roots[r])] != -1)
          ctx.warn(path + ": node " + std::to_string(roots[r]) + " is not a root (its parent is node " +
                   std::to_string(parent[size_t(roots[r])]) + "); its parents' transforms are ignored");
        if (std::find(roots.begin(), roots.begin() + long(r), roots[r]) != roots.begin() + long(r))
          ctx.fail(path, "node " + std::to_string(roots[r]) + " is listed twice");
      }
    }
    if (m.defaultScene != -1) index(m.defaultScene, m.scenes, "scene", "scene");
  }

  void skins() {
    for (size_t s = 0; s < m.skins.size(); ++s) {
      const tinygltf::Skin& skin = m.skins[s];
      std::string path = "skins[" + n(s) + "]";
      if (skin.joints.empty()) ctx.fail(path + ".joints", "is empty");
      for (size_t j = 0; j < skin.joints.size(); ++j)
        index(skin.joints[j], m.nodes, path + ".joints[" + n(j) + "]", "node");
      if (skin.skeleton != -1) index(skin.skeleton, m.nodes, path + ".skeleton", "node");
      if (skin.inverseBindMatrices != -1) {
        typed(skin.inverseBindMatrices, path + ".inverseBindMatrices", {TINYGLTF_TYPE_MAT4}, {kFloat});
        size_t count = m.accessors[size_t(skin.inverseBindMatrices)].count;
        if (count < skin.joints.size())
          ctx.fail(path + ".inverseBindMatrices", n(count) + " matrices for " + n(skin.joints.size()) + " joints");
      }
    }
  }

  void materials_and_textures() {
    for (size_t i = 0; i < m.materials.size(); ++i) {
      const tinygltf::Material& mat = m.materials[i];
      std::string path = "materials[" + n(i) + "]";
      auto texture = [&](int index_, int tex_coord, const std::string& what) {
        if (index_ == -1) return;
        index(index_, m.textures, path + "." + what + ".index", "texture");
        if (tex_coord < 0) ctx.fail(path + "." + what + ".texCoord", "is negative");
      };
      const tinygltf::PbrMetallicRoughness& pbr = mat.pbrMetallicRoughness;
      texture(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, "pbrMetallicRoughness.baseColorTexture");
      texture(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
              "pbrMetallicRoughness.metallicRoughnessTexture");
      texture(mat.normalTexture.index, mat.normalTexture.texCoord, "normalTexture");
      texture(mat.occlusionTexture.index, mat.occlusionTexture.texCoord, "occlusionTexture");
      texture(mat.emissiveTexture.index, mat.emissiveTexture.texCoord, "emissiveTexture");
      if (pbr.baseColorFactor.size() != 4 || !finite(pbr.baseColorFactor))
        ctx.fail(path + ".pbrMetallicRoughness.baseColorFactor", "must be 4 finite numbers");
      if (mat.alphaMode != "OPAQUE" && mat.alphaMode != "MASK" && mat.alphaMode != "BLEND")
        ctx.fail(path + ".alphaMode", "'" + mat.alphaMode + "' is not OPAQUE, MASK or BLEND");
      if (!std::isfinite(mat.alphaCutoff) || mat.alphaCutoff < 0) ctx.fail(path + ".alphaCutoff", "must be >= 0");
    }
    for (size_t i = 0; i < m.textures.size(); ++i) {
      std::string path = "textures[" + n(i) + "]";
      if (m.textures[i].source != -1) index(m.textures[i].source, m.images, path + ".source", "image");
      if (m.textures[i].sampler != -1) index(m.textures[i].sampler, m.samplers, path + ".sampler", "sampler");
    }
    for (size_t i = 0; i < m.images.size(); ++i) {
      const tinygltf::Image& image = m.images[i];
      std::string path = "images[" + n(i) + "]";
      if (image.bufferView == -1) continue;
      index(image.bufferView, m.bufferViews, path + ".bufferView", "bufferView");
      if (m.bufferViews[size_t(image.bufferView)].byteStride != 0)
        ctx.fail(path + ".bufferView", "an image's bufferView must not have a byteStride");
    }
    for (size_t i = 0; i < m.samplers.size(); ++i) {
      const tinygltf::Sampler& s = m.samplers[i];
      std::string path = "samplers[" + n(i) + "]";
      auto wrap = [&](int v, const char* what) {
        if (v != TINYGLTF_TEXTURE_WRAP_REPEAT && v != TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE &&
            v != TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT)
          ctx.fail(path + "." + what, std::to_string(v) + " is not a wrap mode");
      };
      wrap(s.wrapS, "wrapS");
      wrap(s.wrapT, "wrapT");
      if (s.magFilter != -1 && s.magFilter != TINYGLTF_TEXTURE_FILTER_NEAREST &&
          s.magFilter != TINYGLTF_TEXTURE_FILTER_LINEAR)
        ctx.fail(path + ".magFilter", std::to_string(s.magFilter) + " is not a magnification filter");
      if (s.minFilter != -1 && (s.minFilter < TINYGLTF_TEXTURE_FILTER_NEAREST ||
                                (s.minFilter > TINYGLTF_TEXTURE_FILTER_LINEAR &&
                                 s.minFilter < TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST) ||
                                s.minFilter > TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR))
        ctx.fail(path + ".minFilter", std::to_string(s.minFilter) + " is not a minification filter");
    }
  }

  void animations() {
    for (size_t ai = 0; ai < m.animations.size(); ++ai) {
      const tinygltf::Animation& anim = m.animations[ai];
      std::string apath = "animations[" + n(ai) + "]";
      for (size_t si = 0; si < anim.samplers.size(); ++si) {
        const tinygltf::AnimationSampler& s = anim.samplers[si];
        std::string path = apath + ".samplers[" + n(si) + "]";
        typed(s.input, path + ".input", {TINYGLTF_TYPE_SCALAR}, {kFloat});
        accessor(s.output, path + ".output");
        if (s.interpolation != "LINEAR" && s.interpolation != "STEP" && s.interpolation != "CUBICSPLINE")
          ctx.fail(path + ".interpolation", "'" + s.interpolation + "' is not LINEAR, STEP or CUBICSPLINE");
        if (s.interpolation == "CUBICSPLINE" && m.accessors[size_t(s.input)].count < 2)
          ctx.fail(path + ".input", "CUBICSPLINE needs at least 2 keyframes");
      }
      for (size_t ci = 0; ci < anim.channels.size(); ++ci) {
        const tinygltf::AnimationChannel& c = anim.channels[ci];
        std::string path = apath + ".channels[" + n(ci) + "]";
        index(c.sampler, anim.samplers, path + ".sampler", "sampler");
        if (c.target_node == -1) continue;  // targets something other than a node: ignored
        index(c.target_node, m.nodes, path + ".target.node", "node");
        const tinygltf::Node& node = m.nodes[size_t(c.target_node)];
        const tinygltf::AnimationSampler& s = anim.samplers[size_t(c.sampler)];
        std::string opath = apath + ".samplers[" + std::to_string(c.sampler) + "].output";
        size_t width = 0;
        if (c.target_path == "translation" || c.target_path == "scale") {
          typed(s.output, opath, {TINYGLTF_TYPE_VEC3}, {kFloat});
          width = 1;
        } else if (c.target_path == "rotation") {
          typed(s.output, opath, {TINYGLTF_TYPE_VEC4}, {kFloat, kByteN, kUByteN, kShortN, kUShortN});
          width = 1;
        } else if (c.target_path == "weights") {
          typed(s.output, opath, {TINYGLTF_TYPE_SCALAR}, {kFloat, kByteN, kUByteN, kShortN, kUShortN});
          width = node.mesh >= 0 && !m.meshes[size_t(node.mesh)].primitives.empty()
                      ? m.meshes[size_t(node.mesh)].primitives[0].targets.size()
                      : 0;
          if (width == 0)
            ctx.fail(path + ".target",
                     "animates weights of node " + std::to_string(c.target_node) + ", which has no morph targets");
        } else {
          ctx.fail(path + ".target.path", "'" + c.target_path + "' is not translation, rotation, scale or weights");
        }
        if (!node.matrix.empty())
          ctx.fail(path + ".target.node",
                   "node " + std::to_string(c.target_node) + " has a matrix, which cannot be animated");
        size_t keys = m.accessors[size_t(s.input)].count;
        size_t expected = keys * width * (s.interpolation == "CUBICSPLINE" ? 3 : 1);
        if (m.accessors[size_t(s.output)].count != expected)
          ctx.fail(opath, "has " + n(m.accessors[size_t(s.output)].count) + " values, " + c.target_path + " with " +
                              n(keys) + " keyframes needs " + n(expected));
      }
    }
  }
};

}  // namespace

void validate(const tinygltf::Model& model, const Context& ctx) {
  Validator v{model, ctx, std::vector<bool>(model.accessors.size(), false)};
  v.buffer_views();
  v.meshes();  // accessors are checked first where they are used, so that errors name the attribute
  v.skins();
  v.nodes();
  v.animations();  // after nodes(): needs their mesh indices checked
  for (size_t i = 0; i < model.accessors.size(); ++i) v.accessor(int(i), "accessors[" + std::to_string(i) + "]");
  v.materials_and_textures();
}

}  // namespace relume::prerender::gltf
