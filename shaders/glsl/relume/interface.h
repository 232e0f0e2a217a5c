// Definitions shared by C++ and GLSL: descriptor sets, bindings, limits. Both languages include this
// file, so a number lives in exactly one place (niagara's config.h). Push-constant blocks live in
// relume/push/*.h, one per block, because a GLSL stage may declare only one push-constant block.
#ifndef RELUME_INTERFACE_H
#define RELUME_INTERFACE_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>
namespace relume::gpu {
using uint = uint32_t;
using vec2 = glm::vec2;
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
#define RELUME_CONSTANT(type, name, value) inline constexpr type name = value
#else
#define RELUME_CONSTANT(type, name, value) const type name = value
#endif

// Set convention: 0 = per-frame data (view, lights), 1 = the sprite page, push constants per object.
RELUME_CONSTANT(uint, kSetFrame, 0);
RELUME_CONSTANT(uint, kSetPage, 1);

// Sprite page bindings (set kSetPage).
RELUME_CONSTANT(uint, kBindingPageColor, 0);

// Every Vulkan device guarantees 128 bytes of push constants; we never rely on more.
RELUME_CONSTANT(uint, kMaxPushConstantBytes, 128);

#ifdef __cplusplus
}  // namespace relume::gpu
#endif

#endif
