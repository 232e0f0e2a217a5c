#ifndef RELUME_PUSH_TEST_PATTERN_H
#define RELUME_PUSH_TEST_PATTERN_H
#include "relume/interface.h"
#include "relume/push/block.h"

#ifdef __cplusplus
namespace relume::gpu {
#endif

RELUME_PUSH_BLOCK(TestPatternPush) {
  vec4 extent_time;  // target width, height in pixels; time in seconds; unused
} RELUME_PUSH_INSTANCE;

#ifdef __cplusplus
static_assert(sizeof(TestPatternPush) == 16);
static_assert(sizeof(TestPatternPush) <= kMaxPushConstantBytes);
}  // namespace relume::gpu
#endif
#endif
