#include "tests/runtime/synthetic_sprites.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "engine/view/dimetric.h"

namespace relume::test {

namespace {

uint16_t u16(double t) { return uint16_t(std::lround(std::clamp(t, 0.0, 1.0) * 65535.0)); }

struct Hit {
  glm::dvec3 position, normal;
  double alpha;
};

// Fills a sprite from a per-pixel ray cast: hit(sx, sy) for the screen offset of a pixel centre from
// the projected origin (y up).
runtime::SpriteTexels rasterise(uint32_t w, uint32_t h, double angle, glm::dvec3 box_min, glm::dvec3 box_max,
                                const glm::dvec3& code, double gloss, double metallic,
                                const std::function<std::optional<Hit>(double, double)>& hit) {
  runtime::SpriteTexels s;
  s.view_angle_deg = angle;
  s.width = w;
  s.height = h;
  s.origin_x = w / 2.0;
  s.origin_y = h / 2.0;
  s.box_min = box_min;
  s.box_max = box_max;
  s.glossy = gloss > 0.0;
  runtime::FacingTexels f;
  f.x = 0, f.y = 0, f.width = w, f.height = h;
  f.color = CpuImage::make(w, h, 4, PixelType::u8);
  f.normal = CpuImage::make(w, h, 4, PixelType::u16);
  f.offset = CpuImage::make(w, h, 4, PixelType::u16);
  const glm::dvec3 size = box_max - box_min;
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      auto r = hit(x + 0.5 - s.origin_x, s.origin_y - (y + 0.5));
      if (!r) continue;
      auto* c = f.color.pixel(x, y);
      for (int i = 0; i < 3; ++i) c[i] = std::byte(uint8_t(std::lround(code[i] * 255.0)));
      c[3] = std::byte(uint8_t(std::lround(r->alpha * 255.0)));
      auto* n = reinterpret_cast<uint16_t*>(f.normal.pixel(x, y));
      auto* o = reinterpret_cast<uint16_t*>(f.offset.pixel(x, y));
      glm::dvec3 t = (r->position - box_min) / size;
      for (int i = 0; i < 3; ++i) n[i] = u16(r->normal[i] * 0.5 + 0.5), o[i] = u16(t[i]);
      n[3] = u16(gloss);
      o[3] = u16(metallic);
    }
  s.facings.push_back(std::move(f));
  return s;
}

}  // namespace

runtime::SpriteTexels make_dome(const DomeDesc& d) {
  const uint32_t size = uint32_t(2 * std::ceil(d.radius) + 4);
  const glm::dmat3 rot = view::dimetric_rotation(d.view_angle_deg);
  const double r = d.radius;
  return rasterise(size, size, d.view_angle_deg, glm::dvec3(-r - 0.5), glm::dvec3(r + 0.5), d.albedo_code, d.gloss,
                   d.metallic, [&](double sx, double sy) -> std::optional<Hit> {
                     double q = r * r - sx * sx - sy * sy;
                     if (q < 0.0) return std::nullopt;
                     // R p = (sx, sy, t): the front of the sphere has the largest t.
                     glm::dvec3 p = glm::transpose(rot) * glm::dvec3(sx, sy, std::sqrt(q));
                     double alpha = std::sqrt(sx * sx + sy * sy) > r - 1.0 ? d.edge_alpha : 1.0;
                     return Hit{p, p / r, alpha};
                   });
}

runtime::SpriteTexels make_wall(double length, double height, double axis_deg, const glm::dvec3& code, double angle) {
  const double a = axis_deg * M_PI / 180.0;
  const glm::dvec3 along{std::cos(a), std::sin(a), 0.0};
  const glm::dvec3 normal_dir = glm::cross(glm::dvec3(0, 0, 1), along);
  const glm::dmat3 rot = view::dimetric_rotation(angle);
  const glm::dvec3 v = glm::transpose(rot) * glm::dvec3(0, 0, 1);  // toward the camera
  const double half = length / 2.0;
  const uint32_t w = uint32_t(2 * std::ceil(half) + 4), h = uint32_t(2 * std::ceil(half + height) + 4);
  const glm::dvec3 facing_normal = glm::dot(normal_dir, v) >= 0.0 ? normal_dir : -normal_dir;
  return rasterise(w, h, angle, glm::dvec3(-half - 0.5, -half - 0.5, -0.5),
                   glm::dvec3(half + 0.5, half + 0.5, height + 0.5), code, 0.0, 0.0,
                   [&](double sx, double sy) -> std::optional<Hit> {
                     // Point on the ray R^T (sx, sy, t) that lies in the wall's plane dot(p, n) = 0.
                     glm::dvec3 p0 = glm::transpose(rot) * glm::dvec3(sx, sy, 0.0);
                     double dn = glm::dot(v, normal_dir);
                     if (std::abs(dn) < 1e-9) return std::nullopt;
                     double t = -glm::dot(p0, normal_dir) / dn;
                     glm::dvec3 p = p0 + t * v;
                     double s = glm::dot(p, along);
                     if (std::abs(s) > half || p.z < 0.0 || p.z > height) return std::nullopt;
                     return Hit{p, facing_normal, 1.0};
                   });
}

}  // namespace relume::test
