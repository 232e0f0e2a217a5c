#version 450
#extension GL_GOOGLE_include_directive : require
#include "relume/lighting.glsl"

layout(set = kSetGBuffer, binding = kBindingGBufferAlbedo) uniform sampler2D gbuffer_albedo;
layout(set = kSetGBuffer, binding = kBindingGBufferNormal) uniform sampler2D gbuffer_normal;
layout(set = kSetGBuffer, binding = kBindingGBufferPosition) uniform sampler2D gbuffer_position;

layout(location = 0) out vec4 out_color;

// Every covered screen pixel shaded once, whatever the overdraw of the sprites above it (full screen:
// every pixel, the background written here).
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 albedo = texelFetch(gbuffer_albedo, p, 0);
  if (albedo.a < 0.5) {
    out_color = vec4(to_target(frame.background.rgb), 1.0);
    return;
  }
  vec4 n = texelFetch(gbuffer_normal, p, 0);
  vec4 position = texelFetch(gbuffer_position, p, 0);
  vec3 normal = normalize(n.xyz);
  out_color = vec4(to_target(shade(ShadeInput(albedo.rgb, normal, position.xyz, position.w, n.w), gl_FragCoord.xy)), 1.0);
}
