// The runtime's GPU interface, shared by C++ and GLSL (niagara's config.h): set and binding numbers,
// specialization-constant ids and the layouts of every per-frame buffer. Members are vec4/uvec4 only,
// so std140/std430 and C++ offsets agree without padding rules.
//
// Frame graph (docs/ARCHITECTURE.md, "Runtime"):
//   1. G-buffer pass: sprite.vert + sprite_gbuffer.frag draw the opaque texels of every object (one
//      convex polygon around them, SpriteVertex) into albedo / normal / position targets, with depth
//      from each texel's reconstructed 3D position.
//   2. Lighting pass: lighting_rects.vert + lighting_resolve.frag shade each covered screen pixel once:
//      quads over the screen tiles the opaque sprites touch, depth-tested so only pixels holding a
//      G-buffer texel run the shader (the rest keep the cleared background).
//   3. Forward pass: sprite.vert + sprite_forward.frag shade translucent texels (supersampled edges;
//      rects over them only, SpriteRect) and blend them over the lit image, depth-tested against the
//      G-buffer.
#ifndef RELUME_RUNTIME_H
#define RELUME_RUNTIME_H

#include "relume/interface.h"

#ifdef __cplusplus
namespace relume::gpu {
#endif

// Set kSetFrame (0): written once per frame.
RELUME_CONSTANT(uint, kBindingFrameUniforms, 0);   // FrameUniforms (uniform buffer)
RELUME_CONSTANT(uint, kBindingDirectional, 1);     // GpuDirectionalLight[] (storage)
RELUME_CONSTANT(uint, kBindingPointLights, 2);     // GpuPointLight[]
RELUME_CONSTANT(uint, kBindingSpotLights, 3);      // GpuSpotLight[]
RELUME_CONSTANT(uint, kBindingPointTiles, 4);      // uint[]: tile offsets (tiles + 1), then light indices
RELUME_CONSTANT(uint, kBindingSpotTiles, 5);       // the same for spot lights
RELUME_CONSTANT(uint, kBindingObjects, 6);         // SpriteObject[] (instance-buffer path only)
RELUME_CONSTANT(uint, kBindingLightingRects, 7);   // uvec4[]: x0, y0, x1, y1 px, where the lighting pass draws
RELUME_CONSTANT(uint, kBindingLightUniforms, 8);   // LightUniforms (uniform buffer): every light, when they fit
RELUME_CONSTANT(uint, kBindingSpriteRects, 9);     // SpriteRect[]: what the forward pass rasterizes
RELUME_CONSTANT(uint, kBindingSpriteVertices, 10); // SpriteVertex[]: the G-buffer pass's triangles

// Set kSetPage (1) in the sprite passes: one sprite page. Colour holds the sprite's sRGB codes in a
// UNORM texture and the shader decodes them with the exact IEC 61966-2-1 curve: llvmpipe's hardware
// sRGB decode is an approximation that, amplified by bright lights, put the paper's model more than
// 1/255 off its reference (measured in tests/runtime). The normal texture holds n*0.5+0.5 in rgb and gloss in a, the offset texture the position inside the
// sprite's box in rgb and metallic in a (all 16-bit unorm).
RELUME_CONSTANT(uint, kBindingPageNormal, 1);
RELUME_CONSTANT(uint, kBindingPageOffset, 2);
RELUME_CONSTANT(uint, kPageTextureCount, 3);

// Set 1 in the lighting pass: the G-buffer, read with texelFetch.
RELUME_CONSTANT(uint, kSetGBuffer, 1);
RELUME_CONSTANT(uint, kBindingGBufferAlbedo, 0);    // rgb: sRGB codes / 255 as the page holds them, a = coverage
RELUME_CONSTANT(uint, kBindingGBufferNormal, 1);    // xyz normal, w = metallic
RELUME_CONSTANT(uint, kBindingGBufferPosition, 2);  // xyz camera-relative world px, w = gloss

// Specialization constants: what a scene uses decides which code exists in the pipeline.
RELUME_CONSTANT(uint, kSpecLightingMode, 0);     // 0 = the paper's model exactly, 1 = extended
RELUME_CONSTANT(uint, kSpecDirectionalCount, 1); // directional lights (a loop bound, so not a uniform)
RELUME_CONSTANT(uint, kSpecPointLights, 2);      // 1 if any point light: the per-tile point loop exists
RELUME_CONSTANT(uint, kSpecSpotLights, 3);       // 1 if any spot light
RELUME_CONSTANT(uint, kSpecSpecular, 4);         // 1 if some sprite is glossy (extended mode only)
RELUME_CONSTANT(uint, kSpecToneMap, 5);          // a kToneMap* code
RELUME_CONSTANT(uint, kSpecFalloffs, 6);         // bit mask of the falloffs in use (1 << Falloff)
RELUME_CONSTANT(uint, kSpecObjectsFromBuffer, 7);// 1: per-object data from kBindingObjects[gl_InstanceIndex]
RELUME_CONSTANT(uint, kSpecTargetSrgb, 8);       // 1: the output target encodes sRGB itself
RELUME_CONSTANT(uint, kSpecLightLoop, 9);        // a kLightLoop* code

// How a pixel finds its point and spot lights. llvmpipe reads a storage buffer lane by lane even at a
// uniform index; a uniform block at a constant index is one scalar load: when every light reaches
// every pixel and they fit, the loop runs over the uniform block with the light counts as constants.
RELUME_CONSTANT(uint, kLightLoopTiles, 0);          // this pixel's tile lists (storage buffers)
RELUME_CONSTANT(uint, kLightLoopAllBuffers, 1);     // every light, from the storage buffers
RELUME_CONSTANT(uint, kLightLoopAllUniforms, 2);    // every light, from LightUniforms
RELUME_CONSTANT(uint, kSpecUniformPointCount, 10);  // kLightLoopAllUniforms: the loop bounds
RELUME_CONSTANT(uint, kSpecUniformSpotCount, 11);
RELUME_CONSTANT(uint, kMaxUniformPointLights, 32);
RELUME_CONSTANT(uint, kMaxUniformSpotLights, 16);
RELUME_CONSTANT(uint, kMaxUniformDirectional, 8);
RELUME_CONSTANT(uint, kSpecSpriteTriangles, 12);    // sprite.vert: 1 = a triangle list of SpriteVertex, 0 = SpriteRect quads
RELUME_CONSTANT(uint, kSpecShadowLights, 13);       // shadow-casting lights (LightUniforms::shadow): 0 = no march code

// Shadows (docs/LIGHTING.md, "Shadows"): a shadow-casting light's ray from a lit pixel is marched across
// the G-buffer in screen steps of kShadowStepPx (at most kShadowMaxSteps, longer steps beyond); a step
// whose pixel shows a surface between kShadowDepthBias and the scene's thickness in front of the ray
// blocks it. The ray starts kShadowNormalBias world px off the surface along its normal.
RELUME_CONSTANT(uint, kSetShadow, 2);               // the G-buffer again, for the march (lighting and forward passes)
RELUME_CONSTANT(uint, kMaxShadowLights, 8);
RELUME_CONSTANT(float, kShadowStepPx, 2.0f);
RELUME_CONSTANT(int, kShadowMaxSteps, 32);
RELUME_CONSTANT(float, kShadowFarBehind, 1e9f);   // world px: the G-buffer position where no texel is
RELUME_CONSTANT(float, kShadowNormalBias, 1.5f);
RELUME_CONSTANT(float, kShadowDepthBias, 1.0f);
RELUME_CONSTANT(uint, kShadowKindPoint, 0);
RELUME_CONSTANT(uint, kShadowKindSpot, 1);
RELUME_CONSTANT(uint, kShadowKindDirectional, 2);

// Tone-map codes (lighting::ToneMap order; engine/runtime/interface_checks.cpp checks it).
RELUME_CONSTANT(uint, kToneMapClamp, 0);
RELUME_CONSTANT(uint, kToneMapReinhard, 1);
RELUME_CONSTANT(uint, kToneMapAcesFitted, 2);

// Falloff codes (lighting::Falloff order; engine/runtime/interface_checks.cpp checks it).
RELUME_CONSTANT(uint, kFalloffPaperLinear, 0);
RELUME_CONSTANT(uint, kFalloffPaperSquared, 1);
RELUME_CONSTANT(uint, kFalloffInverseSquare, 2);

// Alpha at or above which a texel is opaque (G-buffer); below it and above 0 it is translucent
// (forward pass). 8-bit alpha 255 only: anything less is a partially covered edge texel.
RELUME_CONSTANT(float, kOpaqueAlpha, 0.998f);  // between 254/255 and 1

// The same spelling declares a C++ struct and a GLSL struct.
#define RELUME_STRUCT(Name) struct Name

RELUME_STRUCT(FrameUniforms) {
  vec4 screen;       // width, height, 1/width, 1/height (px)
  vec4 view_dir;     // xyz: unit vector toward the camera; w: exposure
  vec4 depth;        // depth = depth.x * (p . view_dir) + depth.y, in [0,1], 0 = nearest
  vec4 ambient;      // rgb: ia
  vec4 background;   // rgb: display-encoded colour of pixels no sprite covers; a: 1
  uvec4 tiles;       // tile size px, tiles x, tiles y, 0
  uvec4 counts;      // directional, point, spot lights, 0
  vec4 project_x;    // screen x (px) of a camera-relative point p: dot(project_x.xyz, p) + project_x.w
  vec4 project_y;    // screen y (px, down): dot(project_y.xyz, p) + project_y.w
  vec4 shadow;       // x: occluder thickness, y: directional reach (world px)
};

RELUME_STRUCT(GpuDirectionalLight) {
  vec4 toward;    // xyz unit direction toward the light
  vec4 radiance;  // rgb: colour * intensity
};

RELUME_STRUCT(GpuPointLight) {
  vec4 position;  // xyz camera-relative world px; w: falloff code (kFalloff*)
  vec4 radiance;  // rgb: colour * intensity
  vec4 falloff;   // x: k, y: range (inverse square window; <= 0 none), zw: 0
};

RELUME_STRUCT(GpuSpotLight) {
  vec4 position;   // as GpuPointLight
  vec4 radiance;
  vec4 falloff;
  vec4 direction;  // xyz unit axis from the light into the scene; w: cos(outer)
  vec4 cone;       // x: cos(inner); y: 1 if inner <= outer (hard edge), zw: 0
};

// A shadow-casting light of any kind (shadow-casting lights are never in the other arrays).
RELUME_STRUCT(GpuShadowLight) {
  vec4 position;   // point, spot: as GpuPointLight; directional: xyz 0, w 0
  vec4 radiance;   // rgb: colour * intensity
  vec4 falloff;    // x: k, y: range; z: kind (kShadowKind*); w: softness (world px)
  vec4 direction;  // spot: as GpuSpotLight; directional: xyz unit toward the light
  vec4 cone;       // spot: as GpuSpotLight
};

RELUME_STRUCT(LightUniforms) {
  GpuDirectionalLight directional[kMaxUniformDirectional];
  GpuPointLight point[kMaxUniformPointLights];
  GpuSpotLight spot[kMaxUniformSpotLights];
  GpuShadowLight shadow[kMaxShadowLights];
};

// Per-object data: a push-constant block (the default) or one element of the object buffer.
#define RELUME_SPRITE_OBJECT_FIELDS                                                                     \
  vec4 position;    /* xyz: the object origin, camera-relative world px */                              \
  vec4 box_min;     /* xyz: the sprite's offset box min (world px from the origin) */                  \
  vec4 box_size;    /* xyz: its size */                                                                 \
  vec4 clip_min;    /* xyz: clip box min in offset-texture space (0..1 = the box; huge: unclipped) */   \
  vec4 clip_max;    /* xyz: clip box max, the same space */

// One rect a sprite pass rasterizes: a part of an object's quad that holds texels of the pass's kind
// (runtime/facing_coverage.h), clipped to the clip box's projection. gl_InstanceIndex picks it.
RELUME_STRUCT(SpriteRect) {
  vec4 screen;   // x0, y0, x1, y1 px
  vec4 texel;    // u0, v0, u1, v1: page texel coordinates at those corners
  uvec4 object;  // x: the object's element of the object buffer (instance path)
};

RELUME_STRUCT(SpriteObject) { RELUME_SPRITE_OBJECT_FIELDS };

// One vertex of the G-buffer pass's triangles (a convex polygon around an object's opaque texels,
// clipped to the clip box's projection, as a fan). gl_VertexIndex picks it.
RELUME_STRUCT(SpriteVertex) {
  vec4 screen_texel;  // xy: screen px; zw: page texel coordinates there
  uvec4 object;       // x: the object's element of the object buffer (instance path)
};

#ifdef __cplusplus
static_assert(sizeof(FrameUniforms) == 160);
static_assert(sizeof(GpuShadowLight) == 80);
static_assert(sizeof(GpuPointLight) == 48);
static_assert(sizeof(GpuSpotLight) == 80);
static_assert(sizeof(SpriteObject) == 80);
static_assert(sizeof(SpriteRect) == 48);
static_assert(sizeof(LightUniforms) == 3712);  // within every device's 16 KiB maxUniformBufferRange
static_assert(sizeof(SpriteObject) <= kMaxPushConstantBytes);
}  // namespace relume::gpu
#endif

#endif
