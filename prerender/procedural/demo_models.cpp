#include "prerender/procedural/demo_models.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "prerender/camera.h"
#include "prerender/prerender.h"
#include "prerender/procedural/gltf_writer.h"

namespace relume::prerender {

namespace {

using gltf::json;

// ---- Geometry, built Z up in model units -----------------------------------------------------------

struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec3 color{1.0f};
};

struct MaterialSpec {
  std::string name;
  std::array<double, 4> base_color;  // linear
  double metallic;
  double roughness;
};

// One glTF primitive: the triangles of one material.
struct Part {
  uint32_t material = 0;
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;
};

struct Mesh {
  std::vector<MaterialSpec> materials;
  std::vector<Part> parts;
  bool vertex_colors = false;  // write COLOR_0
};

// A flat planar polygon, counter-clockwise seen from outside; its normal follows from that winding.
void add_polygon(Part& part, std::initializer_list<glm::vec3> corners, glm::vec3 color = glm::vec3(1.0f)) {
  std::vector<glm::vec3> p(corners);
  // Newell's normal: exact for planar polygons whatever corner comes first.
  glm::vec3 n(0.0f);
  for (size_t i = 0; i < p.size(); ++i) n += glm::cross(p[i], p[(i + 1) % p.size()]);
  n = glm::normalize(n);
  auto base = uint32_t(part.vertices.size());
  for (const glm::vec3& q : p) part.vertices.push_back({q, n, color});
  for (uint32_t i = 1; i + 1 < p.size(); ++i) part.indices.insert(part.indices.end(), {base, base + i, base + i + 1});
}

const MaterialSpec kGrass{"grass", {0.13, 0.36, 0.06, 1.0}, 0.0, 1.0};
const MaterialSpec kEarth{"earth", {0.26, 0.15, 0.07, 1.0}, 0.0, 0.95};
constexpr float kTileHalfHeight = 0.4f;  // the seed tiles' z range, one stack level

Mesh flat_tile() {
  Mesh mesh{{kGrass, kEarth}, {Part{0, {}, {}}, Part{1, {}, {}}}, false};
  const float h = kTileHalfHeight;
  Part &grass = mesh.parts[0], &earth = mesh.parts[1];
  add_polygon(grass, {{-1, -1, h}, {1, -1, h}, {1, 1, h}, {-1, 1, h}});
  add_polygon(earth, {{-1, -1, -h}, {-1, 1, -h}, {1, 1, -h}, {1, -1, -h}});
  add_polygon(earth, {{-1, -1, -h}, {1, -1, -h}, {1, -1, h}, {-1, -1, h}});  // -Y
  add_polygon(earth, {{1, 1, -h}, {-1, 1, -h}, {-1, 1, h}, {1, 1, h}});      // +Y
  add_polygon(earth, {{1, -1, -h}, {1, 1, -h}, {1, 1, h}, {1, -1, h}});      // +X
  add_polygon(earth, {{-1, 1, -h}, {-1, -1, -h}, {-1, -1, h}, {-1, 1, h}});  // -X
  return mesh;
}

// A ramp over the whole cell, a full level high at y = -1 and zero at y = +1 (its slope faces +Y),
// turned `quarter_turns` x 90 degrees counter-clockwise about Z. Quarter turns map the corners
// (+-1, +-1) onto each other exactly, so every variant has the same exact coordinates.
Mesh slope_tile(int quarter_turns) {
  const float h = kTileHalfHeight;
  auto turn = [&](glm::vec3 p) {
    for (int i = 0; i < quarter_turns; ++i) p = glm::vec3(-p.y, p.x, p.z);
    return p;
  };
  Mesh mesh{{kGrass, kEarth}, {Part{0, {}, {}}, Part{1, {}, {}}}, false};
  Part &grass = mesh.parts[0], &earth = mesh.parts[1];
  add_polygon(grass, {turn({-1, -1, h}), turn({1, -1, h}), turn({1, 1, -h}), turn({-1, 1, -h})});
  add_polygon(earth, {turn({-1, -1, -h}), turn({-1, 1, -h}), turn({1, 1, -h}), turn({1, -1, -h})});  // bottom
  add_polygon(earth, {turn({-1, -1, -h}), turn({1, -1, -h}), turn({1, -1, h}), turn({-1, -1, h})});  // high side
  add_polygon(earth, {turn({1, -1, -h}), turn({1, 1, -h}), turn({1, -1, h})});                       // +X end
  add_polygon(earth, {turn({-1, 1, -h}), turn({-1, -1, -h}), turn({-1, -1, h})});                    // -X end
  return mesh;
}

constexpr float kPi = 3.14159265358979f;

Mesh pillar() {
  constexpr uint32_t kSegments = 24;
  constexpr float kRadius = 0.28f, kHeight = 1.5f;
  Mesh mesh{{{"stone", {0.42, 0.40, 0.37, 1.0}, 0.0, 0.9}}, {Part{}}, false};
  Part& part = mesh.parts[0];
  auto rim = [&](uint32_t i) {
    float a = 2.0f * kPi * float(i % kSegments) / float(kSegments);
    return glm::vec3(std::cos(a), std::sin(a), 0.0f);
  };
  // Side: smooth radial normals, a seam of duplicated vertices only where the loop closes.
  for (uint32_t i = 0; i <= kSegments; ++i) {
    glm::vec3 d = rim(i);
    part.vertices.push_back({d * kRadius, d});
    part.vertices.push_back({d * kRadius + glm::vec3(0, 0, kHeight), d});
  }
  for (uint32_t i = 0; i < kSegments; ++i) {
    uint32_t b0 = 2 * i, t0 = b0 + 1, b1 = b0 + 2, t1 = b0 + 3;
    part.indices.insert(part.indices.end(), {b0, b1, t1, b0, t1, t0});
  }
  // Flat caps: a fan around a centre vertex (no sliver triangles), their own vertices for a hard edge.
  for (bool top : {false, true}) {
    float z = top ? kHeight : 0.0f;
    glm::vec3 n(0, 0, top ? 1.0f : -1.0f);
    auto centre = uint32_t(part.vertices.size());
    part.vertices.push_back({{0, 0, z}, n});
    for (uint32_t i = 0; i < kSegments; ++i) part.vertices.push_back({rim(i) * kRadius + glm::vec3(0, 0, z), n});
    for (uint32_t i = 0; i < kSegments; ++i) {
      uint32_t a = centre + 1 + i, b = centre + 1 + (i + 1) % kSegments;
      if (top)
        part.indices.insert(part.indices.end(), {centre, a, b});
      else
        part.indices.insert(part.indices.end(), {centre, b, a});
    }
  }
  return mesh;
}

Mesh sphere() {
  constexpr uint32_t kSegments = 32, kRings = 16;
  constexpr float kRadius = 0.42f;
  const glm::vec3 centre(0, 0, kRadius);
  Mesh mesh{{{"glossy-red", {0.70, 0.06, 0.05, 1.0}, 0.0, 0.25}}, {Part{}}, false};
  Part& part = mesh.parts[0];
  // Rows of vertices from the south pole (ring 0) to the north pole (ring kRings); the poles are
  // single vertices so the sphere touches z = 0 exactly at one point.
  part.vertices.push_back({centre - glm::vec3(0, 0, kRadius), {0, 0, -1}});
  for (uint32_t r = 1; r < kRings; ++r) {
    float polar = kPi * float(r) / float(kRings) - kPi / 2.0f;
    for (uint32_t s = 0; s < kSegments; ++s) {
      float a = 2.0f * kPi * float(s) / float(kSegments);
      glm::vec3 n(std::cos(polar) * std::cos(a), std::cos(polar) * std::sin(a), std::sin(polar));
      part.vertices.push_back({centre + n * kRadius, n});
    }
  }
  part.vertices.push_back({centre + glm::vec3(0, 0, kRadius), {0, 0, 1}});
  auto at = [&](uint32_t r, uint32_t s) { return 1 + (r - 1) * kSegments + s % kSegments; };
  auto north = uint32_t(part.vertices.size() - 1);
  for (uint32_t s = 0; s < kSegments; ++s) {
    part.indices.insert(part.indices.end(), {0, at(1, s + 1), at(1, s)});
    for (uint32_t r = 1; r + 1 < kRings; ++r)
      part.indices.insert(part.indices.end(),
                          {at(r, s), at(r, s + 1), at(r + 1, s + 1), at(r, s), at(r + 1, s + 1), at(r + 1, s)});
    part.indices.insert(part.indices.end(), {at(kRings - 1, s), at(kRings - 1, s + 1), north});
  }
  return mesh;
}

// A box whose every face is a 3 x 3 grid: a dark frame round a lighter panel. Each grid cell has its
// own vertices so the colours stay crisp instead of blending across the cell.
Mesh crate() {
  constexpr float kHalf = 0.45f, kFrame = 0.11f;
  const glm::vec3 frame(0.16f, 0.075f, 0.025f), panel(0.42f, 0.24f, 0.09f);
  Mesh mesh{{{"wood", {1.0, 1.0, 1.0, 1.0}, 0.0, 0.8}}, {Part{}}, true};
  Part& part = mesh.parts[0];
  const std::array<float, 4> cuts = {-kHalf, -kHalf + kFrame, kHalf - kFrame, kHalf};
  // Each face as (outward axis, u axis, v axis) with u x v = outward, so (u, v) quads are CCW outside.
  const glm::vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  const std::array<std::array<glm::vec3, 3>, 6> faces = {
      {{x, y, z}, {-x, -y, z}, {y, -x, z}, {-y, x, z}, {z, x, y}, {-z, -x, y}}};
  for (const auto& [out, u, v] : faces) {
    glm::vec3 c = out * kHalf + glm::vec3(0, 0, kHalf);  // face centre; the crate stands on z = 0
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        glm::vec3 colour = (i == 1 && j == 1) ? panel : frame;
        float u0 = cuts[size_t(i)], u1 = cuts[size_t(i) + 1], v0 = cuts[size_t(j)], v1 = cuts[size_t(j) + 1];
        add_polygon(part, {c + u * u0 + v * v0, c + u * u1 + v * v0, c + u * u1 + v * v1, c + u * u0 + v * v1}, colour);
      }
  }
  return mesh;
}

