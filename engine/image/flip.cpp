// FLIP (LDR) from the paper's description; see flip.h. Every filter here is a sum of separable
// Gaussians (or their derivatives), so each is two 1D passes with edge pixels repeated.
#include "engine/image/flip.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <glm/common.hpp>

#include "relume/shading.h"

namespace relume {
namespace {

using Plane = std::vector<double>;

// The paper's constants.
constexpr double kColourExponent = 0.7;       // q_c
constexpr double kFeatureExponent = 0.5;      // q_f
constexpr double kRemapBreak = 0.4;           // p_c: the share of the largest error below which...
constexpr double kRemapTarget = 0.95;         // p_t: ...errors are spread over [0, p_t]
constexpr double kFeatureWidthDegrees = 0.082;  // w: the feature filters' sigma is w / 2 degrees

// Contrast sensitivity, per opponent channel: S(x) = sum of a sqrt(pi / b) exp(-pi^2 x^2 / b), x in
// degrees (a sum of Gaussians of variance b / (2 pi^2)).
struct CsfTerm {
  double a, b;
};
constexpr std::array<std::array<CsfTerm, 2>, 3> kCsf = {{
    {{{1.0, 0.0047}, {0.0, 1e-5}}},   // achromatic (Y)
    {{{1.0, 0.0053}, {0.0, 1e-5}}},   // red-green (Cx)
    {{{34.1, 0.04}, {13.5, 0.025}}},  // blue-yellow (Cz)
}};

// sRGB primaries, D65 white.
constexpr double kRgbToXyz[3][3] = {{0.4124564, 0.3575761, 0.1804375},
                                    {0.2126729, 0.7151522, 0.0721750},
                                    {0.0193339, 0.1191920, 0.9503041}};
constexpr double kXyzToRgb[3][3] = {{3.2404542, -1.5371385, -0.4985314},
                                    {-0.9692660, 1.8760108, 0.0415560},
                                    {0.0556434, -0.2040259, 1.0572252}};
constexpr glm::dvec3 kWhite{0.4124564 + 0.3575761 + 0.1804375, 1.0, 0.0193339 + 0.1191920 + 0.9503041};

glm::dvec3 multiply(const double m[3][3], const glm::dvec3& v) {
  return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
          m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
}

// The one sRGB curve (relume/shading.h), for inputs clamped to [0, 1]; NaN reads as 0.
double srgb_to_linear(double c) { return c > 0.0 ? shading::linear_from_srgb(std::min(c, 1.0)) : 0.0; }

// Linear RGB -> YCxCz (linear in XYZ, so filtering there is filtering light).
glm::dvec3 linear_to_ycxcz(const glm::dvec3& rgb) {
  const glm::dvec3 n = multiply(kRgbToXyz, rgb) / kWhite;
  return {116.0 * n.y - 16.0, 500.0 * (n.x - n.y), 200.0 * (n.y - n.z)};
}

glm::dvec3 ycxcz_to_linear(const glm::dvec3& ycc) {
  const double y = (ycc.x + 16.0) / 116.0;
  const glm::dvec3 n{ycc.y / 500.0 + y, y, y - ycc.z / 200.0};
  return multiply(kXyzToRgb, n * kWhite);
}

// Linear RGB in [0, 1] -> CIE L*a*b*, then the Hunt effect (chroma scaled by lightness / 100).
glm::dvec3 hunt_lab(const glm::dvec3& rgb) {
  const glm::dvec3 n = multiply(kRgbToXyz, rgb) / kWhite;
  constexpr double d = 6.0 / 29.0;
  auto f = [](double t) { return t > d * d * d ? std::cbrt(t) : t / (3.0 * d * d) + 4.0 / 29.0; };
  const double fx = f(n.x), fy = f(n.y), fz = f(n.z);
  const double l = 116.0 * fy - 16.0;
  return {l, 0.01 * l * 500.0 * (fx - fy), 0.01 * l * 200.0 * (fy - fz)};
}

double hyab(const glm::dvec3& p, const glm::dvec3& q) {
  return std::abs(p.x - q.x) + std::hypot(p.y - q.y, p.z - q.z);
}

// One separable pass pair: `row` along x, then `column` along y (both centred, odd length), edges repeated.
Plane convolve(const Plane& in, uint32_t w, uint32_t h, const std::vector<double>& row,
               const std::vector<double>& column) {
  const int rr = int(row.size() / 2), rc = int(column.size() / 2);
  Plane tmp(in.size()), out(in.size());
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      double s = 0.0;
      for (int k = -rr; k <= rr; ++k) {
        const int xx = std::clamp(int(x) + k, 0, int(w) - 1);
        s += row[size_t(k + rr)] * in[size_t(y) * w + size_t(xx)];
      }
      tmp[size_t(y) * w + x] = s;
    }
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      double s = 0.0;
      for (int k = -rc; k <= rc; ++k) {
        const int yy = std::clamp(int(y) + k, 0, int(h) - 1);
        s += column[size_t(k + rc)] * tmp[size_t(yy) * w + x];
      }
      out[size_t(y) * w + x] = s;
    }
  return out;
}

