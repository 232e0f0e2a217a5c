#version 450
#extension GL_GOOGLE_include_directive : require
#include "relume/lighting.glsl"
#include "relume/sprite_texel.glsl"

RELUME_SPRITE_FRAGMENT_INPUTS
layout(location = 0) out vec4 out_color;

// Translucent texels (0 < alpha < 1, e.g. supersampled edges): shaded here and blended over the lit
// G-buffer image, depth-tested against it.
void main() {
  SpriteTexel t = fetch_sprite_texel(in_texel, RELUME_SPRITE_VARYINGS);
  if (t.color.a >= kOpaqueAlpha || t.color.a <= 0.0 || !t.inside) discard;
  vec3 display = shade(ShadeInput(t.color.rgb, t.normal, t.position, t.gloss, t.metallic), gl_FragCoord.xy);
  out_color = vec4(to_target(display), t.color.a);
  gl_FragDepth = sprite_depth(t.position);
}
