#include "prerender/procedural/demo_models.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "prerender/camera.h"
#include "prerender/prerender.h"
#include "prerender/procedural/demo_character.h"
#include "prerender/procedural/demo_textures.h"
#include "prerender/procedural/gltf_writer.h"

namespace relume::prerender {

namespace {

using gltf::json;

// ---- Geometry, built Z up in model units -----------------------------------------------------------

struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec3 color{1.0f};
  glm::vec2 uv{0.0f};
};

struct MaterialSpec {
  std::string name;
  std::array<double, 4> base_color;  // linear; multiplies the texture
  double metallic;
  double roughness;
  std::optional<DemoTexture> texture;
};

// One glTF primitive: the triangles of one material.
struct Part {
  uint32_t material = 0;
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;
};

struct Mesh {
  std::vector<MaterialSpec> materials;
  std::deque<Part> parts;  // a deque: a Part& stays valid while later parts are added
  bool vertex_colors = false;  // write COLOR_0

  // The part that draws with `spec` (added on first use): one primitive per material.
  Part& part(const MaterialSpec& spec) {
    for (size_t i = 0; i < materials.size(); ++i)
      if (materials[i].name == spec.name) return parts[i];
    materials.push_back(spec);
    parts.push_back(Part{uint32_t(parts.size()), {}, {}});
    return parts.back();
  }
};

constexpr float kPi = 3.14159265358979f;

// Planar texture coordinates: the face's dominant axis picks the plane (ground faces map x, y; walls
// x or y along u and -z along v, so a texture's top is up), `scale` repeats per model unit. Periodic
// textures then continue across faces and from one tile to the next.
glm::vec2 planar_uv(glm::vec3 p, glm::vec3 n, float scale) {
  glm::vec3 a = glm::abs(n);
  if (a.z >= a.x && a.z >= a.y) return glm::vec2(p.x, -p.y) * scale;
  if (a.x >= a.y) return glm::vec2(n.x > 0 ? p.y : -p.y, -p.z) * scale;
  return glm::vec2(n.y > 0 ? -p.x : p.x, -p.z) * scale;
}

// A flat planar polygon, counter-clockwise seen from outside; its normal follows from that winding.
void add_polygon(Part& part, std::initializer_list<glm::vec3> corners, glm::vec3 color = glm::vec3(1.0f),
                 float uv_scale = 0.5f) {
  std::vector<glm::vec3> p(corners);
  // Newell's normal: exact for planar polygons whatever corner comes first.
  glm::vec3 n(0.0f);
  for (size_t i = 0; i < p.size(); ++i) n += glm::cross(p[i], p[(i + 1) % p.size()]);
  n = glm::normalize(n);
  auto base = uint32_t(part.vertices.size());
  for (const glm::vec3& q : p) part.vertices.push_back({q, n, color, planar_uv(q, n, uv_scale)});
  for (uint32_t i = 1; i + 1 < p.size(); ++i) part.indices.insert(part.indices.end(), {base, base + i, base + i + 1});
}

// An axis-aligned box, every face outward.
void add_box(Part& part, glm::vec3 lo, glm::vec3 hi, glm::vec3 color = glm::vec3(1.0f), float uv_scale = 0.5f) {
  const float x0 = lo.x, y0 = lo.y, z0 = lo.z, x1 = hi.x, y1 = hi.y, z1 = hi.z;
  add_polygon(part, {{x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}}, color, uv_scale);  // top
  add_polygon(part, {{x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0}}, color, uv_scale);  // bottom
  add_polygon(part, {{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}}, color, uv_scale);  // -Y
  add_polygon(part, {{x1, y1, z0}, {x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}}, color, uv_scale);  // +Y
  add_polygon(part, {{x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}}, color, uv_scale);  // +X
  add_polygon(part, {{x0, y1, z0}, {x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}}, color, uv_scale);  // -X
}

// A surface of revolution about the Z axis through `centre`: `profile` lists (radius, z) from bottom to
// top; smooth normals from the profile's slope (outward, or inward for an inner wall). Texture u runs
// round (a whole number of repeats, so it closes), v up. With `staves`, u and v swap so a planked
// texture's boards stand upright (a barrel).
void add_lathe(Part& part, glm::vec3 centre, const std::vector<glm::vec2>& profile, uint32_t segments, bool inward = false,
               float uv_scale = 0.5f, bool staves = false) {
  const float girth = 2.0f * kPi * std::max_element(profile.begin(), profile.end(), [](glm::vec2 a, glm::vec2 b) {
                                       return a.x < b.x;
                                     })->x;
  const float repeats = std::max(1.0f, std::round(girth * uv_scale));
  for (size_t k = 0; k + 1 < profile.size(); ++k) {
    const glm::vec2 a = profile[k], b = profile[k + 1];
    const glm::vec2 slope = glm::normalize(b - a);
    const glm::vec2 outward(slope.y, -slope.x);  // (radial, z), pointing away from the axis for rising profiles
    auto base = uint32_t(part.vertices.size());
    for (uint32_t i = 0; i <= segments; ++i) {
      const float angle = 2.0f * kPi * float(i) / float(segments);
      const glm::vec3 radial(std::cos(angle), std::sin(angle), 0.0f);
      glm::vec3 n = glm::normalize(radial * outward.x + glm::vec3(0, 0, outward.y));
      if (inward) n = -n;
      const float u = repeats * float(i) / float(segments);
      for (const glm::vec2 q : {a, b}) {
        glm::vec2 uv(u, -q.y * uv_scale);
        if (staves) uv = glm::vec2(uv.y, uv.x);
        part.vertices.push_back({centre + radial * q.x + glm::vec3(0, 0, q.y), n, glm::vec3(1.0f), uv});
      }
    }
    // A ring of radius 0 is a point: its triangles of the band would be degenerate and are left out.
    for (uint32_t i = 0; i < segments; ++i) {
      const uint32_t a0 = base + 2 * i, b0 = a0 + 1, a1 = a0 + 2, b1 = a0 + 3;
      if (a.x > 0.0f) {
        if (inward)
          part.indices.insert(part.indices.end(), {a0, b1, a1});
        else
          part.indices.insert(part.indices.end(), {a0, a1, b1});
      }
      if (b.x > 0.0f) {
        if (inward)
          part.indices.insert(part.indices.end(), {a0, b0, b1});
        else
          part.indices.insert(part.indices.end(), {a0, b1, b0});
      }
    }
  }
}

// A flat disc at height z facing up (or down), as a fan.
void add_disc(Part& part, glm::vec3 centre, float radius, uint32_t segments, bool up = true, float uv_scale = 0.5f) {
  const glm::vec3 n(0, 0, up ? 1.0f : -1.0f);
  auto base = uint32_t(part.vertices.size());
  part.vertices.push_back({centre, n, glm::vec3(1.0f), planar_uv(centre, n, uv_scale)});
  for (uint32_t i = 0; i < segments; ++i) {
    const float angle = 2.0f * kPi * float(i) / float(segments);
    const glm::vec3 p = centre + glm::vec3(std::cos(angle), std::sin(angle), 0.0f) * radius;
    part.vertices.push_back({p, n, glm::vec3(1.0f), planar_uv(p, n, uv_scale)});
  }
  for (uint32_t i = 0; i < segments; ++i) {
    const uint32_t a = base + 1 + i, b = base + 1 + (i + 1) % segments;
    if (up)
      part.indices.insert(part.indices.end(), {base, a, b});
    else
      part.indices.insert(part.indices.end(), {base, b, a});
  }
}

uint32_t mix_bits(uint32_t x) {
  x ^= x >> 16, x *= 0x7FEB352Du, x ^= x >> 15, x *= 0x846CA68Bu, x ^= x >> 16;
  return x;
}
float jitter(uint32_t seed, uint32_t i) { return float(mix_bits(seed * 7919u + i) % 10000u) / 10000.0f - 0.5f; }

// A lumpy, faceted ball (foliage): a UV sphere whose radius varies per vertex, flat-shaded so every
// facet catches the light on its own.
void add_blob(Part& part, glm::vec3 centre, glm::vec3 radii, uint32_t seed, float uv_scale = 0.8f) {
  constexpr uint32_t kSegments = 9, kRings = 6;
  auto point = [&](uint32_t ring, uint32_t segment) {
    const float polar = kPi * float(ring) / float(kRings) - kPi / 2.0f;
    const float angle = 2.0f * kPi * float(segment % kSegments) / float(kSegments) + 0.3f * float(ring);
    const bool pole = ring == 0 || ring == kRings;
    const float lump = 1.0f + (pole ? 0.0f : 0.22f * jitter(seed, ring * 64 + segment % kSegments));
    glm::vec3 d(std::cos(polar) * std::cos(angle), std::cos(polar) * std::sin(angle), std::sin(polar));
    return centre + d * radii * lump;
  };
  for (uint32_t r = 0; r < kRings; ++r)
    for (uint32_t s = 0; s < kSegments; ++s) {
      const glm::vec3 a = point(r, s), b = point(r, s + 1), c = point(r + 1, s + 1), d = point(r + 1, s);
      if (r > 0) add_polygon(part, {a, b, c}, glm::vec3(1.0f), uv_scale);
      if (r + 1 < kRings) add_polygon(part, {a, c, d}, glm::vec3(1.0f), uv_scale);
    }
}

// ---- Materials -------------------------------------------------------------------------------------

const MaterialSpec kGrass{"grass", {1.0, 1.0, 1.0, 1.0}, 0.0, 0.95, DemoTexture::grass};
const MaterialSpec kDirt{"dirt", {1.0, 1.0, 1.0, 1.0}, 0.0, 1.0, DemoTexture::dirt};
const MaterialSpec kSoil{"soil", {1.0, 1.0, 1.0, 1.0}, 0.0, 1.0, DemoTexture::soil};
const MaterialSpec kMasonry{"masonry", {1.0, 1.0, 1.0, 1.0}, 0.0, 0.9, DemoTexture::stone};
const MaterialSpec kPaving{"paving", {1.0, 1.0, 1.0, 1.0}, 0.0, 0.7, DemoTexture::cobble};
const MaterialSpec kMortar{"mortar", {0.09, 0.08, 0.07, 1.0}, 0.0, 1.0, std::nullopt};
const MaterialSpec kRoof{"roof-tiles", {1.0, 1.0, 1.0, 1.0}, 0.0, 0.75, DemoTexture::roof};
const MaterialSpec kPlaster{"plaster", {1.0, 1.0, 1.0, 1.0}, 0.0, 0.95, DemoTexture::plaster};
const MaterialSpec kTimber{"timber", {0.55, 0.5, 0.45, 1.0}, 0.0, 0.85, DemoTexture::wood};
const MaterialSpec kPlanks{"planks", {1.0, 1.0, 1.0, 1.0}, 0.0, 0.8, DemoTexture::wood};
const MaterialSpec kBark{"bark", {1.0, 1.0, 1.0, 1.0}, 0.0, 1.0, DemoTexture::bark};
const MaterialSpec kLeaves{"leaves", {1.0, 1.0, 1.0, 1.0}, 0.0, 0.8, DemoTexture::leaves};
const MaterialSpec kIron{"iron", {0.10, 0.10, 0.11, 1.0}, 1.0, 0.45, std::nullopt};
const MaterialSpec kGlass{"lantern-glass", {0.9, 0.75, 0.4, 1.0}, 0.0, 0.12, std::nullopt};
const MaterialSpec kWindow{"window-glass", {0.03, 0.05, 0.09, 1.0}, 0.0, 0.08, std::nullopt};
const MaterialSpec kWater{"water", {0.01, 0.03, 0.05, 1.0}, 0.0, 0.05, std::nullopt};
const MaterialSpec kFlame{"flame", {1.0, 0.62, 0.16, 1.0}, 0.0, 1.0, std::nullopt};
const MaterialSpec kShadowInside{"interior", {0.02, 0.015, 0.01, 1.0}, 0.0, 1.0, std::nullopt};
const MaterialSpec kBrass{"brass", {0.85, 0.6, 0.25, 1.0}, 1.0, 0.35, std::nullopt};
constexpr float kTileHalfHeight = 0.4f;  // the seed tiles' z range, one stack level

// ---- Tiles ----------------------------------------------------------------------------------------

// A 2 x 2 x 0.8 slab: `top` on the upward face, soil on the others.
Mesh ground_tile(const MaterialSpec& top) {
  Mesh mesh;
  const float h = kTileHalfHeight;
  add_polygon(mesh.part(top), {{-1, -1, h}, {1, -1, h}, {1, 1, h}, {-1, 1, h}});
  Part& soil = mesh.part(kSoil);
  add_polygon(soil, {{-1, -1, -h}, {-1, 1, -h}, {1, 1, -h}, {1, -1, -h}});
  add_polygon(soil, {{-1, -1, -h}, {1, -1, -h}, {1, -1, h}, {-1, -1, h}});  // -Y
  add_polygon(soil, {{1, 1, -h}, {-1, 1, -h}, {-1, 1, h}, {1, 1, h}});      // +Y
  add_polygon(soil, {{1, -1, -h}, {1, 1, -h}, {1, 1, h}, {1, -1, h}});      // +X
  add_polygon(soil, {{-1, 1, -h}, {-1, -1, -h}, {-1, -1, h}, {-1, 1, h}});  // -X
  return mesh;
}

// Turns a point `quarter_turns` x 90 degrees counter-clockwise about Z: exact on the corners (+-1, +-1).
glm::vec3 turn(glm::vec3 p, int quarter_turns) {
  for (int i = 0; i < quarter_turns; ++i) p = glm::vec3(-p.y, p.x, p.z);
  return p;
}

// A ramp over the whole cell, a full level high at y = -1 and zero at y = +1 (its slope faces +Y),
// turned `quarter_turns` x 90 degrees counter-clockwise about Z.
Mesh slope_tile(int quarter_turns) {
  const float h = kTileHalfHeight;
  auto t = [&](glm::vec3 p) { return turn(p, quarter_turns); };
  Mesh mesh;
  add_polygon(mesh.part(kGrass), {t({-1, -1, h}), t({1, -1, h}), t({1, 1, -h}), t({-1, 1, -h})});
  Part& soil = mesh.part(kSoil);
  add_polygon(soil, {t({-1, -1, -h}), t({-1, 1, -h}), t({1, 1, -h}), t({1, -1, -h})});  // bottom
  add_polygon(soil, {t({-1, -1, -h}), t({1, -1, -h}), t({1, -1, h}), t({-1, -1, h})});  // high side
  add_polygon(soil, {t({1, -1, -h}), t({1, 1, -h}), t({1, -1, h})});                     // +X end
  add_polygon(soil, {t({-1, 1, -h}), t({-1, -1, -h}), t({-1, -1, h})});                  // -X end
  return mesh;
}

// Four stone steps up one level: the top step level with the tile top (z 0.4) at y = -1, the lowest
// a step above the tile bottom at y = +1 (the stairs face +Y), turned as slope_tile.
Mesh stairs_tile(int quarter_turns) {
  const float h = kTileHalfHeight;
  constexpr int kSteps = 4;
  auto t = [&](glm::vec3 p) { return turn(p, quarter_turns); };
  Mesh mesh;
  Part& stone = mesh.part(kMasonry);
  Part& soil = mesh.part(kSoil);
  for (int i = 0; i < kSteps; ++i) {
    // Step i (0 = top) spans y in [y0, y1] with its tread at z.
    const float y0 = -1.0f + 0.5f * float(i), y1 = y0 + 0.5f, z = h - 0.2f * float(i);
    const float below = i + 1 == kSteps ? -h : h - 0.2f * float(i + 1);  // exactly the tile bottom at the end
    add_polygon(stone, {t({-1, y0, z}), t({1, y0, z}), t({1, y1, z}), t({-1, y1, z})});          // tread
    add_polygon(stone, {t({1, y1, below}), t({-1, y1, below}), t({-1, y1, z}), t({1, y1, z})});  // riser
    // Side walls under the tread, down to the tile bottom.
    add_polygon(soil, {t({1, y0, -h}), t({1, y1, -h}), t({1, y1, z}), t({1, y0, z})});
    add_polygon(soil, {t({-1, y1, -h}), t({-1, y0, -h}), t({-1, y0, z}), t({-1, y1, z})});
  }
  add_polygon(soil, {t({-1, -1, -h}), t({-1, 1, -h}), t({1, 1, -h}), t({1, -1, -h})});  // bottom
  add_polygon(soil, {t({-1, -1, -h}), t({1, -1, -h}), t({1, -1, h}), t({-1, -1, h})});  // back
  return mesh;
}

// Paving: a 4 x 4 grid of bevelled stones, each its own shade and a little uneven, standing 0.06 above
// the mortar; their tops reach the tile top (z 0.4), where props stand. The bevels catch the light.
Mesh cobble_tile() {
  Mesh mesh;
  mesh.vertex_colors = true;
  const float h = kTileHalfHeight, bed = h - 0.06f, bevel = 0.05f;
  add_polygon(mesh.part(kMortar), {{-1, -1, bed}, {1, -1, bed}, {1, 1, bed}, {-1, 1, bed}});
  Part& stone = mesh.part(kPaving);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const auto id = uint32_t(j * 4 + i);
      const float x0 = -1.0f + 0.5f * float(i) + 0.03f + 0.02f * jitter(id, 1), x1 = x0 + 0.44f + 0.02f * jitter(id, 2);
      const float y0 = -1.0f + 0.5f * float(j) + 0.03f + 0.02f * jitter(id, 3), y1 = y0 + 0.44f + 0.02f * jitter(id, 4);
      const float top = h - 0.012f * (0.5f + jitter(id, 5));  // within 0.012 below the tile top
      const glm::vec3 shade = glm::vec3(1.0f, 0.97f, 0.92f) * (0.8f + 0.5f * jitter(id, 6));
      add_polygon(stone, {{x0 + bevel, y0 + bevel, top}, {x1 - bevel, y0 + bevel, top}, {x1 - bevel, y1 - bevel, top},
                          {x0 + bevel, y1 - bevel, top}},
                  shade);
      add_polygon(stone, {{x0, y0, bed}, {x1, y0, bed}, {x1 - bevel, y0 + bevel, top}, {x0 + bevel, y0 + bevel, top}}, shade);
      add_polygon(stone, {{x1, y0, bed}, {x1, y1, bed}, {x1 - bevel, y1 - bevel, top}, {x1 - bevel, y0 + bevel, top}}, shade);
      add_polygon(stone, {{x1, y1, bed}, {x0, y1, bed}, {x0 + bevel, y1 - bevel, top}, {x1 - bevel, y1 - bevel, top}}, shade);
      add_polygon(stone, {{x0, y1, bed}, {x0, y0, bed}, {x0 + bevel, y0 + bevel, top}, {x0 + bevel, y1 - bevel, top}}, shade);
    }
  Part& soil = mesh.part(kSoil);
  add_polygon(soil, {{-1, -1, -h}, {-1, 1, -h}, {1, 1, -h}, {1, -1, -h}});
  add_polygon(soil, {{-1, -1, -h}, {1, -1, -h}, {1, -1, bed}, {-1, -1, bed}});
  add_polygon(soil, {{1, 1, -h}, {-1, 1, -h}, {-1, 1, bed}, {1, 1, bed}});
  add_polygon(soil, {{1, -1, -h}, {1, 1, -h}, {1, 1, bed}, {1, -1, bed}});
  add_polygon(soil, {{-1, 1, -h}, {-1, -1, -h}, {-1, -1, bed}, {-1, 1, bed}});
  return mesh;
}

