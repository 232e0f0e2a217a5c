#include "engine/lighting/lights.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace relume::lighting {

namespace {

// A negative k would make 1 + k d reach 0 (infinite light); treat it as "no falloff".
double falloff_k(const PointLight& light) { return std::max(0.0, double(light.k)); }

double peak(const PointLight& light) {  // the most the light adds to a channel, as the renderers read it
  const glm::dvec3 r = clamp_radiance(glm::dvec3(light.colour) * std::max(0.0, double(light.intensity)));
  return std::max({0.0, r.r, r.g, r.b});
}

}  // namespace

std::optional<glm::dvec3> unit_direction(const glm::dvec3& v) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) return std::nullopt;
  const double largest = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  if (!(largest > 0.0)) return std::nullopt;
  const glm::dvec3 scaled = v / largest;  // its largest component is +-1: the length is in [1, sqrt(3)]
  return scaled / glm::length(scaled);
}

glm::dvec3 clamp_radiance(const glm::dvec3& radiance) {
  glm::dvec3 out;
  for (int c = 0; c < 3; ++c) out[c] = std::isnan(radiance[c]) ? 0.0 : std::min(radiance[c], kMaxRadiance);
  return out;
}

double attenuation(const PointLight& light, double d) {
  double k = falloff_k(light);
  switch (light.falloff) {
    case Falloff::paper_linear: return 1.0 / (1.0 + k * d);
    case Falloff::paper_squared: {
      double a = 1.0 / (1.0 + k * d / 128.0);
      return a * a;
    }
    case Falloff::inverse_square: {
      double a = 1.0 / (1.0 + k * d * d);
      if (light.range <= 0.0f) return a;
      double range = light.range;
      if (d >= range) return 0.0;
      double x = d / range;
      double w = 1.0 - x * x * x * x;
      return a * w * w;
    }
  }
  return 0.0;
}

double peak_contribution(const PointLight& light, double distance) { return peak(light) * attenuation(light, distance); }

double influence_radius(const PointLight& light, double threshold) {
  const double inf = std::numeric_limits<double>::infinity();
  double p = peak(light);
  if (!(threshold > 0.0)) return inf;  // nothing is ever below a threshold of 0
  if (p < threshold) return 0.0;
  double q = p / threshold;  // >= 1: solve al(d) = 1/q
  double k = falloff_k(light);
  switch (light.falloff) {
    case Falloff::paper_linear: return k > 0.0 ? (q - 1.0) / k : inf;
    case Falloff::paper_squared: return k > 0.0 ? 128.0 * (std::sqrt(q) - 1.0) / k : inf;
    case Falloff::inverse_square: {
      double unwindowed = k > 0.0 ? std::sqrt((q - 1.0) / k) : inf;
      if (light.range <= 0.0f) return unwindowed;
      // The window only lowers al, so the root lies in [0, min(unwindowed, range)]; al is decreasing
      // there, and bisection to the last representable step finds it (no closed form is worth it).
      double lo = 0.0, hi = std::min(unwindowed, double(light.range));
      if (p * attenuation(light, hi) >= threshold) return hi;
      for (int i = 0; i < 200; ++i) {
        double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        (p * attenuation(light, mid) >= threshold ? lo : hi) = mid;
      }
      return lo;
    }
  }
  return inf;
}

size_t shadow_casters(const LightSet& lights) {
  size_t n = 0;
  for (const DirectionalLight& l : lights.directional) n += l.shadow.enabled;
  for (const PointLight& l : lights.point) n += l.shadow.enabled;
  for (const SpotLight& l : lights.spot) n += l.light.shadow.enabled;
  return n;
}

}  // namespace relume::lighting