// A torus standing upright in the XZ plane (its axis along Y), touching the ground at its lowest point.
Mesh ring() {
  constexpr uint32_t kMajor = 32, kMinor = 16;
  constexpr float kRadius = 0.4f, kTube = 0.1f;
  const glm::vec3 centre(0, 0, kRadius + kTube);
  Mesh mesh{{{"gold", {1.0, 0.766, 0.336, 1.0}, 1.0, 0.4}}, {Part{}}, false};
  Part& part = mesh.parts[0];
  for (uint32_t i = 0; i < kMajor; ++i) {
    float a = 2.0f * kPi * float(i) / float(kMajor);
    glm::vec3 radial(std::cos(a), 0.0f, std::sin(a));
    for (uint32_t j = 0; j < kMinor; ++j) {
      float b = 2.0f * kPi * float(j) / float(kMinor);
      glm::vec3 n = radial * std::cos(b) + glm::vec3(0, 1, 0) * std::sin(b);
      part.vertices.push_back({centre + radial * kRadius + n * kTube, n});
    }
  }
  auto at = [&](uint32_t i, uint32_t j) { return (i % kMajor) * kMinor + j % kMinor; };
  // Each quad goes (i, j) -> (i, j+1) -> (i+1, j+1): first round the tube, then along the ring, which
  // is counter-clockwise seen from outside (cross(d/db, d/da) points along the tube's outward normal).
  for (uint32_t i = 0; i < kMajor; ++i)
    for (uint32_t j = 0; j < kMinor; ++j)
      part.indices.insert(part.indices.end(),
                          {at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i + 1, j)});
  return mesh;
}

