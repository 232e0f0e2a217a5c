#ifndef LIGHT_H
#define LIGHT_H
float light_scale() {
  return 0.5;
}
#endif
