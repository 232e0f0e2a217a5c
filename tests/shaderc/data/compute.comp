#version 460
#extension GL_EXT_nonuniform_qualifier : require

#ifndef WORKGROUP
#error WORKGROUP must be defined (-DWORKGROUP=64)
#endif

layout(local_size_x = WORKGROUP) in;

layout(set = 0, binding = 0) buffer Data {
  uint values[];
} data[];
layout(set = 0, binding = 1) uniform samplerBuffer input_texels;
layout(set = 0, binding = 2, r32f) uniform imageBuffer output_texels;

layout(push_constant) uniform Push {
  float scale;
} pc;

void main() {
  uint i = gl_GlobalInvocationID.x;
  float v = texelFetch(input_texels, int(i)).x * pc.scale;
  imageStore(output_texels, int(i), vec4(v));
  data[nonuniformEXT(i % 4)].values[i] = uint(v);
}
