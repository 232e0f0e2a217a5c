// Supersample resolve: the GPU layer passes render each view at `factor` x the sprite size; this turns
// factor x factor samples into one sprite pixel per layer, without ever blending geometry across a
// depth edge. Pure CPU, no GPU state. Rules and their reasons: docs/ENCODINGS.md, "Resolve".
#pragma once

#include <cstdint>

#include "prerender/layers/layer_images.h"

namespace relume::prerender {

// Smallest alpha of a covered pixel: one 8-bit code. Diffuse alpha is the sprite's coverage, and
// "diffuse coverage equals normal/offset coverage" is an invariant of every sprite we write, so a
// covered pixel whose samples are nearly (or fully) transparent must still keep alpha > 0 after
// 8-bit quantisation; otherwise the runtime would drop a pixel that the offset layer says is there.
inline constexpr float kMinCoveredAlpha = 1.0f / 255.0f;

// World pixels along the view direction within which samples count as one front surface: a depth
// edge separates surfaces by more, a plane sloped up to ~60 degrees against the view varies by less
// across one pixel.
inline constexpr double kFrontSurfaceDepth = 2.0;

// `samples`: four images of the same size, width and height multiples of `factor` (throws
// std::invalid_argument otherwise). Output pixel (x, y) gathers the samples (x*factor + i, y*factor + j),
// i, j in [0, factor); sample index = j*factor + i (row by row, top left first). A sample is covered
// when position.w > 0. For each output pixel:
//  - covered iff at least one sample is covered; then position.w = normal.w = material.w = 1 and
//    albedo alpha >= kMinCoveredAlpha. Uncovered pixels are 0 in every layer, exactly.
//  - "chosen" sample: of the front surface, the sample nearest the pixel centre. The front surface is
//    every covered sample within kFrontSurfaceDepth of the nearest one (largest
//    t = (x - y) cos(a)/sqrt(2) + z sin(a) for the view angle a), so a surface behind a depth edge is
//    never chosen, and a surface tilted toward the camera is not sampled at its lowest row (which
//    would shift every stored point by up to half a pixel). Ties go to the lowest index.
//  - position = the chosen sample's position, bit for bit (never a blend across a depth edge).
//  - material = the chosen sample's material (gloss/metallic of one real surface; averaging across a
//    metal/dielectric edge would invent a half-metal that exists nowhere in the model).
//  - normal = normalised mean of the covered samples' normals; if they cancel (length < 1e-6), the
//    chosen sample's normal; if that is degenerate too, the direction toward the camera.
//  - albedo: premultiplied mean over all n = factor^2 samples: rgb = sum(rgb*a)/sum(a) (straight
//    alpha again), alpha = sum(a)/n. If sum(a) = 0 on a covered pixel, rgb = the chosen sample's rgb.
// factor 1 is a copy: the only changes are the coverage rules above (w set to 1, alpha raised to
// kMinCoveredAlpha, uncovered texels zeroed), which well-formed input already satisfies, so such
// input comes back bit for bit.
ViewLayers resolve_supersampled(const ViewLayers& samples, uint32_t factor, double view_angle_deg);

}  // namespace relume::prerender
