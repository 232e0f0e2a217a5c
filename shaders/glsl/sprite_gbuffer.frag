#version 450
#extension GL_GOOGLE_include_directive : require
#include "relume/sprite_texel.glsl"

RELUME_SPRITE_FRAGMENT_INPUTS
layout(location = 0) out vec4 out_albedo;    // the page's colour codes, unchanged
layout(location = 1) out vec4 out_normal;    // xyz, w = metallic
layout(location = 2) out vec4 out_position;  // xyz camera-relative, w = gloss

// Opaque texels only; translucent ones are shaded by the forward pass.
void main() {
  SpriteTexel t = fetch_sprite_texel(in_texel, RELUME_SPRITE_VARYINGS);
  if (t.color.a < kOpaqueAlpha || !t.inside) discard;
  out_albedo = vec4(t.color.rgb, 1.0);
  out_normal = vec4(t.normal, t.metallic);
  out_position = vec4(t.position, t.gloss);
  gl_FragDepth = sprite_depth(t.position);
}
