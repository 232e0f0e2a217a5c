// FLIP (engine/image/flip.h) against values worked out by hand from the paper's formulas (flat
// images, where the filters change nothing and only the colour half counts), and its properties:
// zero for identical images, symmetric, growing with the difference, local to where images differ.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "engine/image/flip.h"

namespace relume {
namespace {

constexpr uint32_t kSize = 48;

std::vector<glm::dvec3> flat(double v) { return std::vector<glm::dvec3>(kSize * kSize, glm::dvec3(v)); }

std::vector<glm::dvec3> noisy(double amplitude, uint64_t seed) {
  std::vector<glm::dvec3> image = flat(0.5);
  uint64_t state = seed;
  for (glm::dvec3& p : image)
    for (int c = 0; c < 3; ++c) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      p[c] += amplitude * (double(state >> 11) / double(1ull << 53) - 0.5);
    }
  return image;
}

TEST(Flip, IdenticalImagesHaveNoError) {
  const std::vector<glm::dvec3> a = noisy(0.6, 7);
  const FlipResult r = flip(kSize, kSize, a, a);
  EXPECT_EQ(r.max, 0.0);
  EXPECT_EQ(r.mean, 0.0);
  ASSERT_EQ(r.error.size(), size_t(kSize) * kSize);
}

// Flat images: the contrast filters keep a flat image as it is and there are no features, so every
// pixel's error is the remapped colour term alone. By hand (sRGB -> linear -> XYZ, D65 -> L*a*b*, Hunt,
// HyAB, ^0.7; c_max = HyAB(green, blue)^0.7 = 41.2755; below 0.4 c_max scaled to 0.95, above it into
// [0.95, 1]): black/white HyAB 100 -> 0.967381; grey 0.5/0.6 -> 0.285017; one 8-bit step at 0.5 -> 0.029870.
TEST(Flip, FlatImagesGiveTheColourTermWorkedOutByHand) {
  struct Case {
    double a, b, expected;
  };
  for (const Case& c : {Case{0.0, 1.0, 0.9673805}, Case{0.5, 0.6, 0.2850172}, Case{0.5, 0.5 + 1.0 / 255.0, 0.0298703}}) {
    const FlipResult r = flip(kSize, kSize, flat(c.a), flat(c.b));
    EXPECT_NEAR(r.mean, c.expected, 1e-5) << c.a << " against " << c.b;
    EXPECT_NEAR(r.max, c.expected, 1e-5) << c.a << " against " << c.b;
  }
}

TEST(Flip, IsSymmetricAndGrowsWithTheDifference) {
  const std::vector<glm::dvec3> reference = noisy(0.2, 1);
  double previous = 0.0;
  for (double amplitude : {0.02, 0.08, 0.3}) {
    std::vector<glm::dvec3> test = reference;
    const std::vector<glm::dvec3> noise = noisy(amplitude, 99);
    for (size_t i = 0; i < test.size(); ++i) test[i] += noise[i] - glm::dvec3(0.5);
    const FlipResult ab = flip(kSize, kSize, reference, test), ba = flip(kSize, kSize, test, reference);
    EXPECT_NEAR(ab.mean, ba.mean, 1e-12) << amplitude;
    EXPECT_GT(ab.mean, previous) << "noise of amplitude " << amplitude;
    previous = ab.mean;
  }
}

// A small square present in one image only: the error sits at the square (its edges and its colour) and
// falls to nothing beyond the filters' reach; the features raise it above the colour term alone.
TEST(Flip, ErrorIsLocalAndFeaturesCount) {
  std::vector<glm::dvec3> a = flat(0.2), b = a;
  for (uint32_t y = 20; y < 26; ++y)
    for (uint32_t x = 20; x < 26; ++x) b[y * kSize + x] = glm::dvec3(0.8);
  const FlipResult r = flip(kSize, kSize, a, b);
  const float inside = r.error[23 * kSize + 23], far = r.error[2 * kSize + 2];
  EXPECT_EQ(far, 0.0f) << "beyond the filters' radius nothing differs";
  EXPECT_GT(inside, 0.3f);
  EXPECT_NEAR(r.max, *std::max_element(r.error.begin(), r.error.end()), 1e-7);
  // The same colour change spread over a whole flat image has no features: the square's edge pixels
  // score higher than the flat colour term of 0.2 against 0.8.
  const FlipResult whole = flip(kSize, kSize, flat(0.2), flat(0.8));
  std::printf("square: centre %.4f, corner %.4f, max %.4f, far %.4f; whole image %.4f\n", inside,
              r.error[20 * kSize + 20], r.max, far, whole.mean);
  EXPECT_GT(r.error[20 * kSize + 20], whole.mean * 0.5);
  EXPECT_GT(r.max, whole.mean) << "edges and points add to the colour term";
}

// One reference filtered once, compared with several images: each result is flip()'s for that pair.
TEST(Flip, AReusedReferenceGivesWhatFlipGives) {
  const std::vector<glm::dvec3> reference = noisy(0.2, 3);
  const FlipReference once(kSize, kSize, reference);
  for (double amplitude : {0.0, 0.05, 0.4}) {
    const std::vector<glm::dvec3> test = noisy(amplitude, 11);
    const FlipResult a = once.compare(test), b = flip(kSize, kSize, reference, test);
    EXPECT_EQ(a.error, b.error) << amplitude;
    EXPECT_EQ(a.mean, b.mean) << amplitude;
  }
  EXPECT_THROW(once.compare(std::vector<glm::dvec3>(5)), std::invalid_argument);
}

TEST(Flip, RefusesMismatchedSizesAndTakesNanAsBlack) {
  EXPECT_THROW(flip(kSize, kSize, flat(0.1), std::vector<glm::dvec3>(3)), std::invalid_argument);
  EXPECT_THROW(flip(kSize, kSize, flat(0.1), flat(0.1), {.pixels_per_degree = 0.0}), std::invalid_argument);
  const FlipResult r = flip(kSize, kSize, flat(std::nan("")), flat(0.0));
  EXPECT_EQ(r.max, 0.0);
}

}  // namespace
}  // namespace relume
