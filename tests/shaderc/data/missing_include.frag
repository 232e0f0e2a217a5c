#version 450

#include "nope/does_not_exist.h"

layout(location = 0) out vec4 color;

void main() {
  color = vec4(1.0);
}