// ---- Structures (stand on z = 0, origin at the centre of their footprint) ----------------------------

// A dry-stone wall along X over one cell, with a projecting cap course.
Mesh wall() {
  Mesh mesh;
  Part& stone = mesh.part(kMasonry);
  add_box(stone, {-1.0f, -0.2f, 0.0f}, {1.0f, 0.2f, 0.95f}, glm::vec3(1.0f), 0.8f);
  add_box(stone, {-1.0f, -0.26f, 0.95f}, {1.0f, 0.26f, 1.1f}, glm::vec3(0.75f), 0.8f);
  return mesh;
}

// A cottage two cells square: stone footing, lime-washed walls framed in timber, a doorway in the
// -Y wall (its dark interior and floor visible through it), two windows in the +X wall, a gabled
// clay-tile roof with its ridge along X, and a chimney.
Mesh house() {
  Mesh mesh;
  constexpr float kHalf = 1.85f, kThick = 0.16f, kFoot = 0.35f, kEaves = 2.05f, kRidge = 3.3f;
  constexpr float kDoorHalf = 0.42f, kDoorTop = 1.55f;
  Part& stone = mesh.part(kMasonry);
  Part& plaster = mesh.part(kPlaster);
  Part& timber = mesh.part(kTimber);
  // Walls as slabs of kThick; the -Y wall in three pieces round the doorway.
  auto wall_slab = [&](glm::vec3 lo, glm::vec3 hi) {
    add_box(stone, lo, {hi.x, hi.y, kFoot}, glm::vec3(1.0f), 0.8f);
    add_box(plaster, {lo.x, lo.y, kFoot}, hi, glm::vec3(1.0f), 0.6f);
  };
  wall_slab({-kHalf, kHalf - kThick, 0}, {kHalf, kHalf, kEaves});                      // +Y
  wall_slab({-kHalf, -kHalf + kThick, 0}, {-kHalf + kThick, kHalf - kThick, kEaves});  // -X
  wall_slab({kHalf - kThick, -kHalf + kThick, 0}, {kHalf, kHalf - kThick, kEaves});    // +X
  wall_slab({-kHalf, -kHalf, 0}, {-kDoorHalf, -kHalf + kThick, kEaves});                // -Y, left of the door
  wall_slab({kDoorHalf, -kHalf, 0}, {kHalf, -kHalf + kThick, kEaves});                  // -Y, right
  add_box(plaster, {-kDoorHalf, -kHalf, kDoorTop}, {kDoorHalf, -kHalf + kThick, kEaves}, glm::vec3(1.0f), 0.6f);
  // Inside: a dark floor and ceiling, so the doorway shows a room, not the sky.
  Part& inside = mesh.part(kShadowInside);
  add_polygon(inside, {{-kHalf, -kHalf, 0.02f}, {kHalf, -kHalf, 0.02f}, {kHalf, kHalf, 0.02f}, {-kHalf, kHalf, 0.02f}});
  add_polygon(inside, {{-kHalf, kHalf, kEaves}, {kHalf, kHalf, kEaves}, {kHalf, -kHalf, kEaves}, {-kHalf, -kHalf, kEaves}});
  // Timber: corner posts, a beam round the top, the door frame, a lintel.
  for (float x : {-kHalf - 0.03f, kHalf - 0.13f})
    for (float y : {-kHalf - 0.03f, kHalf - 0.13f}) add_box(timber, {x, y, kFoot}, {x + 0.16f, y + 0.16f, kEaves});
  add_box(timber, {-kHalf - 0.04f, -kHalf - 0.04f, kEaves - 0.16f}, {kHalf + 0.04f, -kHalf + 0.02f, kEaves});
  add_box(timber, {kHalf - 0.02f, -kHalf - 0.04f, kEaves - 0.16f}, {kHalf + 0.04f, kHalf + 0.04f, kEaves});
  add_box(timber, {-kDoorHalf - 0.1f, -kHalf - 0.04f, 0.0f}, {-kDoorHalf, -kHalf + kThick, kDoorTop});
  add_box(timber, {kDoorHalf, -kHalf - 0.04f, 0.0f}, {kDoorHalf + 0.1f, -kHalf + kThick, kDoorTop});
  add_box(timber, {-kDoorHalf - 0.1f, -kHalf - 0.04f, kDoorTop}, {kDoorHalf + 0.1f, -kHalf + kThick, kDoorTop + 0.12f});
  // Windows in the +X wall: dark glass in a frame, a sill below.
  Part& glass = mesh.part(kWindow);
  for (float y : {-0.85f, 0.55f}) {
    const float y0 = y, y1 = y + 0.5f, z0 = 0.85f, z1 = 1.5f, x = kHalf + 0.005f;
    add_polygon(glass, {{x, y0, z0}, {x, y1, z0}, {x, y1, z1}, {x, y0, z1}});
    add_box(timber, {kHalf, y0 - 0.07f, z0 - 0.1f}, {kHalf + 0.08f, y1 + 0.07f, z0});
    add_box(timber, {kHalf, y0 - 0.07f, z1}, {kHalf + 0.05f, y1 + 0.07f, z1 + 0.07f});
    add_box(timber, {kHalf, y0 - 0.07f, z0}, {kHalf + 0.05f, y0, z1});
    add_box(timber, {kHalf, y1, z0}, {kHalf + 0.05f, y1 + 0.07f, z1});
    add_box(timber, {kHalf, y0 + 0.22f, z0}, {kHalf + 0.04f, y0 + 0.28f, z1});
  }
  // Gables: plaster triangles over the -X and +X walls.
  for (float x : {-kHalf, kHalf}) {
    const float s = x > 0 ? 1.0f : -1.0f;
    if (s > 0)
      add_polygon(plaster, {{x, -kHalf, kEaves}, {x, kHalf, kEaves}, {x, 0, kRidge - 0.05f}}, glm::vec3(1.0f), 0.6f);
    else
      add_polygon(plaster, {{x, kHalf, kEaves}, {x, -kHalf, kEaves}, {x, 0, kRidge - 0.05f}}, glm::vec3(1.0f), 0.6f);
  }
  // Roof: two tiled slopes overhanging the walls, with undersides and edges so no view sees through.
  Part& roof = mesh.part(kRoof);
  constexpr float kOverX = 2.1f, kOverY = 2.2f, kDrop = (kRidge - kEaves) * (kOverY - kHalf) / kHalf, kSlab = 0.1f;
  const float low = kEaves - kDrop;
  add_polygon(roof, {{-kOverX, -kOverY, low}, {kOverX, -kOverY, low}, {kOverX, 0, kRidge}, {-kOverX, 0, kRidge}}, glm::vec3(1.0f), 0.9f);
  add_polygon(roof, {{kOverX, kOverY, low}, {-kOverX, kOverY, low}, {-kOverX, 0, kRidge}, {kOverX, 0, kRidge}}, glm::vec3(1.0f), 0.9f);
  add_polygon(timber, {{-kOverX, 0, kRidge - kSlab}, {kOverX, 0, kRidge - kSlab}, {kOverX, -kOverY, low - kSlab}, {-kOverX, -kOverY, low - kSlab}});
  add_polygon(timber, {{kOverX, 0, kRidge - kSlab}, {-kOverX, 0, kRidge - kSlab}, {-kOverX, kOverY, low - kSlab}, {kOverX, kOverY, low - kSlab}});
  for (float y : {-kOverY, kOverY}) {  // eaves edges
    if (y < 0)
      add_polygon(timber, {{-kOverX, y, low - kSlab}, {kOverX, y, low - kSlab}, {kOverX, y, low}, {-kOverX, y, low}});
    else
      add_polygon(timber, {{kOverX, y, low - kSlab}, {-kOverX, y, low - kSlab}, {-kOverX, y, low}, {kOverX, y, low}});
  }
  for (float x : {-kOverX, kOverX}) {  // verge edges, one triangle strip per side
    for (float y : {-kOverY, kOverY}) {
      glm::vec3 a{x, 0, kRidge}, b{x, y, low}, c{x, y, low - kSlab}, d{x, 0, kRidge - kSlab};
      if ((x > 0) == (y < 0))
        add_polygon(timber, {a, b, c, d});
      else
        add_polygon(timber, {a, d, c, b});
    }
  }
  add_box(timber, {-kOverX, -0.08f, kRidge - 0.04f}, {kOverX, 0.08f, kRidge + 0.1f});  // ridge board
  add_box(stone, {0.7f, 0.55f, 2.6f}, {1.15f, 1.0f, 3.85f}, glm::vec3(0.9f), 0.8f);     // chimney
  add_box(stone, {0.65f, 0.5f, 3.85f}, {1.2f, 1.05f, 3.95f}, glm::vec3(0.7f), 0.8f);
  return mesh;
}

