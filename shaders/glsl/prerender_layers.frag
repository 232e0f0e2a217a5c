#version 450
#extension GL_GOOGLE_include_directive : require
#include "relume/prerender.h"

layout(set = 1, binding = kBindingLayerBaseColor) uniform sampler2D base_color_texture;
layout(set = 1, binding = kBindingLayerMetallicRoughness) uniform sampler2D metallic_roughness_texture;

layout(location = 0) in vec3 in_world_position;
layout(location = 1) in vec3 in_world_normal;
layout(location = 2) in vec4 in_color;
layout(location = 3) in vec2 in_uv0;
layout(location = 4) in vec2 in_uv1;

layout(location = kLayerOutAlbedo) out vec4 out_albedo;
layout(location = kLayerOutNormal) out vec4 out_normal;
layout(location = kLayerOutPosition) out vec4 out_position;
layout(location = kLayerOutMaterial) out vec4 out_material;

void main() {
  uint flags = push.flags.x;
  vec4 albedo = push.base_color_factor * in_color;
  if ((flags & kLayerFlagBaseColorTexture) != 0u) albedo *= texture(base_color_texture, in_uv0);
  if ((flags & kLayerFlagAlphaMask) != 0u) {
    if (albedo.a < push.metallic_roughness_cutoff.z) discard;
    albedo.a = 1.0;
  } else if ((flags & kLayerFlagAlphaBlend) == 0u) {
    albedo.a = 1.0;
  }

  float metallic = push.metallic_roughness_cutoff.x;
  float roughness = push.metallic_roughness_cutoff.y;
  if ((flags & kLayerFlagMetallicRoughnessTexture) != 0u) {
    vec4 mr = texture(metallic_roughness_texture, in_uv1);
    roughness *= mr.g;
    metallic *= mr.b;
  }

  vec3 normal = normalize(in_world_normal);
  // A double-sided surface seen from behind shows its back: its normal faces the camera.
  if ((flags & kLayerFlagDoubleSided) != 0u && !gl_FrontFacing) normal = -normal;

  out_albedo = vec4(albedo.rgb, clamp(albedo.a, 0.0, 1.0));
  out_normal = vec4(normal, 1.0);
  out_position = vec4(in_world_position, 1.0);
  out_material = vec4(1.0 - clamp(roughness, 0.0, 1.0), clamp(metallic, 0.0, 1.0), 0.0, 1.0);
}
