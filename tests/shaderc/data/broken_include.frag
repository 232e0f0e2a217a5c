#version 450

#include "bad/broken.h"

layout(location = 0) out vec4 color;

void main() {
  color = vec4(broken_helper());
}
