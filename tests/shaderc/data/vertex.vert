#version 450

layout(set = 0, binding = 0) uniform Bones {
  mat4 m[16];
} bones[3];

// mat4 + vec4 + uvec4 + float = 64 + 16 + 16 + 4 = 100 bytes
layout(push_constant) uniform Push {
  mat4 mvp;
  vec4 color;
  uvec4 ids;
  float t;
} pc;

layout(location = 0) in vec3 position;
layout(location = 0) out vec4 out_color;

void main() {
  gl_Position = pc.mvp * bones[pc.ids.x].m[pc.ids.y] * vec4(position, 1.0);
  out_color = pc.color * pc.t;
}
