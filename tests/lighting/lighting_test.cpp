// The lighting reference against hand-computed values, and the tile binning against brute force.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "relume/error.h"
#include "engine/lighting/light_binning.h"
#include "engine/lighting/lights.h"
#include "engine/lighting/reference.h"
#include "engine/view/dimetric.h"

using namespace relume::lighting;

namespace {

constexpr double kEps = 1e-6;  // light colours are floats: hand values match them to ~1e-7

Options paper_options() { return Options{}; }

void expect_near3(const glm::dvec3& got, const glm::dvec3& want, double eps = kEps) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], eps) << "channel " << c;
}

PointLight point(glm::dvec3 pos, Falloff f, float k, float range = 0.0f) {
  PointLight p;
  p.position = pos;
  p.falloff = f;
  p.k = k;
  p.range = range;
  return p;
}

}  // namespace

// ---------------------------------------------------------------- the paper's formula, by hand

TEST(PaperModel, AmbientPlusDirectional) {
  LightSet ls;
  ls.ambient.colour = {0.1f, 0.2f, 0.3f};
  DirectionalLight d;
  d.toward = {1.0, 0.0, 1.0};  // not unit: 45 degrees from the normal, N.L = 1/sqrt(2)
  d.colour = {1.0f, 0.5f, 0.25f};
  d.intensity = 0.8f;
  ls.directional.push_back(d);
  Surface s;
  s.albedo = {0.8, 0.5, 0.2};
  Shaded r = shade(s, ls, paper_options());
  const double nl = 0.70710678118654752;
  glm::dvec3 want{0.1 * 0.8 + 0.8 * 0.8 * 1.0 * nl, 0.2 * 0.5 + 0.5 * 0.8 * 0.5 * nl,
                  0.3 * 0.2 + 0.2 * 0.8 * 0.25 * nl};
  expect_near3(r.linear, want);
  expect_near3(r.display, want * 255.0, 255.0 * kEps);
  expect_near3(r.specular, glm::dvec3(0.0), 0.0);
}

TEST(PaperModel, PointLightLinearFalloff) {
  LightSet ls;
  // 100 px away along (0, 0.6, 0.8): N.L = 0.8, al = 1/(1 + 0.01*100) = 0.5.
  ls.point.push_back(point({10.0, 60.0 + 20.0, 80.0 - 5.0}, Falloff::paper_linear, 0.01f));
  ls.point[0].colour = {1.0f, 0.5f, 0.0f};
  Surface s;
  s.position = {10.0, 20.0, -5.0};
  s.albedo = {0.5, 1.0, 1.0};
  Shaded r = shade(s, ls, paper_options());
  expect_near3(r.linear, {0.5 * 0.5 * 1.0 * 0.8, 0.5 * 1.0 * 0.5 * 0.8, 0.0});
}

TEST(PaperModel, PointLightSquaredFalloff) {
  LightSet ls;
  ls.point.push_back(point({0.0, 60.0, 80.0}, Falloff::paper_squared, 0.02f));
  ls.point[0].intensity = 2.0f;
  Surface s;
  s.albedo = {0.25, 0.5, 0.75};
  Shaded r = shade(s, ls, paper_options());
  // al = (1/(1 + 0.02*100/128))^2 = (128/130)^2; id = 2; N.L = 0.8.
  double al = (128.0 / 130.0) * (128.0 / 130.0);
  expect_near3(r.linear, glm::dvec3(0.25, 0.5, 0.75) * (al * 2.0 * 0.8));
}

