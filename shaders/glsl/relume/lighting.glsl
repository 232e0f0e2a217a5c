// The lighting model of docs/LIGHTING.md, term for term as engine/lighting/reference.cpp computes it
// in double precision (the tests hold the two within 1/255). Needs relume/frame.glsl.
#ifndef RELUME_LIGHTING_GLSL
#define RELUME_LIGHTING_GLSL
#include "relume/frame.glsl"
#include "relume/shading.h"

float srgb_encode(float x) { return srgb_from_linear(clamp(x, 0.0, 1.0)); }
vec3 srgb_encode(vec3 c) { return vec3(srgb_encode(c.r), srgb_encode(c.g), srgb_encode(c.b)); }
float srgb_decode(float x) { return linear_from_srgb(clamp(x, 0.0, 1.0)); }
vec3 srgb_decode(vec3 c) { return vec3(srgb_decode(c.r), srgb_decode(c.g), srgb_decode(c.b)); }

vec3 tone_map(vec3 x) {
  // NaN (comparisons false) and negatives to 0, then the tone maps' domain (relume/shading.h).
  x = mix(vec3(0.0), min(x, vec3(RELUME_TONE_MAP_INPUT_MAX)), greaterThan(x, vec3(0.0)));
  if (spec_tone_map == kToneMapReinhard)
    return vec3(tone_map_reinhard(x.r), tone_map_reinhard(x.g), tone_map_reinhard(x.b));
  if (spec_tone_map == kToneMapAcesFitted)
    return clamp(vec3(tone_map_aces_fitted(x.r), tone_map_aces_fitted(x.g), tone_map_aces_fitted(x.b)), 0.0, 1.0);
  return clamp(x, 0.0, 1.0);
}

float attenuation_paper_linear(float k, float d) { return 1.0 / (1.0 + k * d); }
float attenuation_paper_squared(float k, float d) {
  float a = 1.0 / (1.0 + k * d / 128.0);
  return a * a;
}
float attenuation_inverse_square(vec4 falloff, float d) {
  float al = 1.0 / (1.0 + falloff.x * d * d);
  float range = falloff.y;
  if (range > 0.0) {
    float r = d / range;
    float w = clamp(1.0 - r * r * r * r, 0.0, 1.0);
    al *= w * w;
  }
  return al;
}

float attenuation(vec4 position, vec4 falloff, float d) {
  // One falloff in the scene (the usual case): its formula alone, no per-light code test; llvmpipe
  // would evaluate every branch of a run-time switch.
  if (spec_falloffs == (1u << kFalloffPaperLinear)) return attenuation_paper_linear(falloff.x, d);
  if (spec_falloffs == (1u << kFalloffPaperSquared)) return attenuation_paper_squared(falloff.x, d);
  if (spec_falloffs == (1u << kFalloffInverseSquare)) return attenuation_inverse_square(falloff, d);
  uint code = uint(position.w);
  if ((spec_falloffs & (1u << kFalloffPaperLinear)) != 0u && code == kFalloffPaperLinear)
    return attenuation_paper_linear(falloff.x, d);
  if ((spec_falloffs & (1u << kFalloffPaperSquared)) != 0u && code == kFalloffPaperSquared)
    return attenuation_paper_squared(falloff.x, d);
  return attenuation_inverse_square(falloff, d);
}

struct ShadeInput {
  vec3 albedo;    // the stored sRGB codes / 255: used as they are in paper mode, decoded in extended mode
  vec3 normal;
  vec3 position;  // camera-relative world px
  float gloss;
  float metallic;
};

struct ShadeState {
  vec3 n, v, diffuse_colour, f0, sum;
  float n_spec, spec_norm;
  bool glossy;
};

void add_light(inout ShadeState s, vec3 l, vec3 radiance) {
  float nl = dot(s.n, l);
  if (nl <= 0.0) return;
  s.sum += s.diffuse_colour * radiance * nl;
  if (spec_specular == 0u || !s.glossy) return;
  vec3 h = l + s.v;
  float hl = length(h);
  if (!(hl > 1e-6)) return;
  float nh = max(0.0, dot(s.n, h / hl));
  s.sum += s.f0 * radiance * (s.spec_norm * pow(nh, s.n_spec) * nl);
}

