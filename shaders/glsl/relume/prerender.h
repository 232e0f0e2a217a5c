// The pre-renderer's layer pass: one draw per material batch into four float targets
// (albedo, normal, position, material), shared by C++ (prerender/layers/layer_renderer.cpp) and GLSL.
#ifndef RELUME_PRERENDER_H
#define RELUME_PRERENDER_H
#include "relume/interface.h"
#include "relume/push/block.h"

#ifdef __cplusplus
#include <glm/mat4x4.hpp>
namespace relume::gpu {
using mat4 = glm::mat4;
#endif

// Set 0: the view (one facing x frame) and the posed vertices of the whole model.
RELUME_CONSTANT(uint, kBindingLayerView, 0);
RELUME_CONSTANT(uint, kBindingLayerVertices, 1);
// Set 1: one material's textures (a 1x1 white texture stands in for a missing one).
RELUME_CONSTANT(uint, kBindingLayerBaseColor, 0);
RELUME_CONSTANT(uint, kBindingLayerMetallicRoughness, 1);

// Floats per vertex in the vertex buffer: position 3, normal 3, colour 4, uv0 2, uv1 2 (MeshVertex).
RELUME_CONSTANT(uint, kLayerVertexFloats, 14);

// Fragment outputs.
RELUME_CONSTANT(uint, kLayerOutAlbedo, 0);
RELUME_CONSTANT(uint, kLayerOutNormal, 1);
RELUME_CONSTANT(uint, kLayerOutPosition, 2);
RELUME_CONSTANT(uint, kLayerOutMaterial, 3);
RELUME_CONSTANT(uint, kLayerOutCount, 4);

// Material flags (LayerMaterialPush::flags.x bits).
RELUME_CONSTANT(uint, kLayerFlagBaseColorTexture, 1);
RELUME_CONSTANT(uint, kLayerFlagMetallicRoughnessTexture, 2);
RELUME_CONSTANT(uint, kLayerFlagAlphaMask, 4);
RELUME_CONSTANT(uint, kLayerFlagAlphaBlend, 8);
RELUME_CONSTANT(uint, kLayerFlagDoubleSided, 16);

#ifdef __cplusplus
struct LayerView {
  mat4 model_to_clip;   // model -> Vulkan clip space of the sprite image (any supersampling factor)
  mat4 model_to_world;  // model -> world pixels relative to the sprite origin (facing, scale)
};
static_assert(sizeof(LayerView) == 128);
#endif

RELUME_PUSH_BLOCK(LayerMaterialPush) {
  vec4 base_color_factor;           // linear
  vec4 metallic_roughness_cutoff;   // metallic factor, roughness factor, alpha cutoff, unused
  uvec4 flags;                      // x: kLayerFlag* bits
} RELUME_PUSH_INSTANCE;

#ifdef __cplusplus
static_assert(sizeof(LayerMaterialPush) == 48);
static_assert(sizeof(LayerMaterialPush) <= kMaxPushConstantBytes);
}  // namespace relume::gpu
#endif
#endif
