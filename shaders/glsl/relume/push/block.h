// One spelling for a push-constant block in both languages:
//   RELUME_PUSH_BLOCK(Name) { members } RELUME_PUSH_INSTANCE;
// is `struct Name { members };` in C++ and
// `layout(push_constant, std430) uniform Name { members } push;` in GLSL.
// Members are vec4/uvec4/mat4 only, so C++ and std430 offsets agree without padding rules.
#ifndef RELUME_PUSH_BLOCK_H
#define RELUME_PUSH_BLOCK_H
#ifdef __cplusplus
#define RELUME_PUSH_BLOCK(Name) struct Name
#define RELUME_PUSH_INSTANCE
#else
#define RELUME_PUSH_BLOCK(Name) layout(push_constant, std430) uniform Name
#define RELUME_PUSH_INSTANCE push
#endif
#endif