// A point or spot light's attenuation (and cone) at p, and the unit direction l toward it; 0 when it
// adds nothing there.
float local_scale(vec3 p, vec4 position, vec4 falloff, bool is_spot, vec4 direction, vec4 cone, out vec3 l) {
  vec3 to = position.xyz - p;
  float d = length(to);
  l = vec3(0.0, 0.0, 1.0);
  if (!(d > RELUME_MIN_LIGHT_DISTANCE)) return 0.0;
  l = to / d;
  float scale = attenuation(position, falloff, d);
  if (is_spot) {
    float cos_angle = dot(-l, direction.xyz);
    float cos_outer = direction.w, cos_inner = cone.x;
    if (cone.y > 0.5) {
      scale *= cos_angle >= cos_outer ? 1.0 : 0.0;
    } else {
      float t = clamp((cos_angle - cos_outer) / (cos_inner - cos_outer), 0.0, 1.0);
      scale *= t * t * (3.0 - 2.0 * t);
    }
  }
  return scale;
}

void add_local(inout ShadeState s, vec3 p, vec4 position, vec4 radiance, vec4 falloff, bool is_spot,
               vec4 direction, vec4 cone) {
  vec3 l;
  float scale = local_scale(p, position, falloff, is_spot, direction, cone, l);
  if (scale <= 0.0) return;
  add_light(s, l, radiance.rgb * scale);
}

// ---- Shadows (docs/LIGHTING.md): the ray toward the light marched across the G-buffer, which set
// kSetShadow holds in the lighting and forward passes. engine/runtime/reference_frame.cpp marches the
// same way in double precision over its own G-buffer.
// xyz; where no texel is, kShadowFarBehind behind the camera's centre (the renderer clears it so).
layout(set = kSetShadow, binding = kBindingGBufferPosition) uniform sampler2D shadow_position;

vec2 screen_of(vec3 p) {
  return vec2(dot(frame.project_x.xyz, p) + frame.project_x.w, dot(frame.project_y.xyz, p) + frame.project_y.w);
}

// 1 when no visible surface blocks the segment start -> target, else 0. Off screen nothing is known: lit.
float shadow_ray(vec3 start, vec3 target) {
  vec2 s0 = screen_of(start), s1 = screen_of(target);
  float t0 = dot(frame.view_dir.xyz, start), t1 = dot(frame.view_dir.xyz, target);
  int steps = int(clamp(ceil(length(s1 - s0) / kShadowStepPx), 1.0, float(kShadowMaxSteps)));
  for (int k = 1; k <= steps; ++k) {
    float f = float(k) / float(steps);
    vec2 q = mix(s0, s1, f);
    if (q.x < 0.0 || q.y < 0.0 || q.x >= frame.screen.x || q.y >= frame.screen.y) return 1.0;
    float ahead = dot(frame.view_dir.xyz, texelFetch(shadow_position, ivec2(q), 0).xyz) - mix(t0, t1, f);
    if (ahead > kShadowDepthBias && ahead < frame.shadow.x) return 0.0;
  }
  return 1.0;
}

// How much of the light reaches p: one ray, or the mean of four toward points `softness` off the target.
float shadow_visibility(vec3 p, vec3 n, vec3 target, float softness) {
  vec3 start = p + n * kShadowNormalBias;
  if (!(softness > 0.0)) return shadow_ray(start, target);
  vec3 d = target - start;
  float len = length(d);
  if (!(len > 0.0)) return 1.0;
  d /= len;
  vec3 u = normalize(cross(d, abs(d.z) < 0.9 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0))) * softness;
  vec3 v = cross(d, u);
  return 0.25 * (shadow_ray(start, target + u) + shadow_ray(start, target - u) + shadow_ray(start, target + v) +
                 shadow_ray(start, target - v));
}

void add_shadowed(inout ShadeState s, vec3 p, GpuShadowLight light) {
  uint kind = uint(light.falloff.z);
  vec3 l = light.direction.xyz;
  float scale = 1.0;
  if (kind != kShadowKindDirectional)
    scale = local_scale(p, light.position, light.falloff, kind == kShadowKindSpot, light.direction, light.cone, l);
  if (scale <= 0.0 || dot(s.n, l) <= 0.0) return;  // adds nothing here: no ray to march
  vec3 target = kind == kShadowKindDirectional ? p + l * frame.shadow.y : light.position.xyz;
  float visible = shadow_visibility(p, s.n, target, light.falloff.w);
  if (visible <= 0.0) return;
  add_light(s, l, light.radiance.rgb * (scale * visible));
}

