#version 450
#include "util.h"

layout(local_size_x = 1) in;
layout(binding = 0) buffer Out {
  float value;
} result;

void main() {
  result.value = doubled_light();
}
