// One object's data in the sprite vertex shader: push constants (the default) or the object
// buffer, chosen by a specialization constant. Only the vertex stage reads it; the fragment stage gets
// what it needs as flat varyings, so the push range is vertex-only: on lavapipe a push that includes the
// fragment stage re-uploads llvmpipe's whole fragment state per draw (docs/PERFORMANCE.md).
#ifndef RELUME_SPRITE_OBJECT_GLSL
#define RELUME_SPRITE_OBJECT_GLSL
#include "relume/frame.glsl"
#include "relume/push/sprite.h"

SpriteObject sprite_object(uint index) {
  if (spec_objects_from_buffer != 0u) return objects[index];
  return SpriteObject(push.position, push.box_min, push.box_size, push.clip_min, push.clip_max);
}

#endif
