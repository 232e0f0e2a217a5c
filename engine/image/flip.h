// FLIP (Andersson et al., "FLIP: A Difference Evaluator for Alternating Images", HPG 2020), the
// low-dynamic-range version: a per-pixel error in [0, 1] for how visible the difference between two
// images is when one flips to the other on a screen. Written from the paper's description; what
// relume-bench's accuracy table reports beside the plain 8-bit errors.
//
// The two halves of the metric, per pixel:
//   colour:  both images filtered by the contrast sensitivity of the eye (achromatic, red-green and
//            blue-yellow, in the linear YCxCz opponent space), then the Hunt-adjusted HyAB distance in
//            L*a*b*, compressed (exponent 0.7) and remapped so that most of [0, 1] goes to small errors;
//   features: edges and points (first and second Gaussian derivatives of the luminance) that one image
//            has and the other lacks.
//   error = colour ^ (1 - features)
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

namespace relume {

struct FlipOptions {
  // Pixels per degree of visual angle: the paper's default, a 0.7 m wide 3840-pixel monitor seen from
  // 0.7 m (0.7 * 3840 / 0.7 * pi / 180).
  double pixels_per_degree = 67.0206;
};

struct FlipResult {
  std::vector<float> error;  // per pixel, rows top to bottom, in [0, 1]
  double mean = 0.0;
  double max = 0.0;
};

// reference, test: display-encoded sRGB in [0, 1] (values outside are clamped), width * height pixels,
// rows top to bottom. Throws std::invalid_argument when the sizes disagree.
FlipResult flip(uint32_t width, uint32_t height, std::span<const glm::dvec3> reference,
                std::span<const glm::dvec3> test, const FlipOptions& options = {});

// The reference's half of flip(), filtered once: each compare() filters only its test image, and gives
// what flip() gives for the same pair.
class FlipReference {
 public:
  FlipReference(uint32_t width, uint32_t height, std::span<const glm::dvec3> reference, const FlipOptions& options = {});
  ~FlipReference();
  FlipReference(FlipReference&&) noexcept;
  FlipReference& operator=(FlipReference&&) noexcept;
  FlipResult compare(std::span<const glm::dvec3> test) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace relume