// Scales the positive weights to sum to 1 and the negative ones to -1 (the paper's normalisation of
// the feature filters, so a step of height 1 gives a response of 1).
void normalise_signed(std::vector<double>& k) {
  double pos = 0.0, neg = 0.0;
  for (double v : k) (v > 0.0 ? pos : neg) += v;
  for (double& v : k) v = v > 0.0 ? v / pos : (v < 0.0 ? v / -neg : 0.0);
}

struct Filters {
  std::array<std::vector<std::vector<double>>, 3> csf_1d;  // per channel: a 1D Gaussian per term
  std::array<std::vector<double>, 3> csf_weight;           // per channel and term: its 2D weight
  std::vector<double> gauss, edge, point;                  // the feature filters, 1D
};

Filters make_filters(double ppd) {
  Filters f;
  const double pi2 = std::numbers::pi * std::numbers::pi;
  double b_max = 0.0;
  for (const auto& channel : kCsf)
    for (const CsfTerm& t : channel)
      if (t.a != 0.0) b_max = std::max(b_max, t.b);
  const int radius = int(std::ceil(3.0 * std::sqrt(b_max / (2.0 * pi2)) * ppd));
  for (size_t c = 0; c < 3; ++c) {
    double total = 0.0;  // the 2D kernel's sum, to normalise it to 1
    for (const CsfTerm& t : kCsf[c]) {
      if (t.a == 0.0) continue;
      std::vector<double> g(size_t(2 * radius + 1));
      double s = 0.0;
      for (int i = -radius; i <= radius; ++i) {
        const double x = i / ppd;
        s += g[size_t(i + radius)] = std::exp(-pi2 * x * x / t.b);
      }
      const double weight = t.a * std::sqrt(std::numbers::pi / t.b);
      total += weight * s * s;
      f.csf_1d[c].push_back(std::move(g));
      f.csf_weight[c].push_back(weight);
    }
    for (double& w : f.csf_weight[c]) w /= total;
  }
  const double sigma = 0.5 * kFeatureWidthDegrees * ppd;
  const int fr = int(std::ceil(3.0 * sigma));
  double gs = 0.0;
  for (int i = -fr; i <= fr; ++i) {
    const double g = std::exp(-double(i * i) / (2.0 * sigma * sigma));
    f.gauss.push_back(g);
    f.edge.push_back(-double(i) * g);
    f.point.push_back((double(i * i) / (sigma * sigma) - 1.0) * g);
    gs += g;
  }
  for (double& g : f.gauss) g /= gs;
  normalise_signed(f.edge);
  normalise_signed(f.point);
  return f;
}

struct Prepared {
  std::array<Plane, 3> filtered;  // YCxCz after the contrast sensitivity filters
  Plane edge, point;              // feature magnitudes of the luminance
};

