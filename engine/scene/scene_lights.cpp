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

}  // namespace

lighting::LightSet lights_at(const Scene& scene, double time_s) {
  const SceneLights& in = scene.lights;
  lighting::LightSet out;
  out.ambient.colour = colour(in.ambient);
  for (const SceneDirectionalLight& l : in.directional) {
    lighting::DirectionalLight d;
    d.toward = l.spin ? spin_direction(l.direction, *l.spin, time_s) : l.direction;
    d.colour = colour(l.color);
    d.intensity = float(l.intensity);
    if (l.shadow) d.shadow = {true, float(l.shadow->softness)};
    out.directional.push_back(d);
  }
  for (const ScenePointLight& l : in.point) {
    out.point.push_back(point_light(l.orbit ? orbit_position(*l.orbit, time_s) : l.position, l.color, l.intensity,
                                    l.falloff, l.k, l.range));
    if (l.shadow) out.point.back().shadow = {true, float(l.shadow->softness)};
  }
  for (const SceneSpotLight& l : in.spot) {
    lighting::SpotLight sp;
    sp.light = point_light(l.orbit ? orbit_position(*l.orbit, time_s) : l.position, l.color, l.intensity, l.falloff,
                           l.k, l.range);
    sp.direction = l.direction;
    sp.inner_deg = float(l.inner_deg);
    sp.outer_deg = float(l.outer_deg);
    if (l.shadow) sp.light.shadow = {true, float(l.shadow->softness)};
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
