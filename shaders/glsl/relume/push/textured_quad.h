#ifndef RELUME_PUSH_TEXTURED_QUAD_H
#define RELUME_PUSH_TEXTURED_QUAD_H
#include "relume/interface.h"
#include "relume/push/block.h"

#ifdef __cplusplus
namespace relume::gpu {
#endif

// A screen-aligned textured quad: the smallest draw that exercises push constants and a page set.
RELUME_PUSH_BLOCK(TexturedQuadPush) {
  vec4 rect;     // x0, y0, x1, y1 in normalised device coordinates
  vec4 uv_rect;  // u0, v0, u1, v1 sampled across the rect
  vec4 tint;     // multiplies the texel (linear values)
} RELUME_PUSH_INSTANCE;

#ifdef __cplusplus
static_assert(sizeof(TexturedQuadPush) == 48);
static_assert(sizeof(TexturedQuadPush) <= kMaxPushConstantBytes);
}  // namespace relume::gpu
#endif
#endif