// A stone well: a round kerb with its dark water, two posts, a crossbeam with a rope drum, a small roof.
Mesh well() {
  Mesh mesh;
  Part& stone = mesh.part(kMasonry);
  add_lathe(stone, {}, {{0.55f, 0.0f}, {0.55f, 0.6f}}, 24, false, 0.8f);
  add_lathe(stone, {}, {{0.42f, 0.25f}, {0.42f, 0.6f}}, 24, true, 0.8f);
  // The kerb's top: a ring between the walls.
  {
    auto base = uint32_t(stone.vertices.size());
    constexpr uint32_t kSegments = 24;
    for (uint32_t i = 0; i <= kSegments; ++i) {
      const float a = 2.0f * kPi * float(i) / float(kSegments);
      const glm::vec3 r(std::cos(a), std::sin(a), 0.0f);
      for (float radius : {0.42f, 0.57f}) {
        const glm::vec3 p = r * radius + glm::vec3(0, 0, 0.62f);
        stone.vertices.push_back({p, {0, 0, 1}, glm::vec3(0.8f), planar_uv(p, {0, 0, 1}, 0.8f)});
      }
    }
    for (uint32_t i = 0; i < kSegments; ++i) {
      const uint32_t a0 = base + 2 * i, b0 = a0 + 1, a1 = a0 + 2, b1 = a0 + 3;
      stone.indices.insert(stone.indices.end(), {a0, b0, b1, a0, b1, a1});
    }
    add_lathe(stone, {}, {{0.57f, 0.58f}, {0.57f, 0.62f}}, 24, false, 0.8f);
  }
  add_disc(mesh.part(kWater), {0, 0, 0.3f}, 0.42f, 24);
  Part& timber = mesh.part(kTimber);
  for (float x : {-0.62f, 0.5f}) add_box(timber, {x, -0.06f, 0.0f}, {x + 0.12f, 0.06f, 1.45f});
  add_box(timber, {-0.62f, -0.05f, 1.2f}, {0.62f, 0.05f, 1.28f});
  Part& roof = mesh.part(kRoof);
  add_polygon(roof, {{-0.8f, -0.5f, 1.35f}, {0.8f, -0.5f, 1.35f}, {0.8f, 0, 1.75f}, {-0.8f, 0, 1.75f}}, glm::vec3(1.0f), 1.2f);
  add_polygon(roof, {{0.8f, 0.5f, 1.35f}, {-0.8f, 0.5f, 1.35f}, {-0.8f, 0, 1.75f}, {0.8f, 0, 1.75f}}, glm::vec3(1.0f), 1.2f);
  add_polygon(timber, {{-0.8f, 0, 1.7f}, {0.8f, 0, 1.7f}, {0.8f, -0.5f, 1.3f}, {-0.8f, -0.5f, 1.3f}});
  add_polygon(timber, {{0.8f, 0, 1.7f}, {-0.8f, 0, 1.7f}, {-0.8f, 0.5f, 1.3f}, {0.8f, 0.5f, 1.3f}});
  return mesh;
}

