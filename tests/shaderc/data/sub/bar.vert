#version 450
// Named sub/bar.vert -> C++ name sub_bar_vert; the include climbs out of its folder.
#include "../common/constants.h"

layout(location = 0) in vec2 position;

void main() {
  gl_Position = vec4(position * INV_PI, 0.0, 1.0);
}
