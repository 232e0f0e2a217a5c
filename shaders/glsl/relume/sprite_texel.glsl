// What the sprite passes read for one fragment: the object's data (push constants or the object
// buffer, chosen by a specialization constant) and the page texel under it, decoded to world space.
#ifndef RELUME_SPRITE_TEXEL_GLSL
#define RELUME_SPRITE_TEXEL_GLSL
#include "relume/frame.glsl"
#include "relume/push/sprite.h"

layout(set = kSetPage, binding = kBindingPageColor) uniform sampler2D page_color;
layout(set = kSetPage, binding = kBindingPageNormal) uniform sampler2D page_normal;
layout(set = kSetPage, binding = kBindingPageOffset) uniform sampler2D page_offset;

SpriteObject sprite_object(uint index) {
  if (spec_objects_from_buffer != 0u) return objects[index];
  return SpriteObject(push.screen_rect, push.texel_rect, push.position, push.box_min, push.box_size, push.clip_min,
                      push.clip_max);
}

struct SpriteTexel {
  vec4 color;      // the stored sRGB codes / 255 (decoded by the lighting), straight alpha = coverage
  vec3 normal;     // unit, world space
  float gloss;
  vec3 position;   // camera-relative world px
  float metallic;
  bool inside;     // inside the object's clip box
};

SpriteTexel fetch_sprite_texel(vec2 texel_coord, uint object_index) {
  SpriteObject o = sprite_object(object_index);
  ivec2 tc = ivec2(floor(texel_coord));
  SpriteTexel t;
  t.color = texelFetch(page_color, tc, 0);
  vec4 n = texelFetch(page_normal, tc, 0);
  vec4 offset = texelFetch(page_offset, tc, 0);
  vec3 nn = n.xyz * 2.0 - 1.0;
  t.normal = nn / max(length(nn), 1e-20);
  t.gloss = n.w;
  vec3 rel = o.box_min.xyz + offset.xyz * o.box_size.xyz;
  t.inside = all(greaterThanEqual(rel, o.clip_min.xyz)) && all(lessThanEqual(rel, o.clip_max.xyz));
  t.position = o.position.xyz + rel;
  t.metallic = offset.w;
  return t;
}

// The Z-buffer value of a reconstructed position: nearer to the camera = smaller.
float sprite_depth(vec3 position) {
  return clamp(frame.depth.x * dot(position, frame.view_dir.xyz) + frame.depth.y, 0.0, 1.0);
}

#endif
