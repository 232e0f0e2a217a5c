#ifndef CONSTANTS_H
#define CONSTANTS_H
const float INV_PI = 0.31830988618;
#endif
