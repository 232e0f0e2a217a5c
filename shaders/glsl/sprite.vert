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
  vec2 screen, texel;
  uint object;
  if (spec_sprite_triangles != 0u) {  // G-buffer: a triangle list, one vertex each
    SpriteVertex v = sprite_vertices[gl_VertexIndex];
    screen = v.screen_texel.xy;
    texel = v.screen_texel.zw;
    object = v.object.x;
  } else {  // forward: two triangles from the vertex index, over the rect the instance index picks
    const vec2 corners[6] = vec2[](vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(0, 1), vec2(1, 0), vec2(1, 1));
    vec2 c = corners[gl_VertexIndex];
    SpriteRect r = sprite_rects[gl_InstanceIndex];
    screen = mix(r.screen.xy, r.screen.zw, c);
    texel = mix(r.texel.xy, r.texel.zw, c);
    object = r.object.x;
  }
  SpriteObject o = sprite_object(object);
  out_texel = texel;
  out_position = o.position.xyz;
  out_box_min = o.box_min.xyz;
  out_box_size = o.box_size.xyz;
  out_clip_min = o.clip_min.xyz;
  out_clip_max = o.clip_max.xyz;
  gl_Position = vec4(screen * frame.screen.zw * 2.0 - 1.0, 0.0, 1.0);
}