TEST(PaperModel, InverseSquareWindowed) {
  LightSet ls;
  ls.point.push_back(point({0.0, 0.0, 100.0}, Falloff::inverse_square, 0.001f, 200.0f));
  Surface s;
  Shaded r = shade(s, ls, paper_options());
  // 1/(1 + 0.001*100^2) * (1 - (100/200)^4)^2 = (1/11) * (15/16)^2; N.L = 1.
  double al = (1.0 / 11.0) * (15.0 / 16.0) * (15.0 / 16.0);
  expect_near3(r.linear, glm::dvec3(al), 1e-7);  // k = 0.001f is not exact in float
  // At and beyond the range: exactly nothing.
  ls.point[0].position = {0.0, 0.0, 200.0};
  EXPECT_EQ(shade(s, ls, paper_options()).linear, glm::dvec3(0.0));
  ls.point[0].position = {0.0, 0.0, 250.0};
  EXPECT_EQ(shade(s, ls, paper_options()).linear, glm::dvec3(0.0));
  // Without a window: 1/(1 + k d^2) alone.
  ls.point[0].range = 0.0f;
  ls.point[0].position = {0.0, 0.0, 300.0};
  expect_near3(shade(s, ls, paper_options()).linear, glm::dvec3(1.0 / 91.0), 1e-7);
}

TEST(PaperModel, SpotLightCone) {
  LightSet ls;
  SpotLight sp;
  sp.light = point({0.0, 0.0, 100.0}, Falloff::paper_linear, 0.0f);  // no falloff: isolate the cone
  sp.direction = {0.0, 0.0, -1.0};
  sp.inner_deg = 10.0f;
  sp.outer_deg = 30.0f;
  ls.spot.push_back(sp);
  const double deg = M_PI / 180.0;
  auto at_angle = [&](double angle_deg) {
    Surface s;
    s.position = {100.0 * std::tan(angle_deg * deg), 0.0, 0.0};
    s.normal = glm::normalize(sp.light.position - s.position);  // N.L = 1
    return shade(s, ls, paper_options()).linear.r;
  };
  EXPECT_NEAR(at_angle(0.0), 1.0, 1e-12);
  EXPECT_NEAR(at_angle(9.0), 1.0, 1e-12);
  EXPECT_EQ(at_angle(31.0), 0.0);
  double t = (std::cos(20.0 * deg) - std::cos(30.0 * deg)) / (std::cos(10.0 * deg) - std::cos(30.0 * deg));
  EXPECT_NEAR(at_angle(20.0), t * t * (3.0 - 2.0 * t), 1e-6);
  // Monotonic from the axis outward.
  for (double a = 0.0; a < 35.0; a += 0.5) EXPECT_GE(at_angle(a) + 1e-12, at_angle(a + 0.5)) << a;
}

TEST(PaperModel, NegativeNDotLAddsNothingAndOutputClamps) {
  LightSet ls;
  ls.ambient.colour = {0.2f, 0.2f, 0.2f};
  DirectionalLight below;
  below.toward = {0.0, 0.3, -1.0};
  below.intensity = 100.0f;
  ls.directional.push_back(below);
  ls.point.push_back(point({0.0, 0.0, -50.0}, Falloff::paper_linear, 0.01f));  // under the surface
  Surface s;
  s.albedo = {0.5, 0.5, 0.5};
  expect_near3(shade(s, ls, paper_options()).linear, glm::dvec3(0.1));
  // Grazing light: exactly 0 as well.
  ls.directional[0].toward = {1.0, 0.0, 0.0};
  expect_near3(shade(s, ls, paper_options()).linear, glm::dvec3(0.1));
  // Overexposed: linear keeps the sum, the display clamps like GL fixed output.
  ls.directional[0].toward = {0.0, 0.0, 1.0};
  Shaded r = shade(s, ls, paper_options());
  EXPECT_GT(r.linear.r, 1.0);
  expect_near3(r.display, glm::dvec3(255.0), 0.0);
}

TEST(PaperModel, DirectionalLightIgnoresPosition) {
  LightSet ls;
  DirectionalLight d;
  d.toward = {0.3, -0.5, 0.8};
  d.colour = {0.9f, 0.7f, 0.4f};
  ls.directional.push_back(d);
  Surface s;
  s.normal = glm::normalize(glm::dvec3(0.2, -0.1, 1.0));
  s.albedo = {0.6, 0.6, 0.6};
  glm::dvec3 first = shade(s, ls, paper_options()).linear;
  for (glm::dvec3 p : {glm::dvec3(1e6, -3e5, 20.0), glm::dvec3(-500.0, 7.0, -900.0), glm::dvec3(0.5)}) {
    s.position = p;
    EXPECT_EQ(shade(s, ls, paper_options()).linear, first);
  }
}