// ---- Props (stand on z = 0, origin at the centre of their foot) --------------------------------------

// A box whose every face is a 3 x 3 grid: a dark frame round a lighter panel. Each grid cell has its
// own vertices so the colours stay crisp instead of blending across the cell; the planks texture
// gives them grain.
Mesh crate() {
  constexpr float kHalf = 0.45f, kFrame = 0.11f;
  const glm::vec3 frame(0.45f, 0.32f, 0.25f), panel(1.0f, 0.85f, 0.7f);
  Mesh mesh;
  mesh.vertex_colors = true;
  Part& part = mesh.part(kPlanks);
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
        add_polygon(part, {c + u * u0 + v * v0, c + u * u1 + v * v0, c + u * u1 + v * v1, c + u * u0 + v * v1}, colour,
                    1.0f);
      }
  }
  return mesh;
}

// A barrel: bulging upright staves, a lid, three iron hoops.
Mesh barrel() {
  Mesh mesh;
  constexpr float kHeight = 0.95f;
  auto radius = [](float z) { return 0.27f + 0.06f * std::sin(kPi * z / kHeight); };
  std::vector<glm::vec2> profile;
  for (int i = 0; i <= 8; ++i) {
    const float z = kHeight * float(i) / 8.0f;
    profile.push_back({radius(z), z});
  }
  add_lathe(mesh.part(kPlanks), {}, profile, 20, false, 1.0f, true);
  add_disc(mesh.part(kPlanks), {0, 0, kHeight - 0.03f}, radius(kHeight) - 0.01f, 20, true, 1.0f);
  add_lathe(mesh.part(kPlanks), {}, {{radius(kHeight), kHeight}, {radius(kHeight) - 0.02f, kHeight - 0.03f}}, 20, false, 1.0f);
  Part& iron = mesh.part(kIron);
  for (float z : {0.1f, 0.48f, 0.84f}) {
    const float r = radius(z) + 0.012f;
    add_lathe(iron, {}, {{r - 0.01f, z - 0.045f}, {r, z - 0.035f}, {r, z + 0.035f}, {r - 0.01f, z + 0.045f}}, 20);
  }
  return mesh;
}

