#version 450
#extension GL_GOOGLE_include_directive : require
#include "relume/sprite_object.glsl"

layout(location = 0) out vec2 out_texel;
// The object's data for the fragment stage, constant over the quad (see relume/sprite_object.glsl).
layout(location = 1) flat out vec3 out_position;
layout(location = 2) flat out vec3 out_box_min;
layout(location = 3) flat out vec3 out_box_size;
layout(location = 4) flat out vec3 out_clip_min;
layout(location = 5) flat out vec3 out_clip_max;

void main() {
  // Two triangles from the vertex index, over the rect the instance index picks: no vertex buffer.
  const vec2 corners[6] = vec2[](vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(0, 1), vec2(1, 0), vec2(1, 1));
  vec2 c = corners[gl_VertexIndex];
  SpriteRect r = sprite_rects[gl_InstanceIndex];
  SpriteObject o = sprite_object(r.object.x);
  out_texel = mix(r.texel.xy, r.texel.zw, c);
  out_position = o.position.xyz;
  out_box_min = o.box_min.xyz;
  out_box_size = o.box_size.xyz;
  out_clip_min = o.clip_min.xyz;
  out_clip_max = o.clip_max.xyz;
  gl_Position = vec4(mix(r.screen.xy, r.screen.zw, c) * frame.screen.zw * 2.0 - 1.0, 0.0, 1.0);
}
