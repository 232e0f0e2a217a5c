#version 450
// Includes nothing: touching common/light.h must not rebuild it.
void main() {
  gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}