// A deciduous tree: a tapering trunk and a crown of four lumpy, faceted masses of leaves.
Mesh tree() {
  Mesh mesh;
  add_lathe(mesh.part(kBark), {}, {{0.16f, 0.0f}, {0.12f, 0.5f}, {0.09f, 1.3f}, {0.05f, 1.8f}}, 10, false, 1.0f);
  Part& leaves = mesh.part(kLeaves);
  add_blob(leaves, {0.0f, 0.0f, 1.75f}, {0.62f, 0.62f, 0.52f}, 1);
  add_blob(leaves, {0.32f, 0.22f, 1.45f}, {0.42f, 0.42f, 0.36f}, 2);
  add_blob(leaves, {-0.3f, -0.18f, 1.5f}, {0.45f, 0.45f, 0.38f}, 3);
  add_blob(leaves, {-0.05f, 0.1f, 2.2f}, {0.4f, 0.4f, 0.34f}, 4);
  return mesh;
}

Mesh bush() {
  Mesh mesh;
  Part& leaves = mesh.part(kLeaves);
  add_blob(leaves, {0.0f, 0.0f, 0.3f}, {0.42f, 0.4f, 0.32f}, 11);
  add_blob(leaves, {0.22f, -0.12f, 0.22f}, {0.26f, 0.26f, 0.22f}, 12);
  add_blob(leaves, {-0.2f, 0.15f, 0.24f}, {0.28f, 0.26f, 0.22f}, 13);
  return mesh;
}

