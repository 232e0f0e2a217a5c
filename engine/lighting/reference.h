// CPU reference of Relume's lighting model in double precision, for one pixel of decoded layer data.
// GPU tests compare against it "within 1/255"; the model is written out in docs/LIGHTING.md.
#pragma once

#include <functional>

#include <glm/vec3.hpp>

#include "engine/lighting/lights.h"

namespace relume::lighting {

enum class Mode {
  // Exactly the paper: I = ia*md + sum_l al*md*id_l*max(0, N.L_l) per channel on the stored (sRGB)
  // albedo values as they are, no specular, no gamma, no tone map, clamped to [0,1] like GL output.
  paper,
  // Albedo is linear; Blinn-Phong specular for glossy pixels with the true dimetric view direction;
  // HDR sum, exposure, tone map, sRGB-encoded output.
  extended,
};

enum class ToneMap {
  clamp,        // saturate only
  reinhard,     // x/(1+x): never clips, flat highlights
  aces_fitted,  // Narkowicz 2015 fit of the ACES RRT+ODT: filmic toe and shoulder (the default)
};

struct Options {
  Mode mode = Mode::paper;
  double view_angle_deg = 30.0;  // the dimetric angle; sets the view direction for specular
  double exposure = 1.0;         // extended only: linear scale before the tone map
  ToneMap tone_map = ToneMap::aces_fitted;
};

// One pixel's decoded layers.
struct Surface {
  glm::dvec3 albedo{1.0};            // md: linear rgb in extended mode, the stored values in paper mode
  glm::dvec3 normal{0.0, 0.0, 1.0};  // unit, world space
  glm::dvec3 position{0.0};          // world px
  double gloss = 0.0;                // 0: no specular at all; (0,1]: shininess exp2(1 + 10*gloss)
  double metallic = 0.0;             // specular colour mix(0.04, md, metallic); diffuse scaled by 1 - metallic
};

struct Shaded {
  glm::dvec3 linear{0.0};    // HDR sum before exposure (paper mode: before the clamp)
  glm::dvec3 specular{0.0};  // the specular part of `linear` (0 in paper mode)
  glm::dvec3 display{0.0};   // final output in 8-bit units [0,255], before rounding
};

// Unit vector from the scene toward the camera: row 3 of view::dimetric_rotation.
glm::dvec3 view_direction(double view_angle_deg);

// Cone factor of a spot light for the unit direction L from the surface toward the light.
double spot_factor(const SpotLight& spot, const glm::dvec3& to_light_unit);

double shininess(double gloss);         // exp2(1 + 10*gloss)
// Per channel, result in [0, 1]: x is read as clamped to [0, shading::kToneMapInputMax] (NaN as 0).
double tone_map(ToneMap op, double x);
// The exposure the model applies: options.exposure clamped to [0, shading::kMaxExposure].
double exposure_of(const Options& options);
double srgb_encode(double linear);      // IEC 61966-2-1, input clamped to [0,1]
double srgb_decode(double encoded);

// Largest slope of linear light -> display [0,1] for these options (1 in paper mode): a contribution
// below kDefaultThreshold / display_slope(o) changes no 8-bit output. Sampled numerically.
double display_slope(const Options& options);

// How much of a shadow-casting light reaches a surface point, in [0, 1]: `target` is the light's position
// (point, spot) or the point `reach` along its direction (directional), `softness` the light's. shade()
// asks only for lights that would add something there (N.L > 0, in range).
using ShadowTest = std::function<double(const Surface& surface, const glm::dvec3& target, double softness)>;

// Without a ShadowTest, shadow-casting lights are summed unshadowed.
Shaded shade(const Surface& surface, const LightSet& lights, const Options& options, const ShadowTest& shadows = {});

}  // namespace relume::lighting