// ---------------------------------------------------------------- extended mode

TEST(Extended, ViewDirectionIsTheDimetricCameraAxis) {
  for (double a : {0.0, 30.0, 45.0, 60.0, 90.0}) {
    glm::dvec3 v = view_direction(a);
    EXPECT_NEAR(glm::length(v), 1.0, 1e-15);
    // Along the view axis a point projects onto the origin and moves straight toward the camera.
    glm::dvec2 p = relume::view::project(a, v);
    EXPECT_NEAR(p.x, 0.0, 1e-15);
    EXPECT_NEAR(p.y, 0.0, 1e-15);
    EXPECT_NEAR(relume::view::toward_camera(a, v), 1.0, 1e-15);
  }
  // 30 degrees: looking from +X/-Y down at 30 degrees (docs/CONVENTIONS.md).
  double c = std::cos(M_PI / 6.0) / std::sqrt(2.0);
  expect_near3(view_direction(30.0), {c, -c, 0.5}, 1e-15);
}

TEST(Extended, SpecularOnlyForGlossyPixels) {
  Options o;
  o.mode = Mode::extended;
  LightSet ls;
  DirectionalLight d;
  d.toward = view_direction(o.view_angle_deg);
  ls.directional.push_back(d);
  Surface s;
  s.normal = view_direction(o.view_angle_deg);
  s.albedo = {0.5, 0.5, 0.5};
  EXPECT_EQ(shade(s, ls, o).specular, glm::dvec3(0.0));
  s.gloss = 0.5;
  EXPECT_GT(shade(s, ls, o).specular.r, 0.0);
  // Paper mode never has specular, whatever the gloss.
  EXPECT_EQ(shade(s, ls, paper_options()).specular, glm::dvec3(0.0));
  // Metallic tints the highlight with the albedo; dielectric highlight is the 4% grey.
  s.albedo = {1.0, 0.5, 0.25};
  Shaded dielectric = shade(s, ls, o);
  EXPECT_NEAR(dielectric.specular.r, dielectric.specular.b, 1e-15);
  s.metallic = 1.0;
  Shaded metal = shade(s, ls, o);
  EXPECT_NEAR(metal.specular.g / metal.specular.r, 0.5, 1e-12);
  EXPECT_NEAR(metal.linear.r, metal.specular.r, 1e-15);  // a full metal has no diffuse
}

TEST(Extended, SpecularPeaksAtTheMirrorOfTheRealViewDirection) {
  Options o;
  o.mode = Mode::extended;
  o.view_angle_deg = 30.0;
  const glm::dvec3 v = view_direction(o.view_angle_deg);
  Surface s;
  s.normal = glm::normalize(glm::dvec3(0.3, 0.1, 1.0));
  s.gloss =
      1.0;  // shininess 2048 (shading::kShininessMax): the N.L factor shifts the peak by far less than the probes below
  const glm::dvec3 n = s.normal;
  const glm::dvec3 mirror = 2.0 * glm::dot(n, v) * n - v;
  auto spec = [&](glm::dvec3 toward) {
    LightSet ls;
    DirectionalLight d;
    d.toward = toward;
    ls.directional.push_back(d);
    return shade(s, ls, o).specular.g;
  };
  double peak = spec(mirror);
  EXPECT_GT(peak, 1.0);
  // Any 1-degree tilt of the light away from the mirror direction lowers the highlight; 5 degrees
  // (2.5 degrees of the half vector) leaves less than half of it.
  glm::dvec3 a = glm::normalize(glm::cross(mirror, glm::dvec3(0.0, 0.0, 1.0)));
  glm::dvec3 b = glm::cross(mirror, a);
  for (glm::dvec3 off : {a, -a, b, -b, glm::normalize(a + b), glm::normalize(a - b)}) {
    EXPECT_LT(spec(mirror + std::tan(M_PI / 180.0) * off), peak);
    EXPECT_LT(spec(mirror + std::tan(5.0 * M_PI / 180.0) * off), 0.5 * peak);
  }
  // A renderer that assumed a camera straight overhead would put the highlight elsewhere.
  glm::dvec3 naive_mirror = 2.0 * n.z * n - glm::dvec3(0.0, 0.0, 1.0);
  EXPECT_LT(spec(naive_mirror), 1e-6 * peak);
}

