#version 450
#extension GL_GOOGLE_include_directive : require
#include "relume/font.h"
#include "relume/push/text_overlay.h"

// Instance 0 is the run's background box, instance i >= 1 the quad of character i - 1; the C++ side
// starts at instance 1 when the box is off. Rects are whole pixels, so coverage is exact.
layout(location = 0) flat out uvec2 out_bits;    // the glyph's rows (font.h); unused for the box
layout(location = 1) flat out ivec2 out_origin;  // top-left pixel of the glyph
layout(location = 2) flat out uint out_is_box;

uint char_at(uint i) {
  return (push.text[i / 16][(i / 4) % 4] >> (8 * (i % 4))) & 0xFFu;
}

void main() {
  const vec2 corners[6] = vec2[](vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(0, 1), vec2(1, 0), vec2(1, 1));
  int scale = int(push.params.x);
  ivec2 origin = ivec2(push.origin_extent.xy);
  ivec2 lo, hi;
  out_bits = uvec2(0);
  out_is_box = gl_InstanceIndex == 0 ? 1u : 0u;
  if (gl_InstanceIndex == 0) {
    // One font pixel of margin all round; the last glyph's blank column is the right margin, and
    // only the first run of a split line has a left margin, so the runs' boxes never overlap.
    int left = (push.params.w & kTextFlagPadLeft) != 0u ? scale : 0;
    lo = origin - ivec2(left, scale);
    hi = origin + ivec2(int(push.params.y * kFontAdvance), int(kFontGlyphHeight + 1)) * scale;
  } else {
    uint i = uint(gl_InstanceIndex) - 1u;
    uint c = char_at(i);
    if (c < kFontFirstChar || c > kFontLastChar) c = kFontReplacementChar;  // C++ already did; be safe
    uint glyph = (c - kFontFirstChar) * kFontWordsPerGlyph;
    out_bits = uvec2(kFontGlyphs[glyph], kFontGlyphs[glyph + 1]);
    lo = origin + ivec2(int(i * kFontAdvance) * scale, 0);
    // A blank glyph (space) collapses to a point: no fragments at all.
    hi = out_bits == uvec2(0) ? lo : lo + ivec2(kFontGlyphWidth, kFontGlyphHeight) * scale;
  }
  out_origin = lo;
  vec2 pixel = mix(vec2(lo), vec2(hi), corners[gl_VertexIndex]);
  gl_Position = vec4(pixel / push.origin_extent.zw * 2.0 - 1.0, 0.0, 1.0);
}