struct Recipe {
  const char* name;
  bool tile;
  Mesh (*build)();
};

const std::array<Recipe, 9> kRecipes = {{
    {"tile-flat", true, flat_tile},
    {"tile-slope-ne", true, [] { return slope_tile(0); }},
    {"tile-slope-se", true, [] { return slope_tile(3); }},
    {"tile-slope-sw", true, [] { return slope_tile(2); }},
    {"tile-slope-nw", true, [] { return slope_tile(1); }},
    {"pillar", false, pillar},
    {"sphere", false, sphere},
    {"crate", false, crate},
    {"ring", false, ring},
}};

const Recipe& recipe(const std::string& name) {
  for (const Recipe& r : kRecipes)
    if (name == r.name) return r;
  throw std::invalid_argument("no demo model named '" + name + "'");
}

// The smallest even sprite size (the origin stays on a pixel corner, as for the paper's sprites) that
// holds every facing with 2 px to spare on each side.
void fit_sprite(const Mesh& mesh, uint32_t facings, uint32_t& width, uint32_t& height) {
  double half_w = 0.0, half_h = 0.0;
  for (double facing : evenly_spaced_facings(facings)) {
    SpriteCamera camera{.angle_deg = kDemoViewAngleDeg,
                        .facing_deg = facing,
                        .pixels_per_unit = kDemoPixelsPerUnit,
                        .origin_x = 0.0,
                        .origin_y = 0.0};
    for (const Part& part : mesh.parts)
      for (const Vertex& v : part.vertices) {
        glm::dvec2 p = world_to_image(camera, model_to_world(camera, glm::dvec3(v.position)));
        half_w = std::max(half_w, std::abs(p.x));
        half_h = std::max(half_h, std::abs(p.y));
      }
  }
  width = 2 * uint32_t(std::ceil(half_w + 2.0));
  height = 2 * uint32_t(std::ceil(half_h + 2.0));
}

