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
  x = max(x, vec3(0.0));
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

void add_local(inout ShadeState s, vec3 p, vec4 position, vec4 radiance, vec4 falloff, bool is_spot,
               vec4 direction, vec4 cone) {
  vec3 to = position.xyz - p;
  float d = length(to);
  if (!(d > 0.0)) return;
  vec3 l = to / d;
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
  if (scale <= 0.0) return;
  add_light(s, l, radiance.rgb * scale);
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

  vec3 linear = frame.ambient.rgb * md + s.sum;
  return paper ? clamp(linear, 0.0, 1.0) : srgb_encode(tone_map(frame.view_dir.w * linear));
}

// What to write to the colour target for a display value: an sRGB target encodes by itself.
vec3 to_target(vec3 display) { return spec_target_srgb != 0u ? srgb_decode(display) : display; }

#endif
