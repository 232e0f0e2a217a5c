#ifndef RELUME_PUSH_SPRITE_H
#define RELUME_PUSH_SPRITE_H
#include "relume/push/block.h"
#include "relume/runtime.h"

#ifdef __cplusplus
namespace relume::gpu {
#endif

// One object's data for one draw (the push-constant path; the instance path reads SpriteObject).
RELUME_PUSH_BLOCK(SpritePush) { RELUME_SPRITE_OBJECT_FIELDS } RELUME_PUSH_INSTANCE;

#ifdef __cplusplus
static_assert(sizeof(SpritePush) == sizeof(SpriteObject));
}  // namespace relume::gpu
#endif
#endif
