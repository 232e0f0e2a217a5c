#version 450

layout(location = 0) out vec2 out_uv;

void main() {
  // One triangle that covers the screen; uv (0,0) is the top-left pixel.
  out_uv = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
  gl_Position = vec4(out_uv * 2.0 - 1.0, 0.0, 1.0);
}