TEST(Extended, ToneMapsAreMonotonicAndBounded) {
  for (ToneMap op : {ToneMap::clamp, ToneMap::reinhard, ToneMap::aces_fitted}) {
    double prev = tone_map(op, 0.0);
    EXPECT_NEAR(prev, 0.0, 1e-15);
    for (double x = 1e-6; x < 1e4; x *= 1.01) {
      double y = tone_map(op, x);
      EXPECT_GE(y, prev) << x;
      EXPECT_LE(y, 1.0);
      prev = y;
    }
  }
  EXPECT_NEAR(tone_map(ToneMap::reinhard, 1.0), 0.5, 1e-15);
  for (double x = 0.0; x <= 1.0; x += 0.01) EXPECT_NEAR(srgb_decode(srgb_encode(x)), x, 1e-12);
}

TEST(Extended, ExposureScalesLinearLight) {
  Options o;
  o.mode = Mode::extended;
  LightSet ls;
  DirectionalLight d;
  d.intensity = 0.7f;
  ls.directional.push_back(d);
  Surface s;
  s.albedo = {0.3, 0.6, 0.9};
  Shaded base = shade(s, ls, o);
  o.exposure = 2.0;
  Shaded exposed = shade(s, ls, o);
  expect_near3(exposed.linear, base.linear, 0.0);  // exposure acts after the linear sum
  ls.directional[0].intensity = 1.4f;
  o.exposure = 1.0;
  expect_near3(shade(s, ls, o).display, exposed.display, 1e-9);  // exposure 2 == twice the light
  for (int c = 0; c < 3; ++c) EXPECT_GT(exposed.display[c], base.display[c]);
  // Display: sRGB of the tone-mapped value, in 8-bit units.
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(base.display[c], 255.0 * srgb_encode(tone_map(ToneMap::aces_fitted, base.linear[c])), 1e-12);
}

TEST(Extended, DisplaySlopeBoundsEightBitChanges) {
  EXPECT_EQ(display_slope(paper_options()), 1.0);
  Options o;
  o.mode = Mode::extended;
  o.tone_map = ToneMap::reinhard;  // steepest at 0: sRGB's 12.92 times Reinhard's 1
  EXPECT_NEAR(display_slope(o), 12.92, 12.92 * 2e-3);
  o.tone_map = ToneMap::aces_fitted;
  o.exposure = 3.0;
  double slope = display_slope(o);
  // No secant of the display curve is steeper than the bound.
  for (double x = 0.0; x < 10.0; x += 1e-4) {
    double g0 = srgb_encode(tone_map(o.tone_map, o.exposure * x));
    double g1 = srgb_encode(tone_map(o.tone_map, o.exposure * (x + 1e-4)));
    ASSERT_LE((g1 - g0) / 1e-4, slope) << x;
  }
}

// ---------------------------------------------------------------- influence radius

