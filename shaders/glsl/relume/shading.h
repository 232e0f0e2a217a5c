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

// Tone maps take x in [0, kToneMapInputMax]: both are within 1e-6 of their limits there (the same
// 8-bit code as any larger x), and ACES' x * x stays finite in float (past about 1.8e19 it overflowed
// and inf / inf gave NaN: black where the light was brightest). Exposure is read as at most
// kMaxExposure, so exposure x linear stays ordered (never inf x 0). Results may exceed 1 only for the
// unclamped forms; callers saturate.
#define RELUME_TONE_MAP_INPUT_MAX 1.0e6
#define RELUME_MAX_EXPOSURE 1.0e30
// A point or spot light nearer than this to a surface point (world px) has no usable direction there:
// it adds nothing (a light exactly at the point has none at all). Above float32's error in
// camera-relative positions (~2e-4 px across a 2048 px screen), so the GPU and the double reference
// agree on which side of it a light is; below any layer encoding's position step.
#define RELUME_MIN_LIGHT_DISTANCE 1.0e-3
RELUME_FN tone_map_reinhard(real x) { return x / (real(1.0) + x); }
// Narkowicz 2015's fit of the ACES RRT + ODT.
RELUME_FN tone_map_aces_fitted(real x) {
  return x * (real(2.51) * x + real(0.03)) / (x * (real(2.43) * x + real(0.59)) + real(0.14));
}

// Blinn-Phong exponent of a gloss value in [0, 1]: 2 (matte) to kShininessMax = 2^11 = 2048 (mirror-like).
#define RELUME_SHININESS_OCTAVES 10.0
RELUME_FN shininess_of_gloss(real gloss) { return RELUME_EXP2(real(1.0) + real(RELUME_SHININESS_OCTAVES) * gloss); }

#ifdef __cplusplus
inline constexpr double kToneMapInputMax = RELUME_TONE_MAP_INPUT_MAX;
inline constexpr double kMaxExposure = RELUME_MAX_EXPOSURE;
inline constexpr double kMinLightDistance = RELUME_MIN_LIGHT_DISTANCE;
#undef RELUME_TONE_MAP_INPUT_MAX
#undef RELUME_MAX_EXPOSURE
#undef RELUME_MIN_LIGHT_DISTANCE
#endif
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
