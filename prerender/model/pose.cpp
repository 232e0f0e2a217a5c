// GltfModel::pose(): animation sampling, node transforms, morph targets and skinning on the CPU, the
// up-axis conversion, winding fixed for mirrored nodes, flat normals where the file has none.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "prerender/model/gltf_scene.h"

namespace relume::prerender::gltf {
namespace {

struct Local {
  glm::vec3 translation;
  glm::quat rotation;
  glm::vec3 scale;
  std::vector<float> weights;
};

glm::quat quat_at(const float* v) { return glm::quat(v[3], v[0], v[1], v[2]); }  // glTF: x, y, z, w

// The channel's value at time t into `out` (width floats), per the glTF spec's interpolation rules.
void sample(const Channel& c, float t, std::vector<float>& out) {
  const size_t w = c.width, keys = c.times.size();
  const bool cubic = c.interpolation == Interpolation::cubic_spline;
  auto value = [&](size_t k) { return c.values.data() + (cubic ? (k * 3 + 1) * w : k * w); };
  out.assign(value(0), value(0) + w);
  if (keys == 1 || t <= c.times.front()) return;
  if (t >= c.times.back()) {
    out.assign(value(keys - 1), value(keys - 1) + w);
    return;
  }
  size_t k = size_t(std::upper_bound(c.times.begin(), c.times.end(), t) - c.times.begin()) - 1;
  float dt = c.times[k + 1] - c.times[k];
  float u = dt > 0.0f ? (t - c.times[k]) / dt : 0.0f;
  const float *a = value(k), *b = value(k + 1);
  if (c.interpolation == Interpolation::step) {
    out.assign(a, a + w);
  } else if (!cubic && c.path == Path::rotation) {
    glm::quat q = glm::slerp(quat_at(a), quat_at(b), u);  // glm takes the short way round
    out = {q.x, q.y, q.z, q.w};
  } else if (!cubic) {
    for (size_t i = 0; i < w; ++i) out[i] = a[i] + (b[i] - a[i]) * u;
  } else {  // Hermite spline: out-tangent of key k, in-tangent of key k + 1, both scaled by dt
    const float* out_tangent = c.values.data() + (k * 3 + 2) * w;
    const float* in_tangent = c.values.data() + ((k + 1) * 3) * w;
    float u2 = u * u, u3 = u2 * u;
    float h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    for (size_t i = 0; i < w; ++i)
      out[i] = h00 * a[i] + h10 * dt * out_tangent[i] + h01 * b[i] + h11 * dt * in_tangent[i];
  }
  if (c.path == Path::rotation) {
    glm::quat q = quat_at(out.data());
    q = glm::length(q) > 0.0f ? glm::normalize(q) : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
    out = {q.x, q.y, q.z, q.w};
  }
}

// Normals transform with the inverse-transpose, which stays right under non-uniform and negative scale.
glm::mat3 normal_matrix(const glm::mat4& m) {
  glm::mat3 a(m);
  return std::fabs(glm::determinant(a)) > 1e-30f ? glm::inverseTranspose(a) : a;
}

glm::vec3 unit(const glm::vec3& v) {
  float length = glm::length(v);
  return length > 1e-20f && std::isfinite(length) ? v / length : glm::vec3(0.0f, 0.0f, 1.0f);
}

}  // namespace

PosedModel GltfModel::pose(std::optional<size_t> animation, double time_s) const {
  const Scene& s = scene_;
  std::vector<Local> local(s.nodes.size());
  for (size_t i = 0; i < s.nodes.size(); ++i)
    local[i] = {s.nodes[i].translation, s.nodes[i].rotation, s.nodes[i].scale, s.nodes[i].weights};

  if (animation) {
    if (*animation >= s.animations.size())
      throw std::out_of_range("pose: animation " + std::to_string(*animation) + " does not exist (the model has " +
                              std::to_string(s.animations.size()) + ")");
    double duration = animations_[*animation].duration_s;
    float t = float(std::clamp(std::isfinite(time_s) ? time_s : 0.0, 0.0, duration));
    std::vector<float> value;
    for (const Channel& c : s.animations[*animation].channels) {
      sample(c, t, value);
      Local& l = local[c.node];
      if (c.path == Path::translation) l.translation = glm::vec3(value[0], value[1], value[2]);
      if (c.path == Path::rotation) l.rotation = quat_at(value.data());
      if (c.path == Path::scale) l.scale = glm::vec3(value[0], value[1], value[2]);
      if (c.path == Path::weights) l.weights = value;
    }
  }

  auto local_matrix = [&](uint32_t i) {
    const Local& l = local[i];
    return s.nodes[i].has_matrix ? s.nodes[i].matrix
                                 : glm::translate(glm::mat4(1.0f), l.translation) * glm::mat4_cast(l.rotation) *
                                       glm::scale(glm::mat4(1.0f), l.scale);
  };
  // World transforms from the top of the hierarchy, parents first: walked from the given roots, each
  // starting at identity. Joints use the whole hierarchy (they need not be in the rendered scene);
  // meshes use the scene's roots (which may, against the spec, have parents).
  auto world_from = [&](const std::vector<uint32_t>& roots, std::vector<uint32_t>* order) {
    std::vector<glm::mat4> world(s.nodes.size(), glm::mat4(1.0f));
    std::vector<uint32_t> stack(roots.rbegin(), roots.rend());
    while (!stack.empty()) {
      uint32_t i = stack.back();
      stack.pop_back();
      world[i] = world[i] * local_matrix(i);  // world[i] held the parent's transform until now
      if (order) order->push_back(i);
      for (uint32_t c : s.nodes[i].children) world[c] = world[i];
      stack.insert(stack.end(), s.nodes[i].children.rbegin(), s.nodes[i].children.rend());
    }
    return world;
  };
  std::vector<bool> is_child(s.nodes.size(), false);
  for (const Node& node : s.nodes)
    for (uint32_t c : node.children) is_child[c] = true;
  std::vector<uint32_t> top;
  for (uint32_t i = 0; i < s.nodes.size(); ++i)
    if (!is_child[i]) top.push_back(i);
  std::vector<glm::mat4> world = world_from(top, nullptr);
  std::vector<uint32_t> order;  // mesh instances in scene order: roots in order, children depth first
  std::vector<glm::mat4> scene_world = world_from(s.roots, &order);

  std::vector<std::vector<glm::mat4>> joint_matrices(s.skins.size());
  for (size_t k = 0; k < s.skins.size(); ++k)
    for (size_t j = 0; j < s.skins[k].joints.size(); ++j)
      joint_matrices[k].push_back(world[s.skins[k].joints[j]] * s.skins[k].inverse_bind[j]);

  // glTF +Y up -> +Z up: (x, y, z) -> (x, -z, y), a rotation of +90 degrees about X.
  glm::mat4 up(1.0f);
  if (s.up_axis == UpAxis::y) {
    up[1] = glm::vec4(0.0f, 0.0f, 1.0f, 0.0f);
    up[2] = glm::vec4(0.0f, -1.0f, 0.0f, 0.0f);
  }

  std::vector<DrawBatch> batches(materials_.size());
  std::vector<glm::vec3> positions, normals;
  for (uint32_t ni : order) {
    const Node& node = s.nodes[ni];
    if (node.mesh < 0) continue;
    const std::vector<float>& weights = local[ni].weights;
    glm::mat4 model = up * scene_world[ni];
    glm::mat3 model_normals = normal_matrix(model);
    for (const Primitive& prim : s.meshes[size_t(node.mesh)].primitives) {
      // Morph targets, in the mesh's own space.
      positions = prim.positions;
      normals = prim.normals;
      for (size_t t = 0; t < prim.targets.size() && t < weights.size(); ++t) {
        float w = weights[t];
        if (w == 0.0f) continue;
        const MorphTarget& target = prim.targets[t];
        for (size_t v = 0; v < target.position.size(); ++v) positions[v] += w * target.position[v];
        if (!normals.empty())
          for (size_t v = 0; v < target.normal.size(); ++v) normals[v] += w * target.normal[v];
      }
      // Skinned meshes ignore their node's transform (glTF spec); others use it.
      bool skinned = node.skin >= 0 && !prim.joints.empty();
      for (size_t v = 0; v < positions.size(); ++v) {
        glm::mat4 m = model;
        glm::mat3 nm = model_normals;
        if (skinned) {
          glm::vec4 w = prim.weights[v];
          float sum = w.x + w.y + w.z + w.w;
          if (sum > 0.0f) w /= sum;
          const std::vector<glm::mat4>& joints = joint_matrices[size_t(node.skin)];
          glm::mat4 skin = w.x * joints[prim.joints[v].x] + w.y * joints[prim.joints[v].y] +
                           w.z * joints[prim.joints[v].z] + w.w * joints[prim.joints[v].w];
          m = up * skin;
          if (!normals.empty()) nm = normal_matrix(m);
        }
        positions[v] = glm::vec3(m * glm::vec4(positions[v], 1.0f));
        if (!normals.empty()) normals[v] = unit(nm * normals[v]);
      }
      // A mirroring transform turns counter-clockwise triangles clockwise: swap two corners back.
      bool flip = !skinned && glm::determinant(glm::mat3(scene_world[ni])) < 0.0f;

      DrawBatch& batch = batches[prim.material];
      auto vertex = [&](uint32_t v, const glm::vec3& normal) {
        MeshVertex out;
        out.position = positions[v];
        out.normal = normal;
        if (!prim.colors.empty()) out.color = prim.colors[v];
        for (int slot = 0; slot < 2; ++slot)
          if (!prim.uv[slot].empty()) out.uv[slot] = prim.uv[slot][v];
        return out;
      };
      uint32_t base = uint32_t(batch.vertices.size());
      if (!normals.empty()) {
        for (uint32_t v = 0; v < positions.size(); ++v) batch.vertices.push_back(vertex(v, normals[v]));
        for (size_t i = 0; i + 2 < prim.indices.size(); i += 3) {
          uint32_t a = prim.indices[i], b = prim.indices[i + 1], c = prim.indices[i + 2];
          if (flip) std::swap(b, c);
          batch.indices.insert(batch.indices.end(), {base + a, base + b, base + c});
        }
      } else {  // no normals in the file: flat normals, so each triangle gets its own corners
        for (size_t i = 0; i + 2 < prim.indices.size(); i += 3) {
          uint32_t a = prim.indices[i], b = prim.indices[i + 1], c = prim.indices[i + 2];
          if (flip) std::swap(b, c);
          glm::vec3 normal = unit(glm::cross(positions[b] - positions[a], positions[c] - positions[a]));
          for (uint32_t v : {a, b, c}) {
            batch.indices.push_back(uint32_t(batch.vertices.size()));
            batch.vertices.push_back(vertex(v, normal));
          }
        }
      }
    }
  }

  PosedModel posed;
  bool first = true;
  for (uint32_t mi = 0; mi < batches.size(); ++mi) {
    if (batches[mi].indices.empty()) continue;
    batches[mi].material = mi;
    for (const MeshVertex& v : batches[mi].vertices) {
      posed.bounds_min = first ? v.position : glm::min(posed.bounds_min, v.position);
      posed.bounds_max = first ? v.position : glm::max(posed.bounds_max, v.position);
      first = false;
    }
    posed.batches.push_back(std::move(batches[mi]));
  }
  return posed;
}

}  // namespace relume::prerender::gltf