TEST(InfluenceRadius, RoundTripsToTheThreshold) {
  std::vector<PointLight> lights;
  for (Falloff f : {Falloff::paper_linear, Falloff::paper_squared, Falloff::inverse_square})
    for (float k : {0.001f, 0.01f, 0.3f})
      for (float intensity : {0.5f, 1.0f, 20.0f}) {
        PointLight p = point({}, f, k, f == Falloff::inverse_square ? 150.0f : 0.0f);
        p.intensity = intensity;
        p.colour = {0.2f, 1.0f, 0.5f};
        lights.push_back(p);
        if (f == Falloff::inverse_square) {
          p.range = 0.0f;
          lights.push_back(p);
        }
      }
  for (double threshold : {kDefaultThreshold, 0.01}) {
    for (const PointLight& p : lights) {
      double r = influence_radius(p, threshold);
      ASSERT_TRUE(std::isfinite(r));
      ASSERT_GT(r, 0.0);
      double at = double(p.intensity) * attenuation(p, r);  // max colour channel is 1
      EXPECT_NEAR(at / threshold, 1.0, 1e-9) << int(p.falloff) << " k " << p.k << " I " << p.intensity;
      EXPECT_LT(double(p.intensity) * attenuation(p, r * (1.0 + 1e-6)), threshold);
    }
  }
  // docs/MEASURED.md: paper linear, k = 0.01, I = 1: 50,900 px; unwindowed inverse square: ~226 px.
  EXPECT_NEAR(influence_radius(point({}, Falloff::paper_linear, 0.01f), kDefaultThreshold), 509.0 / double(0.01f),
              1e-6);
  EXPECT_NEAR(influence_radius(point({}, Falloff::inverse_square, 0.01f), kDefaultThreshold), 225.6, 0.1);
  // Too dim to ever matter, and never dimming at all.
  PointLight dim = point({}, Falloff::paper_linear, 0.01f);
  dim.intensity = 0.001f;
  EXPECT_EQ(influence_radius(dim, kDefaultThreshold), 0.0);
  EXPECT_TRUE(std::isinf(influence_radius(point({}, Falloff::paper_linear, 0.0f), kDefaultThreshold)));
}

// ---------------------------------------------------------------- binning

namespace {

View test_view() {
  View v;
  v.angle_deg = 30.0;
  v.centre = {1.0e6, -2.0e6, 40.0};  // far from the origin: camera-relative maths must keep precision
  v.zoom = 1.5;
  v.width = 173;  // not a multiple of the tile size: partial tiles at the edges
  v.height = 101;
  return v;
}

// World point seen at screen position (x, y) (pixel units, y down), `depth` toward the camera.
glm::dvec3 unproject(const View& v, double x, double y, double depth) {
  glm::dvec3 screen{(x - 0.5 * v.width) / v.zoom, (0.5 * v.height - y) / v.zoom, depth};
  return v.centre + glm::transpose(relume::view::dimetric_rotation(v.angle_deg)) * screen;
}

std::vector<PointLight> random_lights(const View& v, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<PointLight> out;
  for (int i = 0; i < count; ++i) {
    PointLight p;
    int kind = i % 4;
    p.falloff = kind == 0 ? Falloff::paper_linear : kind == 1 ? Falloff::paper_squared : Falloff::inverse_square;
    // Strong falloffs so the paper's forms have radii comparable with the small screen.
    p.k = float(kind == 0 ? 2.0 + 20.0 * u(rng) : kind == 1 ? 100.0 + 400.0 * u(rng) : 0.002 + 0.02 * u(rng));
    p.range = kind == 3 ? float(5.0 + 40.0 * u(rng)) : 0.0f;  // kind 2: unwindowed inverse square
    p.intensity = float(0.2 + 2.0 * u(rng));
    p.colour = {float(u(rng)), float(u(rng)), float(u(rng))};
    p.position =
        unproject(v, -60.0 + (v.width + 120.0) * u(rng), -60.0 + (v.height + 120.0) * u(rng), -300.0 + 600.0 * u(rng));
    out.push_back(p);
  }
  return out;
}

}  // namespace

TEST(Binning, ToScreenFollowsTheDesignConvention) {
  View v;
  v.width = 200;
  v.height = 100;
  v.angle_deg = 45.0;
  glm::dvec3 p{10.0, 30.0, 5.0};
  glm::dvec2 s = to_screen(v, p);
  double sx = (10.0 + 30.0) / std::sqrt(2.0),
         sy = (30.0 - 10.0) / std::sqrt(2.0) * std::sin(M_PI / 4) + 5.0 * std::cos(M_PI / 4);
  EXPECT_NEAR(s.x, 100.0 + sx, 1e-12);
  EXPECT_NEAR(s.y, 50.0 - sy, 1e-12);
}

