#version 450
#extension GL_GOOGLE_include_directive : require
#include "relume/push/textured_quad.h"

layout(set = kSetPage, binding = kBindingPageColor) uniform sampler2D page_color;

layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 out_color;

void main() {
  out_color = texture(page_color, in_uv) * push.tint;
}
