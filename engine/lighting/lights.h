// The lights a scene holds, as plain data. The model they feed is docs/LIGHTING.md; the CPU reference
// (reference.h) and the tile binning (light_binning.h) read them, the GPU path will upload them.
// World space (docs/CONVENTIONS.md): X, Y on the ground, Z up, one unit = one screen pixel at zoom 1.
// Positions are double so scenes far from the origin can be made camera-relative without losing
// precision; colours are per-channel floats in linear units (what the GPU receives).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

namespace relume::lighting {

// How a point (or spot) light's attenuation al falls with distance d (world px).
enum class Falloff {
  paper_linear,   // al = 1/(1 + k d): the paper's text.
  paper_squared,  // al = (1/(1 + k d/128))^2: the paper's published code.
  // al = 1/(1 + k d^2) * saturate(1 - (d/range)^4)^2: physical 1/d^2 tail, al(0) = 1 like the
  // paper's forms, and Karis' (UE4) window so it reaches exactly 0 at `range` with zero slope.
  // Up to a constant factor this is UE4's 1/(d^2 + eps) with eps = 1/k. range <= 0: no window.
  inverse_square,
};

// The paper's ambient term ia (multiplies the albedo, no separate ambient material colour).
struct AmbientLight {
  glm::vec3 colour{0.0f};
};

// Shadows cast by sprites onto sprites (docs/LIGHTING.md, "Shadows"): each lit pixel's ray toward the
// light is marched across the frame's visible texels (their reconstructed 3D positions); a visible
// surface in front of the ray by less than the scene's shadow thickness blocks it.
struct Shadow {
  bool enabled = false;
  bool operator==(const Shadow&) const = default;
  // World px: the light's radius (point, spot) or its spread at the ray's reach (directional). 0: one ray,
  // hard edges; > 0: four rays to points that far off the light, averaged (a four-step penumbra).
  float softness = 0.0f;
};

// Infinitely distant light; al = 1 everywhere.
struct DirectionalLight {
  glm::dvec3 toward{0.0, 0.0, 1.0};  // direction TOWARD the light (need not be unit; normalised on use)
  glm::vec3 colour{1.0f};
  float intensity = 1.0f;  // id = colour * intensity
  Shadow shadow;
};

struct PointLight {
  glm::dvec3 position{0.0};  // world px
  glm::vec3 colour{1.0f};
  float intensity = 1.0f;
  Falloff falloff = Falloff::paper_linear;
  float k = 0.01f;     // the paper's `attenuation` parameter (per px; per px^2 for inverse_square)
  float range = 0.0f;  // inverse_square only: window radius in world px (<= 0: no window)
  Shadow shadow;       // for a spot light, SpotLight::light.shadow
};

// A point light restricted to a cone: full inside inner_deg, smoothstep to 0 at outer_deg (half
// angles from the axis). inner >= outer gives a hard edge at outer_deg.
struct SpotLight {
  PointLight light;
  glm::dvec3 direction{0.0, 0.0, -1.0};  // the cone's axis, FROM the light into the scene
  float inner_deg = 20.0f;
  float outer_deg = 30.0f;
};

// What a 2D sprite cannot know, stated once per scene: how far behind its visible surface an occluder
// extends (its hidden back side), and how far a directional light's shadow ray runs.
struct ShadowSettings {
  double thickness = 40.0;  // world px
  double reach = 320.0;     // world px
  bool operator==(const ShadowSettings&) const = default;
};

struct LightSet {
  AmbientLight ambient;
  std::vector<DirectionalLight> directional;
  std::vector<PointLight> point;
  std::vector<SpotLight> spot;
  ShadowSettings shadows;
};

// At most this many shadow-casting lights in one frame (each costs a ray march per lit pixel).
inline constexpr size_t kMaxShadowedLights = 8;
// How many of `lights` cast shadows, of every kind.
size_t shadow_casters(const LightSet& lights);

// The unit vector along `v`, with scaling, so every finite non-zero `v` has one: components near 1e308
// overflow a plain length and subnormal ones underflow it (either made a valid light vanish). nullopt
// for a zero or non-finite `v`. Every reader of a light's direction goes through it.
std::optional<glm::dvec3> unit_direction(const glm::dvec3& v);

// What a light contributes at most, per channel: colour x intensity, and the ambient term, are read
// through clamp_radiance. 1e24 is far past anything that can be told from white, yet 2^20 such lights
// summed through the sharpest specular peak stay finite in float: a light of intensity 3e38, or an
// ambient of 1e39 (inf as a float), used to sum to inf and, times a black albedo, to NaN (written as 0:
// black where it should be brightest). The reference and every renderer use it, so they agree.
inline constexpr double kMaxRadiance = 1e24;
glm::dvec3 clamp_radiance(const glm::dvec3& radiance);  // each channel min(x, kMaxRadiance); NaN -> 0

// Attenuation al(d) of a point/spot light (double; the reference and the binning share it).
double attenuation(const PointLight& light, double distance);

// The most the light adds to any channel at `distance` (albedo <= 1, N.L <= 1): its peak, intensity *
// max(colour) read through clamp_radiance, times al(distance).
double peak_contribution(const PointLight& light, double distance);

// Largest distance at which the light's peak contribution, intensity * max(colour) * al(d) (the most it
// adds to any channel: albedo <= 1, N.L <= 1), is still >= threshold. 0 if it never reaches it,
// +infinity if it never drops below it (k <= 0 without a window). Analytic for the paper's forms;
// for the windowed inverse square the analytic unwindowed root bounds it and bisection finds the root.
double influence_radius(const PointLight& light, double threshold);

// Half of one 8-bit step: a contribution below it cannot change a rounded 8-bit output on its own
// (docs/MEASURED.md).
inline constexpr double kDefaultThreshold = 1.0 / 510.0;

}  // namespace relume::lighting
