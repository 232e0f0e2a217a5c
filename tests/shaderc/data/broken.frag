#version 450

layout(location = 0) out vec4 color;

void main() {
  vec4 c = vec4(1.0);
  color = c * undefined_thing;
}
