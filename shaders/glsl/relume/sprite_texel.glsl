// What the sprite passes read for one fragment: the page texel under it, decoded to world space with
// the object's data that sprite.vert passes down as flat varyings (locations 1-5).
#ifndef RELUME_SPRITE_TEXEL_GLSL
#define RELUME_SPRITE_TEXEL_GLSL
#include "relume/frame.glsl"

layout(set = kSetPage, binding = kBindingPageColor) uniform sampler2D page_color;
layout(set = kSetPage, binding = kBindingPageNormal) uniform sampler2D page_normal;
layout(set = kSetPage, binding = kBindingPageOffset) uniform sampler2D page_offset;

// The object's data a fragment needs (camera-relative world px), constant over the quad.
struct SpriteVaryings {
  vec3 position;
  vec3 box_min;
  vec3 box_size;
  vec3 clip_min;  // in offset-texture space (0..1 over the box)
  vec3 clip_max;
};

struct SpriteTexel {
  vec4 color;      // the stored sRGB codes / 255 (decoded by the lighting), straight alpha = coverage
  vec3 normal;     // unit, world space
  float gloss;
  vec3 position;   // camera-relative world px
  float metallic;
  bool inside;     // inside the object's clip box
};

SpriteTexel fetch_sprite_texel(vec2 texel_coord, SpriteVaryings o) {
  ivec2 tc = ivec2(floor(texel_coord));
  SpriteTexel t;
  t.color = texelFetch(page_color, tc, 0);
  vec4 n = texelFetch(page_normal, tc, 0);
  vec4 offset = texelFetch(page_offset, tc, 0);
  vec3 nn = n.xyz * 2.0 - 1.0;
  t.normal = nn / max(length(nn), 1e-20);
  t.gloss = n.w;
  vec3 rel = o.box_min + offset.xyz * o.box_size;
  t.inside = all(greaterThanEqual(offset.xyz, o.clip_min)) && all(lessThanEqual(offset.xyz, o.clip_max));
  t.position = o.position + rel;
  t.metallic = offset.w;
  return t;
}

// The Z-buffer value of a reconstructed position: nearer to the camera = smaller.
float sprite_depth(vec3 position) {
  return clamp(frame.depth.x * dot(position, frame.view_dir.xyz) + frame.depth.y, 0.0, 1.0);
}

#define RELUME_SPRITE_FRAGMENT_INPUTS                        \
  layout(location = 0) in vec2 in_texel;                     \
  layout(location = 1) flat in vec3 in_position;             \
  layout(location = 2) flat in vec3 in_box_min;              \
  layout(location = 3) flat in vec3 in_box_size;             \
  layout(location = 4) flat in vec3 in_clip_min;             \
  layout(location = 5) flat in vec3 in_clip_max;
#define RELUME_SPRITE_VARYINGS SpriteVaryings(in_position, in_box_min, in_box_size, in_clip_min, in_clip_max)

#endif