// ---- glTF writing ---------------------------------------------------------------------------------

// Model space (Z up) -> the file's axes. The loader maps a Y-up file's (X, Y, Z) to (X, -Z, Y), so a
// Y-up file stores (x, z, -y).
glm::vec3 to_file(glm::vec3 p, UpAxis up) { return up == UpAxis::z ? p : glm::vec3(p.x, p.z, -p.y); }

std::string to_gltf(const std::string& name, const Mesh& mesh, UpAxis up) {
  gltf::Buffer buffer;
  json primitives = json::array();
  for (const Part& part : mesh.parts) {
    std::vector<glm::vec3> positions, normals, colors;
    for (const Vertex& v : part.vertices) {
      positions.push_back(to_file(v.position, up));
      normals.push_back(to_file(v.normal, up));
      colors.push_back(v.color);
    }
    json attributes = {{"POSITION", buffer.add_vec3s(positions, true)}, {"NORMAL", buffer.add_vec3s(normals, false)}};
    if (mesh.vertex_colors) attributes["COLOR_0"] = buffer.add_vec3s(colors, false);
    primitives.push_back({{"attributes", attributes},
                          {"indices", buffer.add_indices(part.indices, part.vertices.size())},
                          {"material", part.material},
                          {"mode", 4}});  // TRIANGLES
  }
  json materials = json::array();
  for (const MaterialSpec& m : mesh.materials)
    materials.push_back(
        {{"name", m.name},
         {"pbrMetallicRoughness",
          {{"baseColorFactor", m.base_color}, {"metallicFactor", m.metallic}, {"roughnessFactor", m.roughness}}}});
  json file = {
      {"asset", {{"version", "2.0"}, {"generator", "relume demo_models"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"name", name}, {"mesh", 0}}}},
      {"meshes", {{{"name", name}, {"primitives", primitives}}}},
      {"materials", materials},
      {"buffers", {buffer.buffer()}},
      {"bufferViews", buffer.views()},
      {"accessors", buffer.accessors()},
  };
  return gltf::to_text(file);
}

}  // namespace

std::vector<DemoModel> demo_model_list() {
  std::vector<DemoModel> list;
  for (const Recipe& r : kRecipes) {
    DemoModel m{
        r.name,          std::string(r.name) + ".gltf", r.tile ? UpAxis::z : UpAxis::y, kDemoPixelsPerUnit, 128, 96,
        r.tile ? 1u : 8u};
    // Tiles keep the paper's 128 x 96 (the top face is 128 x 64 px, the sides 31.5 px below it).
    if (!r.tile) fit_sprite(r.build(), m.facings, m.width, m.height);
    list.push_back(std::move(m));
  }
  return list;
}

std::string demo_model_gltf(const DemoModel& model) {
  const Recipe& r = recipe(model.name);
  return to_gltf(model.name, r.build(), model.up_axis);
}

PrerenderOptions demo_prerender_options(const DemoModel& model, const std::filesystem::path& model_file,
                                        const std::filesystem::path& out) {
  PrerenderOptions options;
  options.model = model_file;
  options.out = out;
  options.up_axis = model.up_axis;
  options.angle_deg = kDemoViewAngleDeg;
  options.rotations = evenly_spaced_facings(model.facings);
  options.width = model.width;
  options.height = model.height;
  options.pixels_per_unit = model.pixels_per_unit;
  return options;
}

std::vector<std::filesystem::path> write_demo_models(const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder);
  std::vector<std::filesystem::path> written;
  for (const DemoModel& model : demo_model_list()) {
    std::filesystem::path path = folder / model.file_name;
    std::string text = demo_model_gltf(model);
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file.write(text.data(), std::streamsize(text.size()));
    if (!file.flush()) throw Error(ErrorKind::io, path.string() + ": cannot write");
    written.push_back(path);
  }
  return written;
}

}  // namespace relume::prerender