// A torch: a wooden pole, an iron basket, a flame. Its light (the scene's) sits in front of the flame.
Mesh torch() {
  Mesh mesh;
  add_lathe(mesh.part(kTimber), {}, {{0.075f, 0.0f}, {0.06f, 1.05f}}, 10, false, 1.0f);
  add_lathe(mesh.part(kIron), {}, {{0.05f, 1.0f}, {0.13f, 1.16f}, {0.15f, 1.22f}}, 12);
  add_lathe(mesh.part(kIron), {}, {{0.15f, 1.22f}, {0.13f, 1.22f}}, 12);
  std::vector<glm::vec2> flame;
  for (int i = 0; i <= 8; ++i) {
    const float t = float(i) / 8.0f;
    flame.push_back({0.12f * std::sin(kPi * std::pow(1.0f - t, 0.8f)), 1.14f + 0.42f * t});
  }
  add_lathe(mesh.part(kFlame), {}, flame, 12);
  return mesh;
}

// A lamp post: a stone foot, an iron pole, a glazed lantern under a pyramid cap.
Mesh lamp() {
  Mesh mesh;
  add_lathe(mesh.part(kMasonry), {}, {{0.2f, 0.0f}, {0.2f, 0.18f}, {0.1f, 0.26f}}, 12, false, 1.0f);
  add_disc(mesh.part(kMasonry), {0, 0, 0.26f}, 0.1f, 12);
  Part& iron = mesh.part(kIron);
  add_lathe(iron, {}, {{0.065f, 0.26f}, {0.055f, 1.9f}}, 10);
  add_box(iron, {-0.15f, -0.15f, 1.9f}, {0.15f, 0.15f, 1.94f});
  for (float x : {-0.15f, 0.12f})
    for (float y : {-0.15f, 0.12f}) add_box(iron, {x, y, 1.94f}, {x + 0.03f, y + 0.03f, 2.28f});
  add_box(mesh.part(kGlass), {-0.13f, -0.13f, 1.94f}, {0.13f, 0.13f, 2.28f});
  add_polygon(iron, {{-0.2f, -0.2f, 2.28f}, {0.2f, -0.2f, 2.28f}, {0.0f, 0.0f, 2.46f}});
  add_polygon(iron, {{0.2f, -0.2f, 2.28f}, {0.2f, 0.2f, 2.28f}, {0.0f, 0.0f, 2.46f}});
  add_polygon(iron, {{0.2f, 0.2f, 2.28f}, {-0.2f, 0.2f, 2.28f}, {0.0f, 0.0f, 2.46f}});
  add_polygon(iron, {{-0.2f, 0.2f, 2.28f}, {-0.2f, -0.2f, 2.28f}, {0.0f, 0.0f, 2.46f}});
  add_lathe(mesh.part(kBrass), {}, {{0.03f, 2.46f}, {0.03f, 2.52f}}, 8);
  return mesh;
}

