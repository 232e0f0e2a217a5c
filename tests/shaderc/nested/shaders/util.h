// Reaches common/light.h indirectly, so c.comp depends on it too.
#include "common/light.h"

float doubled_light() {
  return 2.0 * light_scale();
}