TEST(Binning, UnlistedLightsStayBelowTheThresholdTogetherAndListsMatchBruteForce) {
  const View v = test_view();
  const int ts = 16;
  const double t = kDefaultThreshold;
  std::vector<PointLight> lights = random_lights(v, 240, 7);
  TileLists lists = bin_point_lights(lights, v, ts);
  ASSERT_EQ(lists.tiles_x, 11);
  ASSERT_EQ(lists.tiles_y, 7);
  size_t unbounded = 0;
  for (const PointLight& p : lights) unbounded += !has_finite_range(p);
  ASSERT_GT(unbounded, 10u);

  auto peak_of = [](const PointLight& p) { return double(p.intensity) * std::max({p.colour.r, p.colour.g, p.colour.b}); };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> depth(-400.0, 400.0);
  size_t unlisted_checked = 0, listed_total = 0, weak_listed = 0;
  for (int ty = 0; ty < lists.tiles_y; ++ty) {
    for (int tx = 0; tx < lists.tiles_x; ++tx) {
      auto list = lists.tile(tx, ty);
      ASSERT_TRUE(std::is_sorted(list.begin(), list.end()));
      ASSERT_EQ(std::adjacent_find(list.begin(), list.end()), list.end());
      listed_total += list.size();
      // Brute force, an independent path: the tile rectangle's closest point to each projected light;
      // listed within the light's own disc, and within its disc at t / (2m) where the lights there
      // could add t / 2 together (light_binning.h).
      std::vector<double> distance(lights.size());
      double weak_sum = 0.0;
      for (size_t i = 0; i < lights.size(); ++i) {
        glm::dvec2 c = to_screen(v, lights[i].position);
        double dx = std::max({double(tx * ts) - c.x, 0.0, c.x - double((tx + 1) * ts)});
        double dy = std::max({double(ty * ts) - c.y, 0.0, c.y - double((ty + 1) * ts)});
        distance[i] = std::hypot(dx, dy);
        const bool strong = distance[i] <= binning_radius(lights[i], t) * v.zoom;
        if (!strong && !has_finite_range(lights[i]) &&
            distance[i] <= binning_radius(lights[i], t / (2.0 * double(unbounded))) * v.zoom)
          weak_sum += peak_of(lights[i]) * attenuation(lights[i], distance[i] / v.zoom);
      }
      std::vector<uint32_t> want;
      for (size_t i = 0; i < lights.size(); ++i) {
        const bool strong = distance[i] <= binning_radius(lights[i], t) * v.zoom;
        const bool weak = !strong && !has_finite_range(lights[i]) &&
                          distance[i] <= binning_radius(lights[i], t / (2.0 * double(unbounded))) * v.zoom;
        if (strong || (weak && weak_sum >= 0.5 * t)) want.push_back(uint32_t(i));
        weak_listed += weak && weak_sum >= 0.5 * t;
      }
      EXPECT_EQ(std::vector<uint32_t>(list.begin(), list.end()), want) << tx << "," << ty;

      for (int y = ty * ts; y < std::min(v.height, (ty + 1) * ts); ++y) {
        for (int x = tx * ts; x < std::min(v.width, (tx + 1) * ts); ++x) {
          glm::dvec3 q = unproject(v, x + 0.5, y + 0.5, depth(rng));
          double bounds = 0.0, reference = 0.0;
          for (size_t i = 0; i < lights.size(); ++i) {
            if (std::binary_search(list.begin(), list.end(), uint32_t(i))) continue;
            const PointLight& p = lights[i];
            // Worst case over all depths this pixel can show: the point of its view ray nearest the light.
            glm::dvec2 c = to_screen(v, p.position);
            double nearest = std::hypot(c.x - (x + 0.5), c.y - (y + 0.5)) / v.zoom;
            double bound = peak_of(p) * attenuation(p, nearest);
            if (has_finite_range(p)) {
              ASSERT_EQ(bound, 0.0) << "finite range: a culled light adds exactly nothing";
            }
            ASSERT_LT(bound, t);
            bounds += bound;
            // And through the reference itself, at a random depth, facing the light, white albedo.
            LightSet one;
            one.point.push_back(p);
            Surface s;
            s.position = q;
            s.normal = glm::normalize(p.position - q);
            Shaded r = shade(s, one, paper_options());
            reference += std::max({r.linear.r, r.linear.g, r.linear.b});
            ++unlisted_checked;
          }
          // However many lights a tile leaves out, together they stay below the threshold.
          ASSERT_LT(bounds, t) << "pixel " << x << "," << y;
          ASSERT_LT(reference, t) << "pixel " << x << "," << y;
        }
      }
    }
  }
  EXPECT_GT(unlisted_checked, 100000u);  // the test exercised culling, not just full lists
  EXPECT_GT(listed_total, 0u);
  std::printf("%zu (light, tile) pairs listed, %zu of them weak candidates\n", listed_total, weak_listed);
}