// ---- The list ----------------------------------------------------------------------------------------

struct Recipe {
  const char* name;
  DemoModelKind kind;
  uint32_t facings;
  Mesh (*build)();  // null for the character, which has its own writer (demo_character.h)
};

const std::array<Recipe, 19> kRecipes = {{
    {"tile-flat", DemoModelKind::tile, 1, [] { return ground_tile(kGrass); }},
    {"tile-dirt", DemoModelKind::tile, 1, [] { return ground_tile(kDirt); }},
    {"tile-cobble", DemoModelKind::tile, 1, cobble_tile},
    {"tile-slope-ne", DemoModelKind::tile, 1, [] { return slope_tile(0); }},
    {"tile-slope-se", DemoModelKind::tile, 1, [] { return slope_tile(3); }},
    {"tile-slope-sw", DemoModelKind::tile, 1, [] { return slope_tile(2); }},
    {"tile-slope-nw", DemoModelKind::tile, 1, [] { return slope_tile(1); }},
    {"tile-stairs-ne", DemoModelKind::tile, 1, [] { return stairs_tile(0); }},
    {"tile-stairs-sw", DemoModelKind::tile, 1, [] { return stairs_tile(2); }},
    {"wall", DemoModelKind::structure, 4, wall},
    {"house", DemoModelKind::structure, 1, house},
    {"well", DemoModelKind::structure, 1, well},
    {"crate", DemoModelKind::prop, 8, crate},
    {"barrel", DemoModelKind::prop, 1, barrel},
    {"tree", DemoModelKind::prop, 4, tree},
    {"bush", DemoModelKind::prop, 4, bush},
    {"torch", DemoModelKind::prop, 1, torch},
    {"lamp", DemoModelKind::prop, 1, lamp},
    {"walker", DemoModelKind::character, 8, nullptr},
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
  // Textures: one image per texture the materials use, in first-use order.
  std::map<DemoTexture, size_t> texture_index;
  json images = json::array(), textures = json::array();
  for (const MaterialSpec& m : mesh.materials)
    if (m.texture && !texture_index.count(*m.texture)) {
      texture_index[*m.texture] = textures.size();
      images.push_back(buffer.add_png_image(demo_texture(*m.texture), to_string(*m.texture)));
      textures.push_back({{"source", images.size() - 1}, {"sampler", 0}});
    }
  for (const Part& part : mesh.parts) {
    if (part.indices.empty()) continue;
    std::vector<glm::vec3> positions, normals, colors;
    std::vector<glm::vec2> uvs;
    for (const Vertex& v : part.vertices) {
      positions.push_back(to_file(v.position, up));
      normals.push_back(to_file(v.normal, up));
      colors.push_back(v.color);
      uvs.push_back(v.uv);
    }
    json attributes = {{"POSITION", buffer.add_vec3s(positions, true)}, {"NORMAL", buffer.add_vec3s(normals, false)}};
    if (mesh.vertex_colors) attributes["COLOR_0"] = buffer.add_vec3s(colors, false);
    if (mesh.materials[part.material].texture) attributes["TEXCOORD_0"] = buffer.add_vec2s(uvs);
    primitives.push_back({{"attributes", attributes},
                          {"indices", buffer.add_indices(part.indices, part.vertices.size())},
                          {"material", part.material},
                          {"mode", 4}});  // TRIANGLES
  }
  json materials = json::array();
  for (const MaterialSpec& m : mesh.materials) {
    json pbr = {{"baseColorFactor", m.base_color}, {"metallicFactor", m.metallic}, {"roughnessFactor", m.roughness}};
    if (m.texture) pbr["baseColorTexture"] = {{"index", texture_index.at(*m.texture)}};
    materials.push_back({{"name", m.name}, {"pbrMetallicRoughness", pbr}});
  }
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
  if (!textures.empty()) {
    file["images"] = images;
    file["textures"] = textures;
    file["samplers"] = {{{"magFilter", 9729}, {"minFilter", 9729}, {"wrapS", 10497}, {"wrapT", 10497}}};  // linear, repeat
  }
  return gltf::to_text(file);
}

}  // namespace

