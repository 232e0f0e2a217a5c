// Formulas shared by C++ and GLSL, so that each has one home: the sRGB transfer functions, the tone
// maps and the gloss-to-shininess mapping. C++ evaluates them in double (engine/lighting/reference.cpp,
// engine/sprite/encoding.cpp: the reference the GPU is tested against), GLSL in float (lighting.glsl,
// text_overlay.frag). Inputs are not clamped here; callers state their domain.
#ifndef RELUME_SHADING_H
#define RELUME_SHADING_H

#ifdef __cplusplus
#include <cmath>
namespace relume::shading {
using real = double;
#define RELUME_FN inline real
#define RELUME_POW std::pow
#define RELUME_EXP2 std::exp2
#else
#define real float
#define RELUME_FN real
#define RELUME_POW pow
#define RELUME_EXP2 exp2
#endif

// IEC 61966-2-1 sRGB, for x in [0, 1].
RELUME_FN srgb_from_linear(real x) {
  return x <= real(0.0031308) ? real(12.92) * x : real(1.055) * RELUME_POW(x, real(1.0) / real(2.4)) - real(0.055);
}
RELUME_FN linear_from_srgb(real x) {
  return x <= real(0.04045) ? x / real(12.92) : RELUME_POW((x + real(0.055)) / real(1.055), real(2.4));
}

// Tone maps for x >= 0 (results may exceed 1 only for the unclamped forms; callers saturate).
RELUME_FN tone_map_reinhard(real x) { return x / (real(1.0) + x); }
// Narkowicz 2015's fit of the ACES RRT + ODT.
RELUME_FN tone_map_aces_fitted(real x) {
  return x * (real(2.51) * x + real(0.03)) / (x * (real(2.43) * x + real(0.59)) + real(0.14));
}

// Blinn-Phong exponent of a gloss value in [0, 1]: 2 (matte) to kShininessMax = 2^11 = 2048 (mirror-like).
#define RELUME_SHININESS_OCTAVES 10.0
RELUME_FN shininess_of_gloss(real gloss) { return RELUME_EXP2(real(1.0) + real(RELUME_SHININESS_OCTAVES) * gloss); }

#undef RELUME_FN
#undef RELUME_SHININESS_OCTAVES
#undef RELUME_POW
#undef RELUME_EXP2
#ifdef __cplusplus
inline constexpr double kShininessMax = 2048.0;  // shininess_of_gloss(1)
}  // namespace relume::shading
#else
#undef real
#endif

#endif
