#include "engine/lighting/reference.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <glm/geometric.hpp>

#include "engine/view/dimetric.h"
#include "relume/shading.h"

namespace relume::lighting {

namespace {

glm::dvec3 dv(const glm::vec3& v) { return glm::dvec3(v); }

double saturate(double x) { return std::clamp(x, 0.0, 1.0); }

// Everything one light brings to one pixel, given the unit direction toward it and its radiance
// (id_l * al * cone); summed by the caller.
struct Sum {
  glm::dvec3 diffuse{0.0};
  glm::dvec3 specular{0.0};
};

}  // namespace

glm::dvec3 view_direction(double view_angle_deg) {
  glm::dmat3 m = view::dimetric_rotation(view_angle_deg);
  return {m[0][2], m[1][2], m[2][2]};  // row 3 (glm is column-major: m[column][row])
}

double spot_factor(const SpotLight& spot, const glm::dvec3& to_light_unit) {
  const std::optional<glm::dvec3> axis = unit_direction(spot.direction);
  if (!axis) return 0.0;
  double cos_angle = glm::dot(-to_light_unit, *axis);
  double cos_outer = std::cos(double(spot.outer_deg) * (M_PI / 180.0));
  double cos_inner = std::cos(double(spot.inner_deg) * (M_PI / 180.0));
  if (cos_inner <= cos_outer) return cos_angle >= cos_outer ? 1.0 : 0.0;
  double t = saturate((cos_angle - cos_outer) / (cos_inner - cos_outer));
  return t * t * (3.0 - 2.0 * t);  // smoothstep: no visible ring at either edge
}

double shininess(double gloss) { return shading::shininess_of_gloss(saturate(gloss)); }

double exposure_of(const Options& options) { return std::clamp(options.exposure, 0.0, shading::kMaxExposure); }

double tone_map(ToneMap op, double x) {
  x = std::isnan(x) ? 0.0 : std::clamp(x, 0.0, shading::kToneMapInputMax);
  switch (op) {
    case ToneMap::clamp: return saturate(x);
    case ToneMap::reinhard: return shading::tone_map_reinhard(x);
    case ToneMap::aces_fitted: return saturate(shading::tone_map_aces_fitted(x));
  }
  return saturate(x);
}

double srgb_encode(double x) { return shading::srgb_from_linear(saturate(x)); }

double srgb_decode(double x) { return shading::linear_from_srgb(saturate(x)); }

double display_slope(const Options& options) {
  if (options.mode == Mode::paper) return 1.0;
  // Secant slopes of srgb(tone_map(u)) on a fine geometric grid (0.01% steps) from 1e-7 to 1e3: the
  // curve is smooth, so the largest secant is within ~1e-8 of the true largest slope; 0.1% margin.
  double best = 0.0, u0 = 0.0, g0 = srgb_encode(tone_map(options.tone_map, 0.0));
  for (double u = 1e-7; u < 1e3; u *= 1.0001) {
    double g = srgb_encode(tone_map(options.tone_map, u));
    best = std::max(best, (g - g0) / (u - u0));
    u0 = u;
    g0 = g;
  }
  return best * 1.001 * exposure_of(options);
}

Shaded shade(const Surface& s, const LightSet& lights, const Options& options, const ShadowTest& shadows) {
  const bool paper = options.mode == Mode::paper;
  const glm::dvec3 n = s.normal;
  const glm::dvec3 md = s.albedo;
  const double metallic = paper ? 0.0 : saturate(s.metallic);
  const bool glossy = !paper && s.gloss > 0.0;
  const glm::dvec3 diffuse_colour = md * (1.0 - metallic);
  const glm::dvec3 f0 = glm::mix(glm::dvec3(0.04), md, metallic);
  const glm::dvec3 v = view_direction(options.view_angle_deg);
  const double n_spec = shininess(s.gloss);
  const double spec_norm = (n_spec + 8.0) / 8.0;  // keeps highlight energy ~constant as gloss grows

  Sum sum;
  // `shadow`: the light casts shadows (target, softness as ShadowTest takes them).
  struct Caster {
    glm::dvec3 target;
    double softness;
  };
  auto add = [&](const glm::dvec3& l, glm::dvec3 radiance, const std::optional<Caster>& shadow = std::nullopt) {
    double nl = glm::dot(n, l);
    if (nl <= 0.0) return;  // max(0, N.L): back-facing lights add nothing, specular included
    if (shadow && shadows) {
      const double visible = shadows(s, shadow->target, shadow->softness);
      if (visible <= 0.0) return;
      radiance *= visible;
    }
    sum.diffuse += diffuse_colour * radiance * nl;
    if (!glossy) return;
    glm::dvec3 h = l + v;
    double hl = glm::length(h);
    if (!(hl > 1e-12)) return;  // light exactly behind the camera direction: no half vector
    double nh = std::max(0.0, glm::dot(n, h / hl));
    sum.specular += f0 * radiance * (spec_norm * std::pow(nh, n_spec) * nl);
  };

  for (const DirectionalLight& d : lights.directional) {
    const std::optional<glm::dvec3> toward = unit_direction(d.toward);
    if (!toward) continue;
    const glm::dvec3 l = *toward;
    std::optional<Caster> caster;
    if (d.shadow.enabled) caster = Caster{s.position + l * lights.shadows.reach, double(d.shadow.softness)};
    add(l, clamp_radiance(dv(d.colour) * double(d.intensity)), caster);
  }
  auto local = [&](const PointLight& p, const SpotLight* spot) {
    glm::dvec3 to = p.position - s.position;
    double d = glm::length(to);
    if (!(d > shading::kMinLightDistance)) return;  // no usable direction: adds nothing (shading.h)
    glm::dvec3 l = to / d;
    double scale = attenuation(p, d);
    if (spot) scale *= spot_factor(*spot, l);
    if (scale <= 0.0 || !(p.intensity > 0.0f)) return;
    std::optional<Caster> caster;
    if (p.shadow.enabled) caster = Caster{p.position, double(p.shadow.softness)};
    add(l, clamp_radiance(dv(p.colour) * double(p.intensity)) * scale, caster);
  };
  for (const PointLight& p : lights.point) local(p, nullptr);
  for (const SpotLight& sp : lights.spot) local(sp.light, &sp);

  Shaded out;
  out.specular = sum.specular;
  out.linear = clamp_radiance(dv(lights.ambient.colour)) * md + sum.diffuse + sum.specular;
  for (int c = 0; c < 3; ++c) {
    double x = out.linear[c];
    double display = paper ? saturate(x) : srgb_encode(tone_map(options.tone_map, exposure_of(options) * x));
    out.display[c] = 255.0 * display;
  }
  return out;
}

}  // namespace relume::lighting
