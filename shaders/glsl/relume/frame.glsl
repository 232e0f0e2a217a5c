// GLSL side of relume/runtime.h: the frame set and the specialization constants every runtime shader
// sees. Declared in full in every stage; the C++ side states the same layout once for all pipelines.
#ifndef RELUME_FRAME_GLSL
#define RELUME_FRAME_GLSL
#include "relume/runtime.h"

layout(constant_id = kSpecLightingMode) const uint spec_lighting_mode = 0;
layout(constant_id = kSpecDirectionalCount) const uint spec_directional_count = 0;
layout(constant_id = kSpecPointLights) const uint spec_point_lights = 0;
layout(constant_id = kSpecSpotLights) const uint spec_spot_lights = 0;
layout(constant_id = kSpecSpecular) const uint spec_specular = 0;
layout(constant_id = kSpecToneMap) const uint spec_tone_map = 0;
layout(constant_id = kSpecFalloffs) const uint spec_falloffs = 1;
layout(constant_id = kSpecObjectsFromBuffer) const uint spec_objects_from_buffer = 0;
layout(constant_id = kSpecTargetSrgb) const uint spec_target_srgb = 0;
layout(constant_id = kSpecLightLoop) const uint spec_light_loop = kLightLoopTiles;
layout(constant_id = kSpecUniformPointCount) const uint spec_uniform_point_count = 0;
layout(constant_id = kSpecUniformSpotCount) const uint spec_uniform_spot_count = 0;
layout(constant_id = kSpecSpriteTriangles) const uint spec_sprite_triangles = 0;
layout(constant_id = kSpecShadowLights) const uint spec_shadow_lights = 0;

layout(set = kSetFrame, binding = kBindingFrameUniforms, std140) uniform FrameBlock { FrameUniforms frame; };
layout(set = kSetFrame, binding = kBindingDirectional, std430) readonly buffer DirectionalBlock {
  GpuDirectionalLight directional_lights[];
};
layout(set = kSetFrame, binding = kBindingPointLights, std430) readonly buffer PointBlock { GpuPointLight point_lights[]; };
layout(set = kSetFrame, binding = kBindingSpotLights, std430) readonly buffer SpotBlock { GpuSpotLight spot_lights[]; };
layout(set = kSetFrame, binding = kBindingPointTiles, std430) readonly buffer PointTileBlock { uint point_tiles[]; };
layout(set = kSetFrame, binding = kBindingSpotTiles, std430) readonly buffer SpotTileBlock { uint spot_tiles[]; };
layout(set = kSetFrame, binding = kBindingObjects, std430) readonly buffer ObjectBlock { SpriteObject objects[]; };
layout(set = kSetFrame, binding = kBindingLightUniforms, std140) uniform LightBlock { LightUniforms light_uniforms; };
layout(set = kSetFrame, binding = kBindingSpriteRects, std430) readonly buffer SpriteRectBlock { SpriteRect sprite_rects[]; };
layout(set = kSetFrame, binding = kBindingSpriteVertices, std430) readonly buffer SpriteVertexBlock {
  SpriteVertex sprite_vertices[];
};
layout(set = kSetFrame, binding = kBindingLightingRects, std430) readonly buffer LightingRectBlock { uvec4 lighting_rects[]; };

#endif