// Display value in [0,1] per channel (what an 8-bit UNORM target stores); `pixel` picks the tile list.
vec3 shade(ShadeInput surface, vec2 pixel) {
  const bool paper = spec_lighting_mode == 0u;
  ShadeState s;
  s.n = surface.normal;
  vec3 md = paper ? surface.albedo : srgb_decode(surface.albedo);
  float metallic = paper ? 0.0 : clamp(surface.metallic, 0.0, 1.0);
  s.glossy = !paper && surface.gloss > 0.0;
  s.diffuse_colour = md * (1.0 - metallic);
  s.f0 = mix(vec3(0.04), md, metallic);
  s.v = frame.view_dir.xyz;
  s.n_spec = shininess_of_gloss(clamp(surface.gloss, 0.0, 1.0));
  s.spec_norm = (s.n_spec + 8.0) / 8.0;
  s.sum = vec3(0.0);

  if (spec_light_loop == kLightLoopAllUniforms) {
    for (uint i = 0u; i < spec_directional_count; ++i)
      add_light(s, light_uniforms.directional[i].toward.xyz, light_uniforms.directional[i].radiance.rgb);
    for (uint j = 0u; j < spec_uniform_point_count; ++j) {
      GpuPointLight l = light_uniforms.point[j];
      add_local(s, surface.position, l.position, l.radiance, l.falloff, false, vec4(0.0), vec4(0.0));
    }
    for (uint j = 0u; j < spec_uniform_spot_count; ++j) {
      GpuSpotLight l = light_uniforms.spot[j];
      add_local(s, surface.position, l.position, l.radiance, l.falloff, true, l.direction, l.cone);
    }
  } else {
    for (uint i = 0u; i < spec_directional_count; ++i)
      add_light(s, directional_lights[i].toward.xyz, directional_lights[i].radiance.rgb);
  }

  // Every light in one loop when the lists would hold them all anyway (nothing to cull): no tile
  // lookup and no indirection; otherwise this pixel's tile lists.
  if (spec_light_loop == kLightLoopAllBuffers) {
    if (spec_point_lights != 0u)
      for (uint j = 0u; j < frame.counts.y; ++j) {
        GpuPointLight l = point_lights[j];
        add_local(s, surface.position, l.position, l.radiance, l.falloff, false, vec4(0.0), vec4(0.0));
      }
    if (spec_spot_lights != 0u)
      for (uint j = 0u; j < frame.counts.z; ++j) {
        GpuSpotLight l = spot_lights[j];
        add_local(s, surface.position, l.position, l.radiance, l.falloff, true, l.direction, l.cone);
      }
  } else if (spec_light_loop == kLightLoopTiles) {
    uvec2 tile = min(uvec2(pixel) / frame.tiles.x, frame.tiles.yz - 1u);
    uint t = tile.y * frame.tiles.y + tile.x;
    if (spec_point_lights != 0u) {
      uint end = point_tiles[t + 1u];
      for (uint j = point_tiles[t]; j < end; ++j) {
        GpuPointLight l = point_lights[point_tiles[j]];
        add_local(s, surface.position, l.position, l.radiance, l.falloff, false, vec4(0.0), vec4(0.0));
      }
    }
    if (spec_spot_lights != 0u) {
      uint end = spot_tiles[t + 1u];
      for (uint j = spot_tiles[t]; j < end; ++j) {
        GpuSpotLight l = spot_lights[spot_tiles[j]];
        add_local(s, surface.position, l.position, l.radiance, l.falloff, true, l.direction, l.cone);
      }
    }
  }

  for (uint i = 0u; i < spec_shadow_lights; ++i) add_shadowed(s, surface.position, light_uniforms.shadow[i]);

  vec3 linear = frame.ambient.rgb * md + s.sum;
  return paper ? clamp(linear, 0.0, 1.0) : srgb_encode(tone_map(min(frame.view_dir.w, RELUME_MAX_EXPOSURE) * linear));
}

// What to write to the colour target for a display value: an sRGB target encodes by itself.
vec3 to_target(vec3 display) { return spec_target_srgb != 0u ? srgb_decode(display) : display; }

#endif
