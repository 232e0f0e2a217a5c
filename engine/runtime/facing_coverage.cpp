#include "engine/runtime/facing_coverage.h"

#include <algorithm>
#include <array>
#include <limits>

#include <glm/geometric.hpp>

namespace relume::runtime {

std::vector<glm::dvec2> clip_convex(const std::vector<glm::dvec2>& poly, glm::dvec2 n, double d) {
  std::vector<glm::dvec2> out;
  for (size_t i = 0; i < poly.size(); ++i) {
    const glm::dvec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    const double da = glm::dot(n, a) - d, db = glm::dot(n, b) - d;
    if (da <= 0.0) out.push_back(a);
    if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

namespace {

std::vector<glm::dvec2> hull_of_rows(const FacingCoverage& c) {
  constexpr std::array<glm::dvec2, 8> kDirections = {glm::dvec2(1, 0), {0, 1},  {1, 1}, {1, -1},
                                                     {1, 2},            {1, -2}, {2, 1}, {2, -1}};
  std::array<double, 8> lo, hi;
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (uint32_t y = 0; y < c.height; ++y) {
    if (c.opaque_x0[y] >= c.opaque_x1[y]) continue;
    // A row's opaque texels lie within its span's four corners.
    const glm::dvec2 corners[4] = {{c.opaque_x0[y], y}, {c.opaque_x0[y], y + 1}, {c.opaque_x1[y], y},
                                   {c.opaque_x1[y], y + 1}};
    for (size_t i = 0; i < kDirections.size(); ++i)
      for (const glm::dvec2& p : corners) {
        const double t = glm::dot(kDirections[i], p);
        lo[i] = std::min(lo[i], t), hi[i] = std::max(hi[i], t);
      }
  }
  std::vector<glm::dvec2> poly = {{0, 0}, {c.width, 0}, {c.width, c.height}, {0, c.height}};
  for (size_t i = 0; i < kDirections.size() && poly.size() >= 3; ++i) {
    poly = clip_convex(poly, kDirections[i], hi[i]);
    poly = clip_convex(poly, -kDirections[i], -lo[i]);
  }
  // Drop vertices that (nearly) coincide: clipping through a corner repeats it.
  std::vector<glm::dvec2> out;
  for (const glm::dvec2& p : poly)
    if (out.empty() || glm::length(p - out.back()) > 1e-9) out.push_back(p);
  while (out.size() > 1 && glm::length(out.front() - out.back()) <= 1e-9) out.pop_back();
  return out.size() >= 3 ? out : std::vector<glm::dvec2>{};
}

}  // namespace

FacingCoverage facing_coverage(const CpuImage& color) {
  FacingCoverage c;
  c.width = color.width, c.height = color.height;
  c.opaque_x0.assign(c.height, c.width);
  c.opaque_x1.assign(c.height, 0);
  c.words_per_row = (c.width / kCoverageColumns + 64) / 64;
  c.translucent.assign(size_t(c.words_per_row) * c.height, 0);
  for (uint32_t y = 0; y < c.height; ++y)
    for (uint32_t x = 0; x < c.width; ++x) {
      const uint8_t a = color.u8(x, y, 3);
      if (a == 255) {
        c.opaque_x0[y] = std::min(c.opaque_x0[y], x), c.opaque_x1[y] = std::max(c.opaque_x1[y], x + 1);
        c.any_opaque = true;
      } else if (a > 0) {
        const uint32_t b = x / kCoverageColumns;
        c.translucent[size_t(y) * c.words_per_row + b / 64] |= uint64_t(1) << (b % 64);
        c.any_translucent = true;
      }
    }
  if (c.any_opaque) c.opaque_hull = hull_of_rows(c);
  return c;
}

void translucent_runs(const FacingCoverage& c, uint32_t row0, uint32_t row1, std::vector<TexelSpan>& out) {
  out.clear();
  const uint32_t blocks = (c.width + kCoverageColumns - 1) / kCoverageColumns;
  auto set = [&](uint32_t b) {
    for (uint32_t y = row0; y < std::min(row1, c.height); ++y)
      if (c.translucent[size_t(y) * c.words_per_row + b / 64] >> (b % 64) & 1) return true;
    return false;
  };
  for (uint32_t b = 0; b < blocks;) {
    if (!set(b)) {
      ++b;
      continue;
    }
    const uint32_t start = b;
    while (b < blocks && set(b)) ++b;
    out.push_back({start * kCoverageColumns, std::min(b * kCoverageColumns, c.width)});
  }
}

}  // namespace relume::runtime
