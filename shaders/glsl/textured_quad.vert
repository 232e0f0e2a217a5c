#version 450
#extension GL_GOOGLE_include_directive : require
#include "relume/push/textured_quad.h"

layout(location = 0) out vec2 out_uv;

void main() {
  // Two triangles from the vertex index: no vertex buffer for a single quad.
  const vec2 corners[6] = vec2[](vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(0, 1), vec2(1, 0), vec2(1, 1));
  vec2 c = corners[gl_VertexIndex];
  out_uv = mix(push.uv_rect.xy, push.uv_rect.zw, c);
  gl_Position = vec4(mix(push.rect.xy, push.rect.zw, c), 0.0, 1.0);
}