Prepared prepare(uint32_t w, uint32_t h, std::span<const glm::dvec3> srgb, const Filters& f) {
  const size_t n = size_t(w) * h;
  std::array<Plane, 3> ycc{Plane(n), Plane(n), Plane(n)};
  Plane luminance(n);
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec3 v = linear_to_ycxcz(
        {srgb_to_linear(srgb[i].x), srgb_to_linear(srgb[i].y), srgb_to_linear(srgb[i].z)});
    ycc[0][i] = v.x, ycc[1][i] = v.y, ycc[2][i] = v.z;
    luminance[i] = (v.x + 16.0) / 116.0;  // relative luminance Y, in [0, 1]
  }
  Prepared p;
  for (size_t c = 0; c < 3; ++c) {
    p.filtered[c].assign(n, 0.0);
    for (size_t t = 0; t < f.csf_1d[c].size(); ++t) {
      const Plane part = convolve(ycc[c], w, h, f.csf_1d[c][t], f.csf_1d[c][t]);
      for (size_t i = 0; i < n; ++i) p.filtered[c][i] += f.csf_weight[c][t] * part[i];
    }
  }
  const Plane ex = convolve(luminance, w, h, f.edge, f.gauss), ey = convolve(luminance, w, h, f.gauss, f.edge);
  const Plane px = convolve(luminance, w, h, f.point, f.gauss), py = convolve(luminance, w, h, f.gauss, f.point);
  p.edge.resize(n), p.point.resize(n);
  for (size_t i = 0; i < n; ++i) p.edge[i] = std::hypot(ex[i], ey[i]), p.point[i] = std::hypot(px[i], py[i]);
  return p;
}

}  // namespace

struct FlipReference::State {
  uint32_t width = 0, height = 0;
  Filters filters;
  Prepared reference;
};

FlipReference::FlipReference(uint32_t width, uint32_t height, std::span<const glm::dvec3> reference,
                             const FlipOptions& options)
    : state_(std::make_unique<State>()) {
  if (reference.size() != size_t(width) * height)
    throw std::invalid_argument("flip: both images must have width x height pixels");
  if (!(options.pixels_per_degree > 0.0) || !std::isfinite(options.pixels_per_degree))
    throw std::invalid_argument("flip: pixels_per_degree must be > 0");
  state_->width = width, state_->height = height;
  if (reference.empty()) return;
  state_->filters = make_filters(options.pixels_per_degree);
  state_->reference = prepare(width, height, reference, state_->filters);
}

FlipReference::~FlipReference() = default;
FlipReference::FlipReference(FlipReference&&) noexcept = default;
FlipReference& FlipReference::operator=(FlipReference&&) noexcept = default;

FlipResult FlipReference::compare(std::span<const glm::dvec3> test) const {
  const size_t n = size_t(state_->width) * state_->height;
  if (test.size() != n) throw std::invalid_argument("flip: both images must have width x height pixels");
  FlipResult r;
  r.error.resize(n);
  if (n == 0) return r;
  const Prepared& a = state_->reference;
  const Prepared b = prepare(state_->width, state_->height, test, state_->filters);
  // The largest colour difference there is (green against blue), compressed as every error is.
  const double c_max = std::pow(hyab(hunt_lab({0.0, 1.0, 0.0}), hunt_lab({0.0, 0.0, 1.0})), kColourExponent);
  const double c_break = kRemapBreak * c_max;
  double sum = 0.0;
  for (size_t i = 0; i < n; ++i) {
    auto colour = [&](const Prepared& p) {
      const glm::dvec3 rgb = ycxcz_to_linear({p.filtered[0][i], p.filtered[1][i], p.filtered[2][i]});
      return hunt_lab(glm::clamp(rgb, glm::dvec3(0.0), glm::dvec3(1.0)));
    };
    const double d = std::pow(hyab(colour(a), colour(b)), kColourExponent);
    const double colour_error = d < c_break ? d * kRemapTarget / c_break
                                            : kRemapTarget + (d - c_break) / (c_max - c_break) * (1.0 - kRemapTarget);
    const double feature = std::max(std::abs(a.edge[i] - b.edge[i]), std::abs(a.point[i] - b.point[i]));
    const double feature_error = std::pow(std::min(feature / std::numbers::sqrt2, 1.0), kFeatureExponent);
    // (No colour difference is no error, whatever the features: pow(0, 0) would say 1.)
    const double e = colour_error > 0.0 ? std::clamp(std::pow(colour_error, 1.0 - feature_error), 0.0, 1.0) : 0.0;
    r.error[i] = float(e);
    sum += e;
    r.max = std::max(r.max, e);
  }
  r.mean = sum / double(n);
  return r;
}

FlipResult flip(uint32_t width, uint32_t height, std::span<const glm::dvec3> reference,
                std::span<const glm::dvec3> test, const FlipOptions& options) {
  return FlipReference(width, height, reference, options).compare(test);
}

}  // namespace relume
