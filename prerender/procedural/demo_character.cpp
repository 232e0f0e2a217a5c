#include "prerender/procedural/demo_character.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "prerender/procedural/gltf_writer.h"

namespace relume::prerender {

namespace {

using gltf::json;

constexpr double kPi = 3.14159265358979323846;
double radians(double degrees) { return degrees * kPi / 180.0; }

// ---- Skeleton, in the file's axes (Y up, facing +X, left toward -Z) --------------------------------

enum Joint : uint16_t {
  kHips,
  kSpine,
  kChest,
  kNeck,
  kHead,
  kUpperArmL,
  kForearmL,
  kUpperArmR,
  kForearmR,
  kThighL,
  kShinL,
  kFootL,
  kThighR,
  kShinR,
  kFootR,
  kJointCount
};

struct JointSpec {
  const char* name;
  int parent;        // an earlier entry, or -1 for the root
  glm::vec3 offset;  // bind-pose translation from the parent
};

constexpr float kShoulderZ = 0.215f;  // arms hang clear of the torso's sides
constexpr float kHipZ = 0.09f;

// Parents come before their children, so one pass computes world positions.
const std::array<JointSpec, kJointCount> kSkeleton = {{
    {"hips", -1, {0.0f, 0.76f, 0.0f}},
    {"spine", kHips, {0.0f, 0.08f, 0.0f}},
    {"chest", kSpine, {0.0f, 0.18f, 0.0f}},
    {"neck", kChest, {0.0f, 0.18f, 0.0f}},
    {"head", kNeck, {0.0f, 0.08f, 0.0f}},
    {"upper_arm.L", kChest, {0.0f, 0.13f, -kShoulderZ}},
    {"forearm.L", kUpperArmL, {0.0f, -0.25f, 0.0f}},
    {"upper_arm.R", kChest, {0.0f, 0.13f, kShoulderZ}},
    {"forearm.R", kUpperArmR, {0.0f, -0.25f, 0.0f}},
    {"thigh.L", kHips, {0.0f, -0.06f, -kHipZ}},
    {"shin.L", kThighL, {0.0f, -0.31f, 0.0f}},
    {"foot.L", kShinL, {0.0f, -0.31f, 0.0f}},
    {"thigh.R", kHips, {0.0f, -0.06f, kHipZ}},
    {"shin.R", kThighR, {0.0f, -0.31f, 0.0f}},
    {"foot.R", kShinR, {0.0f, -0.31f, 0.0f}},
}};

// Bind-pose world positions, summed in float as the loader composes the translations, so that the
// inverse bind matrices (translations by the negated positions) are exact inverses.
std::array<glm::vec3, kJointCount> bind_positions() {
  std::array<glm::vec3, kJointCount> world{};
  for (size_t j = 0; j < kJointCount; ++j) {
    const JointSpec& s = kSkeleton[j];
    world[j] = s.parent < 0 ? s.offset : world[size_t(s.parent)] + s.offset;
  }
  return world;
}

// ---- Skinned geometry --------------------------------------------------------------------------------

// At most two bones per vertex: (1 - t) of `a` plus t of `b`.
struct Influence {
  uint16_t a = kHips, b = kHips;
  float t = 0.0f;
};

Influence bone(uint16_t j) { return {j, j, 0.0f}; }

// From `upper` at y >= top to `lower` at y <= bottom, smoothly between, so a joint bends without a crease.
Influence across(uint16_t upper, uint16_t lower, float y, float top, float bottom) {
  float u = std::clamp((top - y) / (top - bottom), 0.0f, 1.0f);
  float t = u * u * (3.0f - 2.0f * u);
  if (t <= 0.0f) return bone(upper);
  if (t >= 1.0f) return bone(lower);
  return {upper, lower, t};
}

// The torso: hips below the belt, spine at the waist, chest above; the blends spread the chest's twist.
Influence torso_influence(float y) {
  return y < 0.87f ? across(kSpine, kHips, y, 0.86f, 0.78f) : across(kChest, kSpine, y, 1.0f, 0.88f);
}

struct Vertex {
  glm::vec3 position;
  Influence influence;
  glm::vec3 normal{0.0f};
};

struct Part {
  const char* material;
  std::array<double, 4> base_color;  // linear
  double roughness;
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;
};

// A surface from rows of vertices, bottom to top; every row goes round counter-clockwise seen from
// above (file +Y), so the quads between rows face outward. A row of one vertex is a pole; the others
// all have the same count and close on themselves. Normals: the rows' own area-weighted face normals,
// smooth across the whole surface and independent of its neighbours.
void add_surface(Part& part, const std::vector<std::vector<Vertex>>& rows) {
  auto base = uint32_t(part.vertices.size());
  std::vector<uint32_t> start;
  for (const std::vector<Vertex>& row : rows) {
    start.push_back(uint32_t(part.vertices.size()));
    part.vertices.insert(part.vertices.end(), row.begin(), row.end());
  }
  auto first_index = part.indices.size();
  for (size_t r = 0; r + 1 < rows.size(); ++r) {
    auto n0 = uint32_t(rows[r].size()), n1 = uint32_t(rows[r + 1].size());
    auto segments = std::max(n0, n1);
    for (uint32_t s = 0; s < segments; ++s) {
      uint32_t a = start[r] + (n0 == 1 ? 0 : s), b = start[r] + (n0 == 1 ? 0 : (s + 1) % n0);
      uint32_t c = start[r + 1] + (n1 == 1 ? 0 : (s + 1) % n1), d = start[r + 1] + (n1 == 1 ? 0 : s);
      if (n1 != 1) part.indices.insert(part.indices.end(), {a, c, d});  // not above a top pole
      if (n0 != 1) part.indices.insert(part.indices.end(), {a, b, c});  // not on a bottom pole
    }
  }
  for (size_t i = first_index; i < part.indices.size(); i += 3) {
    Vertex &a = part.vertices[part.indices[i]], &b = part.vertices[part.indices[i + 1]],
           &c = part.vertices[part.indices[i + 2]];
    glm::vec3 n = glm::cross(b.position - a.position, c.position - a.position);
    a.normal += n;
    b.normal += n;
    c.normal += n;
  }
  for (size_t v = base; v < part.vertices.size(); ++v)
    part.vertices[v].normal = glm::normalize(part.vertices[v].normal);
}

// A point at angle `a` round an ellipse in a horizontal plane, counter-clockwise seen from above.
glm::vec3 around(glm::vec3 centre, float rx, float rz, float a) {
  return centre + glm::vec3(rx * std::cos(a), 0.0f, -rz * std::sin(a));
}

float segment_angle(uint32_t s, uint32_t segments) { return 2.0f * float(kPi) * float(s) / float(segments); }

// A horizontal cross-section of a lathe: an ellipse round (cx, y, cz); zero radii make a pole.
struct Ring {
  float y, rx, rz, cx = 0.0f;
};

// A tube of rings (bottom to top) round the vertical line through (0, *, cz); each vertex's bones
// follow from its height.
void add_lathe(Part& part, float cz, const std::vector<Ring>& rings, uint32_t segments,
               const std::function<Influence(float)>& influence) {
  std::vector<std::vector<Vertex>> rows;
  for (const Ring& ring : rings) {
    glm::vec3 centre(ring.cx, ring.y, cz);
    std::vector<Vertex> row;
    if (ring.rx == 0.0f && ring.rz == 0.0f) {
      row.push_back({centre, influence(ring.y)});
    } else {
      for (uint32_t s = 0; s < segments; ++s)
        row.push_back({around(centre, ring.rx, ring.rz, segment_angle(s, segments)), influence(ring.y)});
    }
    rows.push_back(std::move(row));
  }
  add_surface(part, rows);
}

void add_ellipsoid(Part& part, glm::vec3 centre, glm::vec3 radii, uint32_t rings, uint32_t segments,
                   Influence influence) {
  std::vector<std::vector<Vertex>> rows;
  rows.push_back({{centre - glm::vec3(0.0f, radii.y, 0.0f), influence}});
  for (uint32_t r = 1; r < rings; ++r) {
    float latitude = float(kPi) * (float(r) / float(rings) - 0.5f);
    glm::vec3 c = centre + glm::vec3(0.0f, radii.y * std::sin(latitude), 0.0f);
    std::vector<Vertex> row;
    for (uint32_t s = 0; s < segments; ++s)
      row.push_back({around(c, radii.x * std::cos(latitude), radii.z * std::cos(latitude), segment_angle(s, segments)),
                     influence});
    rows.push_back(std::move(row));
  }
  rows.push_back({{centre + glm::vec3(0.0f, radii.y, 0.0f), influence}});
  add_surface(part, rows);
}

// ---- The figure ----------------------------------------------------------------------------------

constexpr glm::vec3 kHeadCentre(0.012f, 1.325f, 0.0f);
constexpr glm::vec3 kHeadRadii(0.100f, 0.112f, 0.094f);
constexpr float kHairThickness = 0.013f;  // kHeadCentre.y + kHeadRadii.y + this = kDemoCharacterHeight

// The torso's cross-sections, hem to shoulders; the belt is sized from them.
const std::vector<Ring> kTorso = {
    {0.636f, 0.0f, 0.0f},    {0.640f, 0.095f, 0.140f}, {0.648f, 0.112f, 0.160f}, {0.68f, 0.108f, 0.155f},
    {0.74f, 0.100f, 0.146f}, {0.80f, 0.096f, 0.140f},  {0.86f, 0.097f, 0.142f},  {0.94f, 0.106f, 0.156f},
    {1.02f, 0.113f, 0.168f}, {1.10f, 0.112f, 0.174f},  {1.16f, 0.098f, 0.160f},  {1.20f, 0.070f, 0.110f},
    {1.225f, 0.0f, 0.0f},
};

Ring torso_at(float y, float grow) {
  for (size_t i = 1; i + 1 < kTorso.size(); ++i) {
    const Ring &lo = kTorso[i], &hi = kTorso[i + 1];
    if (y > hi.y) continue;
    float u = (y - lo.y) / (hi.y - lo.y);
    return {y, lo.rx + (hi.rx - lo.rx) * u + grow, lo.rz + (hi.rz - lo.rz) * u + grow};
  }
  return kTorso.back();
}

struct Figure {
  std::vector<Part> parts;
  size_t boots = 0;  // index of the boots' part: what touches the ground
};

Figure build_figure() {
  Figure f;
  // Linear base colours; rough cloth and skin, slightly glossier leather.
  f.parts = {
      {"skin", {0.80, 0.50, 0.36, 1.0}, 0.7, {}, {}},     {"hair", {0.13, 0.06, 0.02, 1.0}, 0.8, {}, {}},
      {"tunic", {0.03, 0.09, 0.33, 1.0}, 0.85, {}, {}},   {"belt", {0.20, 0.09, 0.03, 1.0}, 0.6, {}, {}},
      {"trousers", {0.22, 0.17, 0.10, 1.0}, 0.9, {}, {}}, {"boots", {0.05, 0.03, 0.02, 1.0}, 0.7, {}, {}},
  };
  Part &skin = f.parts[0], &hair = f.parts[1], &tunic = f.parts[2], &belt = f.parts[3], &trousers = f.parts[4],
       &boots = f.parts[5];
  f.boots = 5;

  // Head, nose (it shows which way the figure faces in profile) and neck.
  add_ellipsoid(skin, kHeadCentre, kHeadRadii, 9, 14, bone(kHead));
  add_ellipsoid(skin, {0.106f, 1.305f, 0.0f}, {0.022f, 0.020f, 0.016f}, 4, 6, bone(kHead));
  add_lathe(skin, 0.0f,
            {{1.15f, 0.0f, 0.0f, -0.005f},
             {1.16f, 0.042f, 0.042f, -0.005f},
             {1.20f, 0.042f, 0.042f, -0.005f},
             {1.24f, 0.041f, 0.041f, -0.005f},
             {1.29f, 0.040f, 0.040f, -0.005f},
             {1.30f, 0.0f, 0.0f, -0.005f}},
            8, [](float y) { return across(kNeck, kChest, y, 1.22f, 1.17f); });

  // Hair: a shell over the head from the crown down to a line that is low at the back (the nape)
  // and high at the front (the forehead), so the back of the head reads differently from the face.
  {
    constexpr uint32_t kRows = 6, kSegments = 14;
    const glm::vec3 radii = kHeadRadii + glm::vec3(kHairThickness);
    std::vector<std::vector<Vertex>> rows;
    for (uint32_t r = kRows; r >= 1; --r) {
      std::vector<Vertex> row;
      for (uint32_t s = 0; s < kSegments; ++s) {
        float a = segment_angle(s, kSegments);
        float edge = float(radians(97.5 - 27.5 * std::cos(double(a))));  // polar angle: 70 front, 125 back
        float polar = edge * float(r) / float(kRows);
        glm::vec3 p = kHeadCentre + glm::vec3(radii.x * std::sin(polar) * std::cos(a), radii.y * std::cos(polar),
                                              -radii.z * std::sin(polar) * std::sin(a));
        row.push_back({p, bone(kHead)});
      }
      rows.push_back(std::move(row));
    }
    rows.push_back({{kHeadCentre + glm::vec3(0.0f, radii.y, 0.0f), bone(kHead)}});
    add_surface(hair, rows);
  }

  add_lathe(tunic, 0.0f, kTorso, 16, torso_influence);
  // The belt: a band just outside the waist whose edges meet the tunic, so no gap shows.
  add_lathe(belt, 0.0f,
            {torso_at(0.765f, -0.002f), torso_at(0.772f, 0.012f), torso_at(0.828f, 0.012f), torso_at(0.835f, -0.002f)},
            16, torso_influence);

  for (float side : {-1.0f, 1.0f}) {  // left (-Z), right (+Z)
    bool left = side < 0.0f;
    uint16_t upper_arm = left ? kUpperArmL : kUpperArmR, forearm = left ? kForearmL : kForearmR;
    uint16_t thigh = left ? kThighL : kThighR, shin = left ? kShinL : kShinR, foot = left ? kFootL : kFootR;

    // Sleeve from a rounded shoulder to a cuff at the wrist; rings close together at the elbow.
    add_lathe(tunic, side * kShoulderZ,
              {{0.668f, 0.0f, 0.0f},
               {0.672f, 0.030f, 0.030f},
               {0.685f, 0.046f, 0.046f},
               {0.74f, 0.043f, 0.043f},
               {0.82f, 0.044f, 0.044f},
               {0.87f, 0.045f, 0.045f},
               {0.90f, 0.045f, 0.045f},
               {0.93f, 0.046f, 0.046f},
               {0.97f, 0.048f, 0.048f},
               {1.05f, 0.051f, 0.051f},
               {1.13f, 0.054f, 0.054f},
               {1.165f, 0.048f, 0.048f},
               {1.185f, 0.032f, 0.032f},
               {1.195f, 0.0f, 0.0f}},
              10, [=](float y) { return across(upper_arm, forearm, y, 0.95f, 0.85f); });
    add_ellipsoid(skin, {0.008f, 0.625f, side * kShoulderZ}, {0.038f, 0.058f, 0.032f}, 6, 8, bone(forearm));

    // Trouser leg from inside the tunic to inside the boot; rings close together at the knee.
    add_lathe(trousers, side * kHipZ,
              {{0.13f, 0.0f, 0.0f},
               {0.135f, 0.040f, 0.040f},
               {0.16f, 0.045f, 0.045f},
               {0.22f, 0.050f, 0.050f},
               {0.30f, 0.056f, 0.056f},
               {0.35f, 0.054f, 0.054f},
               {0.37f, 0.055f, 0.055f},
               {0.39f, 0.056f, 0.056f},
               {0.41f, 0.056f, 0.056f},
               {0.43f, 0.057f, 0.057f},
               {0.47f, 0.060f, 0.060f},
               {0.54f, 0.066f, 0.066f},
               {0.62f, 0.072f, 0.072f},
               {0.70f, 0.075f, 0.075f},
               {0.73f, 0.060f, 0.060f},
               {0.745f, 0.0f, 0.0f}},
              10, [=](float y) { return across(thigh, shin, y, 0.45f, 0.33f); });

    // Boot: a shaft round the shin that widens into a foot reaching forward, on a flat sole at y = 0.
    add_lathe(boots, side * kHipZ,
              {{0.0f, 0.0f, 0.0f, 0.035f},
               {0.0f, 0.084f, 0.045f, 0.035f},  // a bevel round the sole keeps its edge's normals smooth
               {0.007f, 0.091f, 0.052f, 0.035f},
               {0.02f, 0.094f, 0.054f, 0.035f},
               {0.04f, 0.091f, 0.054f, 0.033f},
               {0.06f, 0.082f, 0.053f, 0.026f},
               {0.09f, 0.060f, 0.051f, 0.008f},
               {0.13f, 0.054f, 0.050f},
               {0.18f, 0.052f, 0.050f},
               {0.185f, 0.0f, 0.0f}},
              12, [=](float y) { return across(shin, foot, y, 0.12f, 0.07f); });
  }
  return f;
}

// ---- The walk ------------------------------------------------------------------------------------

constexpr uint32_t kKeys = 16;  // per period; the file repeats the first at the end

// One leg's cycle, from heel strike (index 0): stance to index 10, swing back to the strike. Angles in
// degrees about the side axis, positive forward: the thigh's from vertical, the knee's bend, and the
// foot's pitch in the world (positive toe up: it lands on the heel and pushes off from the toe).
constexpr std::array<double, kKeys> kThighDeg = {27, 25, 21, 14, 7, 1, -5, -10, -13, -12, -5, 6, 16, 23, 27, 28};
constexpr std::array<double, kKeys> kKneeDeg = {2, 10, 14, 12, 8, 5, 4, 8, 22, 32, 42, 48, 46, 34, 18, 7};
constexpr std::array<double, kKeys> kFootDeg = {12, 2, 0, 0, 0, 0, 0, -3, -8, -28, -45, -35, -15, 0, 5, 10};
// The right heel strikes at key 4 (0.25 s), the left at key 12 (0.75 s).
constexpr uint32_t kRightStrike = 4, kLeftStrike = 12;

constexpr double kArmSwingDeg = 20.0;  // each upper arm, opposite its own side's leg
constexpr double kTwistDeg = 6.0;      // the chest's turn toward the forward arm

struct Pose {
  std::array<glm::dquat, kJointCount> rotation;
  glm::dvec3 hips;
};

glm::dquat about(double degrees, glm::dvec3 axis) { return glm::angleAxis(radians(degrees), axis); }

// The walk at key k, with the hips at their bind height (walk_pose() lowers them onto the ground).
Pose raw_walk_pose(uint32_t k) {
  const glm::dvec3 side(0.0, 0.0, 1.0), up(0.0, 1.0, 0.0);  // +angle about +Z swings a hanging limb toward +X
  Pose p;
  p.rotation.fill(glm::dquat(1.0, 0.0, 0.0, 0.0));
  p.hips = glm::dvec3(kSkeleton[kHips].offset);
  for (bool left : {true, false}) {
    uint32_t i = (k + kKeys - (left ? kLeftStrike : kRightStrike)) % kKeys;  // the leg's own phase
    double thigh = kThighDeg[i], shin = thigh - kKneeDeg[i];
    p.rotation[left ? kThighL : kThighR] = about(thigh, side);
    p.rotation[left ? kShinL : kShinR] = about(-kKneeDeg[i], side);
    p.rotation[left ? kFootL : kFootR] = about(kFootDeg[i] - shin, side);

    // The arm is furthest forward when the other leg strikes; the elbow bends more going forward.
    uint32_t other_strike = left ? kRightStrike : kLeftStrike;
    double swing = std::cos(2.0 * kPi * (double(k) - double(other_strike)) / double(kKeys));
    p.rotation[left ? kUpperArmL : kUpperArmR] = about(kArmSwingDeg * swing, side);
    p.rotation[left ? kForearmL : kForearmR] = about(14.0 + 10.0 * (1.0 + swing) / 2.0, side);
  }
  // Left shoulder forward with the left arm (a turn about +Y by a negative angle); the neck turns
  // most of it back so the head keeps looking ahead.
  double left_arm = std::cos(2.0 * kPi * (double(k) - double(kRightStrike)) / double(kKeys));
  p.rotation[kChest] = about(-kTwistDeg * left_arm, up);
  p.rotation[kNeck] = about(0.7 * kTwistDeg * left_arm, up);
  return p;
}

std::array<glm::dmat4, kJointCount> joint_matrices(const Pose& pose, const std::array<glm::vec3, kJointCount>& bind) {
  std::array<glm::dmat4, kJointCount> world{}, skin{};
  for (size_t j = 0; j < kJointCount; ++j) {
    glm::dvec3 t = j == kHips ? pose.hips : glm::dvec3(kSkeleton[j].offset);
    glm::dmat4 local = glm::translate(glm::dmat4(1.0), t) * glm::mat4_cast(pose.rotation[j]);
    world[j] = kSkeleton[j].parent < 0 ? local : world[size_t(kSkeleton[j].parent)] * local;
    skin[j] = world[j] * glm::translate(glm::dmat4(1.0), -glm::dvec3(bind[j]));
  }
  return skin;
}

// The hips' height at each key puts the lowest point of the boots on y = 0: that is the bob, highest
// at mid-stride when the standing leg is straight under the body.
Pose walk_pose(uint32_t k, const Figure& figure, const std::array<glm::vec3, kJointCount>& bind) {
  Pose p = raw_walk_pose(k);
  std::array<glm::dmat4, kJointCount> skin = joint_matrices(p, bind);
  double lowest = 1e30;
  for (const Vertex& v : figure.parts[figure.boots].vertices) {
    const Influence& in = v.influence;
    glm::dmat4 m = (1.0 - double(in.t)) * skin[in.a] + double(in.t) * skin[in.b];
    lowest = std::min(lowest, (m * glm::dvec4(glm::dvec3(v.position), 1.0)).y);
  }
  p.hips.y -= lowest;  // the hips carry everything, so this moves the whole figure
  return p;
}

// ---- glTF writing --------------------------------------------------------------------------------

json vec_json(glm::vec3 v) { return {double(v.x), double(v.y), double(v.z)}; }

}  // namespace

std::string demo_character_gltf() {
  const Figure figure = build_figure();
  const std::array<glm::vec3, kJointCount> bind = bind_positions();
  gltf::Buffer buffer;

  json primitives = json::array(), materials = json::array();
  for (const Part& part : figure.parts) {
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::u16vec4> joints;
    std::vector<glm::vec4> weights;
    for (const Vertex& v : part.vertices) {
      positions.push_back(v.position);
      normals.push_back(v.normal);
      const Influence& in = v.influence;
      if (in.t == 0.0f) {
        joints.emplace_back(in.a, 0, 0, 0);
        weights.emplace_back(1.0f, 0.0f, 0.0f, 0.0f);
      } else {
        joints.emplace_back(in.a, in.b, 0, 0);
        weights.emplace_back(1.0f - in.t, in.t, 0.0f, 0.0f);
      }
    }
    json attributes = {{"POSITION", buffer.add_vec3s(positions, true)},
                       {"NORMAL", buffer.add_vec3s(normals, false)},
                       {"JOINTS_0", buffer.add_joints(joints)},
                       {"WEIGHTS_0", buffer.add_vec4s(weights)}};
    primitives.push_back({{"attributes", attributes},
                          {"indices", buffer.add_indices(part.indices, part.vertices.size())},
                          {"material", materials.size()},
                          {"mode", 4}});  // TRIANGLES
    materials.push_back(
        {{"name", part.material},
         {"pbrMetallicRoughness",
          {{"baseColorFactor", part.base_color}, {"metallicFactor", 0.0}, {"roughnessFactor", part.roughness}}}});
  }

  // Node 0 holds the skinned mesh (its own transform would be ignored, so it has none); joint j is
  // node j + 1.
  json nodes = json::array();
  nodes.push_back({{"name", "character"}, {"mesh", 0}, {"skin", 0}});
  json joint_nodes = json::array();
  std::vector<glm::mat4> inverse_bind;
  for (size_t j = 0; j < kJointCount; ++j) {
    json node = {{"name", kSkeleton[j].name}, {"translation", vec_json(kSkeleton[j].offset)}};
    json children = json::array();
    for (size_t c = 0; c < kJointCount; ++c)
      if (kSkeleton[c].parent == int(j)) children.push_back(c + 1);
    if (!children.empty()) node["children"] = children;
    nodes.push_back(std::move(node));
    joint_nodes.push_back(j + 1);
    inverse_bind.push_back(glm::translate(glm::mat4(1.0f), -bind[j]));
  }

  // The walk: one shared input of kKeys + 1 times; key kKeys repeats key 0 exactly.
  std::vector<float> times;
  std::vector<Pose> poses;
  for (uint32_t k = 0; k <= kKeys; ++k) {
    times.push_back(float(kDemoCharacterWalkPeriodS * double(k) / double(kKeys)));
    poses.push_back(walk_pose(k % kKeys, figure, bind));
  }
  size_t input = buffer.add_scalars(times, true);
  json samplers = json::array(), channels = json::array();
  auto channel = [&](size_t accessor, size_t node, const char* path) {
    channels.push_back({{"sampler", samplers.size()}, {"target", {{"node", node}, {"path", path}}}});
    samplers.push_back({{"input", input}, {"interpolation", "LINEAR"}, {"output", accessor}});
  };
  std::vector<glm::vec3> hips;
  for (const Pose& p : poses) hips.emplace_back(p.hips);
  channel(buffer.add_vec3s(hips, false, std::nullopt), kHips + 1, "translation");
  for (uint16_t j : {kChest, kNeck, kUpperArmL, kForearmL, kUpperArmR, kForearmR, kThighL, kShinL, kFootL, kThighR,
                     kShinR, kFootR}) {
    std::vector<glm::vec4> rotations;  // glTF order x, y, z, w
    for (const Pose& p : poses) {
      glm::dquat q = glm::normalize(p.rotation[j]);
      rotations.emplace_back(float(q.x), float(q.y), float(q.z), float(q.w));
    }
    channel(buffer.add_vec4s(rotations, std::nullopt), j + 1u, "rotation");
  }

  json file = {
      {"asset", {{"version", "2.0"}, {"generator", "relume demo_character"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0, kHips + 1}}}}},
      {"nodes", nodes},
      {"meshes", {{{"name", "character"}, {"primitives", primitives}}}},
      {"materials", materials},
      {"skins",
       {{{"name", "skeleton"},
         {"joints", joint_nodes},
         {"inverseBindMatrices", buffer.add_mat4s(inverse_bind)},
         {"skeleton", kHips + 1}}}},
      {"animations", {{{"name", kDemoCharacterWalk}, {"samplers", samplers}, {"channels", channels}}}},
      {"buffers", {buffer.buffer()}},
      {"bufferViews", buffer.views()},
      {"accessors", buffer.accessors()},
  };
  return gltf::to_text(file);
}

}  // namespace relume::prerender
