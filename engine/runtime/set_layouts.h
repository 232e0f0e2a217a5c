// The runtime's descriptor-set layouts stated once in C++ (relume/runtime.h has the numbers), so every
// pipeline of the frame shares one frame set and one page set layout whatever subset its shaders use.
#pragma once

#include <vulkan/vulkan_core.h>

#include "engine/gpu/pipeline.h"
#include "relume/runtime.h"

namespace relume::runtime {

inline gpu::SetBindings frame_set_bindings() {
  const VkShaderStageFlags stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  gpu::SetBindings set;
  for (uint32_t b : {gpu::kBindingFrameUniforms, gpu::kBindingLightUniforms})
    set.bindings.push_back({b, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, stages, nullptr});
  for (uint32_t b : {gpu::kBindingDirectional, gpu::kBindingPointLights, gpu::kBindingSpotLights,
                     gpu::kBindingPointTiles, gpu::kBindingSpotTiles, gpu::kBindingObjects, gpu::kBindingLightingRects,
                     gpu::kBindingSpriteRects, gpu::kBindingSpriteVertices})
    set.bindings.push_back({b, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages, nullptr});
  return set;
}

// Three sampled textures: the sprite page (set 1 of the sprite passes) and the G-buffer (set 1 of the
// lighting pass) have the same shape. Fragment shaders read them; the sprite vertex shader declares
// the page too (one include for both stages).
inline gpu::SetBindings texture_set_bindings() {
  const VkShaderStageFlags stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  gpu::SetBindings set;
  for (uint32_t b = 0; b < gpu::kPageTextureCount; ++b)
    set.bindings.push_back({b, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, stages, nullptr});
  return set;
}

}  // namespace relume::runtime