// Issue 11: sixteen paper-linear lights, each just past its own disc from a tile, add about 0.155 of an
// 8-bit step each there: 2.4 steps together, all of it culled when each light was judged alone.
TEST(Binning, ManyWeakLightsAreNotCulledPastTheBoundTogether) {
  View v;
  v.width = 256;
  v.height = 256;
  v.angle_deg = 90.0;  // top-down: screen distance is ground distance
  const double t = kDefaultThreshold;
  std::vector<PointLight> lights;
  const double r = binning_radius(point({}, Falloff::paper_linear, 1.0f), t);
  for (int i = 0; i < 16; ++i) {
    const double a = 2.0 * M_PI * i / 16.0;
    // Just past its own disc from the centre tile's nearest point (the tile spans [128, 144)).
    lights.push_back(point({136.0 - 128.0 + (r + 12.0) * std::cos(a), (r + 12.0) * std::sin(a), 0.0},
                           Falloff::paper_linear, 1.0f));
  }
  const TileLists lists = bin_point_lights(lights, v, 16);
  double culled = 0.0;
  const glm::dvec2 pixel{136.5, 128.5};  // a pixel of the tile (8, 8)
  auto listed = lists.tile(8, 8);
  for (size_t i = 0; i < lights.size(); ++i) {
    if (std::binary_search(listed.begin(), listed.end(), uint32_t(i))) continue;
    const glm::dvec2 c = to_screen(v, lights[i].position);
    culled += attenuation(lights[i], glm::length(c - pixel));
  }
  double each = attenuation(lights[0], r + 12.0);
  EXPECT_GT(each * 16.0, t) << "the scene must be one where judging lights alone culls too much";
  EXPECT_LT(culled, t);
}

TEST(Binning, PaperLinearFalloffReachesEveryTile) {
  View v;
  v.width = 1024;
  v.height = 768;
  std::vector<PointLight> lights(8, point({0.0, 0.0, 50.0}, Falloff::paper_linear, 0.01f));
  lights[3].position = {-9000.0, 4000.0, 0.0};
  BinStats st = stats(bin_point_lights(lights, v));
  EXPECT_EQ(st.max_per_tile, 8u);
  EXPECT_DOUBLE_EQ(st.mean_per_tile, 8.0);
}

// 65,537 unbounded lights (k = 0: they never fade) over the 65,536 tiles of a 4096 x 4096 frame are
// 4.3e9 list entries: past 32-bit offsets (this once wrapped them and wrote past the index buffer).
// Refused, naming the counts, before anything is allocated; one light fewer of a smaller frame is fine.
TEST(Binning, ListsPastTheirLimitAreRefusedNotOverflowed) {
  View v;
  v.width = 4096;
  v.height = 4096;
  std::vector<PointLight> lights(65537, point({0.0, 0.0, 50.0}, Falloff::paper_linear, 0.0f));
  try {
    bin_point_lights(lights, v);
    ADD_FAILURE() << "4.3e9 list entries were accepted";
  } catch (const relume::Error& e) {
    EXPECT_EQ(e.kind(), relume::ErrorKind::input);
    EXPECT_NE(std::string(e.what()).find("65537 lights reach 4295032832 (light, tile) pairs of a 4096x4096 frame"),
              std::string::npos)
        << e.what();
  }
  v.width = v.height = 256;  // 256 tiles: 16.8 million entries, within the limit
  BinStats st = stats(bin_point_lights(lights, v));
  EXPECT_EQ(st.max_per_tile, 65537u);
  EXPECT_EQ(st.total, 65537u * 256u);
}

