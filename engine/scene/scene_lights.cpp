#include "engine/scene/scene_lights.h"

namespace relume::scene {

namespace {

glm::vec3 colour(const glm::dvec3& c) { return glm::vec3(c); }

lighting::PointLight point_light(const glm::dvec3& position, const glm::dvec3& color, double intensity, Falloff falloff,
                                 double k, const std::optional<double>& range) {
  lighting::PointLight l;
  l.position = position;
  l.colour = colour(color);
  l.intensity = float(intensity);
  l.falloff = falloff;
  l.k = float(k);
  l.range = range ? float(*range) : 0.0f;  // absent: no window (only inverse-square has one)
  return l;
}

// A light's intensity and colour at time_s: its own, times its timeline's factors and its flicker.
void animate(const std::optional<LightTimeline>& timeline, const std::optional<LightFlicker>& flicker, double time_s,
             lighting::PointLight& light) {
  if (timeline) {
    const LightKeyValue v = timeline_at(*timeline, time_s);
    light.intensity = float(double(light.intensity) * v.intensity);
    light.colour *= glm::vec3(v.color);
  }
  if (flicker) light.intensity = float(double(light.intensity) * flicker_factor(*flicker, time_s));
}

}  // namespace

lighting::LightSet lights_at(const Scene& scene, double time_s) {
  const SceneLights& in = scene.lights;
  lighting::LightSet out;
  glm::dvec3 ambient = in.ambient;
  if (in.ambient_timeline) {
    const LightKeyValue v = timeline_at(*in.ambient_timeline, time_s);
    ambient *= v.color * v.intensity;
  }
  out.ambient.colour = colour(ambient);
  for (const SceneDirectionalLight& l : in.directional) {
    lighting::DirectionalLight d;
    d.toward = l.spin ? spin_direction(l.direction, *l.spin, time_s) : l.direction;
    d.colour = colour(l.color);
    d.intensity = float(l.intensity);
    if (l.timeline) {
      const LightKeyValue v = timeline_at(*l.timeline, time_s);
      if (v.direction) d.toward = *v.direction;
      d.intensity = float(l.intensity * v.intensity);
      d.colour = colour(l.color * v.color);
    }
    if (l.shadow) d.shadow = {true, float(l.shadow->softness)};
    out.directional.push_back(d);
  }
  for (const ScenePointLight& l : in.point) {
    out.point.push_back(point_light(l.orbit ? orbit_position(*l.orbit, time_s) : l.position, l.color, l.intensity,
                                    l.falloff, l.k, l.range));
    if (l.shadow) out.point.back().shadow = {true, float(l.shadow->softness)};
    animate(l.timeline, l.flicker, time_s, out.point.back());
  }
  for (const SceneSpotLight& l : in.spot) {
    lighting::SpotLight sp;
    sp.light = point_light(l.orbit ? orbit_position(*l.orbit, time_s) : l.position, l.color, l.intensity, l.falloff,
                           l.k, l.range);
    sp.direction = l.direction;
    sp.inner_deg = float(l.inner_deg);
    sp.outer_deg = float(l.outer_deg);
    if (l.shadow) sp.light.shadow = {true, float(l.shadow->softness)};
    animate(l.timeline, l.flicker, time_s, sp.light);
    out.spot.push_back(sp);
  }
  out.shadows = scene.lighting.shadows;
  return out;
}

lighting::Options lighting_options(const Scene& scene) {
  lighting::Options o;
  o.mode = scene.lighting.model == LightingModel::paper ? lighting::Mode::paper : lighting::Mode::extended;
  o.view_angle_deg = scene.view.angle_deg;
  o.exposure = scene.lighting.exposure;
  o.tone_map = scene.lighting.tonemap;
  return o;
}

bool specular_enabled(const Scene& scene) {
  return scene.lighting.model == LightingModel::extended && scene.lighting.specular;
}

double frame_time_s(const Scene& scene, uint32_t frame) { return double(frame) / scene.output.fps; }

}  // namespace relume::scene