std::vector<DemoModel> demo_model_list() {
  std::vector<DemoModel> list;
  for (const Recipe& r : kRecipes) {
    DemoModel m;
    m.name = r.name;
    m.file_name = std::string(r.name) + ".gltf";
    m.kind = r.kind;
    m.pixels_per_unit = kDemoPixelsPerUnit;
    m.facings = r.facings;
    if (r.kind == DemoModelKind::tile) {
      // The paper's 128 x 96 (the top face is 128 x 64 px, the sides 31.5 px below it); hard edges, so
      // neighbours meet without seams.
      m.up_axis = UpAxis::z;
      m.width = 128, m.height = 96;
      m.supersample = 1;
    } else if (r.kind == DemoModelKind::character) {
      m.up_axis = kDemoCharacterUpAxis;
      m.width = kDemoCharacterSpriteWidth, m.height = kDemoCharacterSpriteHeight;
      m.supersample = 3;
      m.animations = {kDemoCharacterWalk};
      m.animation_fps = kDemoCharacterWalkFps;
    } else {
      // Smooth (translucent) silhouettes, which the runtime's forward pass blends.
      m.up_axis = UpAxis::y;
      m.supersample = 3;
      fit_sprite(r.build(), m.facings, m.width, m.height);
    }
    list.push_back(std::move(m));
  }
  return list;
}

std::string demo_model_gltf(const DemoModel& model) {
  const Recipe& r = recipe(model.name);
  if (!r.build) return demo_character_gltf();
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
  options.supersample = model.supersample;
  options.animations = model.animations;
  if (!model.animations.empty()) options.fps = model.animation_fps;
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