TEST(Binning, SpotLightsBinnedByTheirSphere) {
  View v;
  v.width = 64;
  v.height = 64;
  SpotLight sp;
  sp.light = point({0.0, 0.0, 0.0}, Falloff::inverse_square, 0.01f, 10.0f);
  std::vector<SpotLight> spots{sp};
  TileLists lists = bin_spot_lights(spots, v, 16);
  EXPECT_EQ(stats(lists).total, 4u);  // the disc of radius 10 at (32,32) touches the 4 middle tiles
  EXPECT_EQ(lists.tile(1, 1).size(), 1u);
  EXPECT_EQ(lists.tile(0, 0).size(), 0u);
}

// Its speed is measured in bench/lighting_bench.cpp, never asserted here.
TEST(Binning, ThousandsOfLightsDeterministic) {
  View v;
  v.width = 1920;
  v.height = 1080;
  v.angle_deg = 30.0;
  v.centre = {5000.0, 5000.0, 0.0};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<PointLight> lights;
  for (int i = 0; i < 10000; ++i) {
    PointLight p = point(unproject(v, v.width * u(rng), v.height * u(rng), 200.0 * u(rng)), Falloff::inverse_square,
                         0.001f, float(20.0 + 100.0 * u(rng)));
    lights.push_back(p);
  }
  TileLists first = bin_point_lights(lights, v, 16);  // warm-up, and the reference for determinism
  TileLists reused;                                   // a frame loop reuses one TileLists
  for (int i = 0; i < 3; ++i) bin_point_lights(lights, v, reused, 16);
  EXPECT_EQ(reused.offsets, first.offsets);
  EXPECT_EQ(reused.indices, first.indices);
  TileLists fresh = bin_point_lights(lights, v, 16);
  EXPECT_EQ(fresh.offsets, first.offsets);
  EXPECT_EQ(fresh.indices, first.indices);
  BinStats st = stats(first);
  std::printf("binning: %zu lights, %d x %d = %d tiles of 16 px; lights per tile: max %u, mean %.2f, %zu entries\n",
              lights.size(), first.tiles_x, first.tiles_y, first.tiles_x * first.tiles_y, st.max_per_tile,
              st.mean_per_tile, st.total);
  EXPECT_EQ(first.tiles_x * first.tiles_y, 120 * 68);
  EXPECT_GT(st.mean_per_tile, 1.0);
  EXPECT_LT(st.mean_per_tile, 1000.0);
  for (int t = 0; t + 1 < int(first.offsets.size()); ++t)
    ASSERT_TRUE(std::is_sorted(first.indices.begin() + first.offsets[size_t(t)],
                               first.indices.begin() + first.offsets[size_t(t) + 1]));
}

TEST(Binning, DegenerateInputs) {
  View v;                                                                  // 0 x 0 screen
  std::vector<PointLight> lights{point({}, Falloff::paper_linear, 0.0f)};  // infinite radius
  TileLists empty = bin_point_lights(lights, v);
  EXPECT_EQ(empty.offsets.size(), 1u);
  EXPECT_TRUE(empty.indices.empty());
  v.width = 40;
  v.height = 20;
  TileLists all = bin_point_lights(lights, v, 16);  // infinite radius: every tile, no overflow
  EXPECT_EQ(stats(all).total, 6u);
  lights[0].position = {std::nan(""), 0.0, 0.0};
  EXPECT_EQ(stats(bin_point_lights(lights, v, 16)).total, 0u);
}
