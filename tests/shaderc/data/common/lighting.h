#ifndef LIGHTING_H
#define LIGHTING_H
// Found relative to this file's folder, not via an include dir.
#include "constants.h"

vec3 lambert(vec3 n, vec3 l) {
  return vec3(max(dot(n, l), 0.0) * INV_PI);
}
#endif
