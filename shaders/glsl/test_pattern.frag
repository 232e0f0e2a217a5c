#version 450
#extension GL_GOOGLE_include_directive : require
#include "relume/push/test_pattern.h"

// A test card: colour bars on top, a grey ramp, then a checkerboard with a moving diagonal band.
// Everything is a function of the pixel position, so the image is exact and reproducible.
layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 out_color;

void main() {
  vec2 extent = push.extent_time.xy;
  vec2 pixel = floor(in_uv * extent);
  float time = push.extent_time.z;
  vec3 color;
  if (in_uv.y < 0.5) {
    const vec3 bars[8] = vec3[](vec3(1, 1, 1), vec3(1, 1, 0), vec3(0, 1, 1), vec3(0, 1, 0),
                                vec3(1, 0, 1), vec3(1, 0, 0), vec3(0, 0, 1), vec3(0, 0, 0));
    color = bars[min(int(in_uv.x * 8.0), 7)] * 0.75;
  } else if (in_uv.y < 0.625) {
    color = vec3(floor(in_uv.x * 16.0) / 15.0);
  } else {
    bool odd = (int(pixel.x / 16.0) + int(pixel.y / 16.0)) % 2 == 1;
    color = odd ? vec3(0.9) : vec3(0.1);
    float band = fract((pixel.x + pixel.y) / extent.x * 0.5 - time * 0.25);
    if (band < 0.05) color = vec3(1.0, 0.5, 0.0);
  }
  out_color = vec4(color, 1.0);
}
