#version 450
// Exercises every resource kind relume-shaderc reflects; tests check the numbers below.
#include "common/lighting.h"
#include "palette.h"

layout(constant_id = 3) const int SAMPLES = 4;
layout(constant_id = 7) const bool USE_FOG = false;

layout(set = 0, binding = 0) uniform Camera {
  mat4 view_proj;
  vec4 eye;
} camera;
layout(set = 0, binding = 1) uniform texture2D layers[4];
layout(set = 0, binding = 3) uniform sampler linear_sampler;
layout(set = 0, binding = 4) uniform Globals {
  float time;
};
layout(set = 1, binding = 2) uniform sampler2D tex;
layout(set = 2, binding = 0) readonly buffer Lights {
  vec4 positions[];
} lights;
layout(set = 2, binding = 1, rgba8) uniform writeonly image2D out_image;
layout(set = 3, binding = 0) uniform sampler2D shadow_maps[2];

// 48 bytes
layout(push_constant) uniform Push {
  vec4 tint;
  vec4 offset;
  uvec4 flags;
} pc;

layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 color;

void main() {
  vec4 c = texture(tex, uv + pc.offset.xy) * pc.tint;
  for (int i = 0; i < SAMPLES; ++i)
    c += texture(sampler2D(layers[i], linear_sampler), uv);
  c.rgb *= lambert(normalize(camera.eye.xyz), lights.positions[pc.flags.x].xyz) * PALETTE_RED;
  c += texture(shadow_maps[1], uv) * (camera.view_proj * vec4(uv, 0.0, 1.0)).x * time;
  if (USE_FOG)
    c *= 0.5;
  imageStore(out_image, ivec2(gl_FragCoord.xy), c);
  color = c;
}
