#version 450
#extension GL_GOOGLE_include_directive : require
#include "relume/frame.glsl"

// Six vertices per rect of lighting_rects (screen px), at the far plane: with depth compare GREATER
// the lighting runs only where the G-buffer pass stored a nearer texel (LightingBounds::covered; the
// full-screen pipeline tests no depth). No vertex buffer.
void main() {
  const uvec2 corners[6] = uvec2[](uvec2(0, 1), uvec2(2, 1), uvec2(0, 3), uvec2(0, 3), uvec2(2, 1), uvec2(2, 3));
  uvec4 r = lighting_rects[uint(gl_VertexIndex) / 6u];
  uvec2 c = corners[uint(gl_VertexIndex) % 6u];
  vec2 p = vec2(r[c.x], r[c.y]);
  gl_Position = vec4(p * frame.screen.zw * 2.0 - 1.0, 1.0, 1.0);
}
