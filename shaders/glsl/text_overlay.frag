#version 450
#extension GL_GOOGLE_include_directive : require
#include "relume/push/text_overlay.h"
#include "relume/shading.h"

// The colour arrives sRGB-encoded; an _SRGB target re-encodes what we write, so decode first and the
// stored bytes are the same on UNORM and SRGB targets.
layout(constant_id = 0) const bool kSrgbTarget = false;

layout(location = 0) flat in uvec2 in_bits;
layout(location = 1) flat in ivec2 in_origin;
layout(location = 2) flat in uint in_is_box;
layout(location = 0) out vec4 out_color;

vec3 srgb_to_linear(vec3 c) { return vec3(linear_from_srgb(c.r), linear_from_srgb(c.g), linear_from_srgb(c.b)); }

void main() {
  if (in_is_box != 0u) {
    out_color = vec4(0.0, 0.0, 0.0, kTextBackgroundAlpha);
    return;
  }
  // gl_FragCoord.xy is the pixel centre, so integer division picks the font pixel exactly.
  uvec2 p = uvec2(ivec2(gl_FragCoord.xy) - in_origin) / push.params.x;
  uint row = ((p.y < 4u ? in_bits.x : in_bits.y) >> (8u * (p.y % 4u))) & 0x1Fu;
  if ((row & (16u >> p.x)) == 0u) discard;
  vec4 color = unpackUnorm4x8(push.params.z);
  if (kSrgbTarget) color.rgb = srgb_to_linear(color.rgb);
  out_color = color;
}
