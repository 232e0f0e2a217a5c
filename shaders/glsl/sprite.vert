#version 450
#extension GL_GOOGLE_include_directive : require
#include "relume/sprite_texel.glsl"

layout(location = 0) out vec2 out_texel;
layout(location = 1) flat out uint out_object;

void main() {
  // Two triangles from the vertex index: sprites need no vertex buffer.
  const vec2 corners[6] = vec2[](vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(0, 1), vec2(1, 0), vec2(1, 1));
  vec2 c = corners[gl_VertexIndex];
  SpriteObject o = sprite_object(uint(gl_InstanceIndex));
  out_texel = mix(o.texel_rect.xy, o.texel_rect.zw, c);
  out_object = uint(gl_InstanceIndex);
  gl_Position = vec4(mix(o.screen_rect.xy, o.screen_rect.zw, c) * frame.screen.zw * 2.0 - 1.0, 0.0, 1.0);
}
