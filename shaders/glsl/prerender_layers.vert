#version 450
#extension GL_GOOGLE_include_directive : require
#include "relume/prerender.h"

layout(set = 0, binding = kBindingLayerView) uniform View {
  mat4 model_to_clip;
  mat4 model_to_world;
} view;

// Vertex pulling: posed vertices change every animation frame, and a float array avoids vec3 padding.
layout(set = 0, binding = kBindingLayerVertices, std430) readonly buffer Vertices {
  float data[];
} vertices;

layout(location = 0) out vec3 out_world_position;
layout(location = 1) out vec3 out_world_normal;
layout(location = 2) out vec4 out_color;
layout(location = 3) out vec2 out_uv0;
layout(location = 4) out vec2 out_uv1;

void main() {
  uint base = uint(gl_VertexIndex) * kLayerVertexFloats;
  vec3 position = vec3(vertices.data[base + 0], vertices.data[base + 1], vertices.data[base + 2]);
  vec3 normal = vec3(vertices.data[base + 3], vertices.data[base + 4], vertices.data[base + 5]);
  out_color = vec4(vertices.data[base + 6], vertices.data[base + 7], vertices.data[base + 8], vertices.data[base + 9]);
  out_uv0 = vec2(vertices.data[base + 10], vertices.data[base + 11]);
  out_uv1 = vec2(vertices.data[base + 12], vertices.data[base + 13]);
  out_world_position = (view.model_to_world * vec4(position, 1.0)).xyz;
  // model_to_world is a rotation times a uniform scale: its upper 3x3 keeps normals perpendicular.
  out_world_normal = mat3(view.model_to_world) * normal;
  gl_Position = view.model_to_clip * vec4(position, 1.0);
}
