#ifndef RELUME_PUSH_TEXT_OVERLAY_H
#define RELUME_PUSH_TEXT_OVERLAY_H
#include "relume/interface.h"
#include "relume/push/block.h"

#ifdef __cplusplus
namespace relume::gpu {
#endif

// One run of at most kTextMaxCharsPerDraw characters per draw: the text itself rides in the push
// constants, so the overlay needs no buffers, descriptors or per-frame uploads.
RELUME_CONSTANT(uint, kTextMaxCharsPerDraw, 96);
RELUME_CONSTANT(uint, kTextFlagPadLeft, 1);  // the background box starts one font pixel left of the run
// The background box: black at this straight alpha, dark enough for white text over any scene.
RELUME_CONSTANT(float, kTextBackgroundAlpha, 0.625);

RELUME_PUSH_BLOCK(TextOverlayPush) {
  vec4 origin_extent;  // x, y: top-left of the run's first glyph (px); z, w: target width, height (px)
  uvec4 params;        // x: scale (px per font pixel); y: chars; z: colour RGBA8, R in the low byte; w: flags
  uvec4 text[6];       // kTextMaxCharsPerDraw chars, 4 per uint, the first in the low byte
} RELUME_PUSH_INSTANCE;

#ifdef __cplusplus
static_assert(sizeof(TextOverlayPush) == 128);
static_assert(sizeof(TextOverlayPush) <= kMaxPushConstantBytes);
static_assert(sizeof(TextOverlayPush::text) == kTextMaxCharsPerDraw);
}  // namespace relume::gpu
#endif
#endif
