#include "prerender/layers/resolve.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "engine/view/dimetric.h"

namespace relume::prerender {

namespace {

bool covered(const glm::vec4& position) { return position.w > 0.0f; }

void check_image(const FloatImage& image, const FloatImage& reference, const char* name, uint32_t factor) {
  if (image.width != reference.width || image.height != reference.height)
    throw std::invalid_argument(std::string("resolve: the ") + name + " layer is " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + ", the position layer " +
                                std::to_string(reference.width) + "x" + std::to_string(reference.height));
  if (image.texels.size() != size_t(image.width) * image.height)
    throw std::invalid_argument(std::string("resolve: the ") + name + " layer's texel count does not match its size");
  if (image.width % factor != 0 || image.height % factor != 0)
    throw std::invalid_argument("resolve: " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                                " is not a multiple of the supersampling factor " + std::to_string(factor));
}

// The coverage rules, shared by the copy (factor 1) and the gather (factor > 1).
void apply_coverage_rules(ViewLayers& out, uint32_t x, uint32_t y) {
  if (covered(out.position.at(x, y))) {
    out.position.at(x, y).w = 1.0f;
    out.normal.at(x, y).w = 1.0f;
    out.material.at(x, y).w = 1.0f;
    glm::vec4& albedo = out.albedo.at(x, y);
    albedo.w = std::clamp(albedo.w, kMinCoveredAlpha, 1.0f);
  } else {
    out.position.at(x, y) = glm::vec4(0.0f);
    out.normal.at(x, y) = glm::vec4(0.0f);
    out.material.at(x, y) = glm::vec4(0.0f);
    out.albedo.at(x, y) = glm::vec4(0.0f);
  }
}

}  // namespace

ViewLayers resolve_supersampled(const ViewLayers& samples, uint32_t factor, double view_angle_deg) {
  if (factor == 0) throw std::invalid_argument("resolve: the supersampling factor must be at least 1");
  const FloatImage& reference = samples.position;
  check_image(samples.position, reference, "position", factor);
  check_image(samples.albedo, reference, "albedo", factor);
  check_image(samples.normal, reference, "normal", factor);
  check_image(samples.material, reference, "material", factor);

  uint32_t width = reference.width / factor, height = reference.height / factor;
  if (factor == 1) {
    ViewLayers out = samples;
    for (uint32_t y = 0; y < height; ++y)
      for (uint32_t x = 0; x < width; ++x) apply_coverage_rules(out, x, y);
    return out;
  }

  ViewLayers out{FloatImage::make(width, height), FloatImage::make(width, height), FloatImage::make(width, height),
                 FloatImage::make(width, height)};
  glm::dmat3 view = view::dimetric_rotation(view_angle_deg);
  // Row 3 of the view rotation: "toward the camera". Also the fallback normal (faces the camera).
  glm::dvec3 toward(view[0][2], view[1][2], view[2][2]);
  double n = double(factor) * factor;

  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < width; ++x) {
      // Sums in double: 16x16 samples of float albedo would otherwise lose low bits.
      glm::dvec3 premultiplied(0.0), normal_sum(0.0);
      double alpha_sum = 0.0, best_t = 0.0;
      bool any = false;
      uint32_t best_sx = 0, best_sy = 0;
      for (uint32_t j = 0; j < factor; ++j) {
        for (uint32_t i = 0; i < factor; ++i) {
          uint32_t sx = x * factor + i, sy = y * factor + j;
          const glm::vec4& albedo = samples.albedo.at(sx, sy);
          const glm::vec4& position = samples.position.at(sx, sy);
          premultiplied += glm::dvec3(albedo) * double(albedo.w);
          alpha_sum += albedo.w;
          if (!covered(position)) continue;
          normal_sum += glm::dvec3(samples.normal.at(sx, sy));
          double t = glm::dot(toward, glm::dvec3(position));
          if (!any || t > best_t) best_t = t;
          any = true;
        }
      }
      if (!any) continue;  // uncovered: everything stays 0

      // The chosen sample: of the front surface (within kFrontSurfaceDepth of the nearest sample), the
      // one nearest the pixel centre. Taking the nearest sample outright would pick the pixel's
      // lowest row on every surface tilted toward the camera: a systematic shift of up to half a
      // pixel in every stored position. Ties go to the lowest index.
      double best_distance = std::numeric_limits<double>::max();
      double centre = 0.5 * double(factor);
      for (uint32_t j = 0; j < factor; ++j)
        for (uint32_t i = 0; i < factor; ++i) {
          uint32_t sx = x * factor + i, sy = y * factor + j;
          const glm::vec4& position = samples.position.at(sx, sy);
          if (!covered(position) || glm::dot(toward, glm::dvec3(position)) < best_t - kFrontSurfaceDepth) continue;
          double dx = i + 0.5 - centre, dy = j + 0.5 - centre, distance = dx * dx + dy * dy;
          if (distance < best_distance) {
            best_distance = distance;
            best_sx = sx;
            best_sy = sy;
          }
        }

      out.position.at(x, y) = glm::vec4(glm::vec3(samples.position.at(best_sx, best_sy)), 1.0f);
      out.material.at(x, y) = glm::vec4(glm::vec3(samples.material.at(best_sx, best_sy)), 1.0f);

      double length = glm::length(normal_sum);
      glm::dvec3 normal = normal_sum / length;
      if (!(length >= 1e-6)) {
        // Opposite normals in one pixel (a thin sheet seen edge-on): the mean means nothing; keep the
        // visible surface's own normal.
        glm::dvec3 own(samples.normal.at(best_sx, best_sy));
        double own_length = glm::length(own);
        normal = own_length >= 1e-6 ? own / own_length : toward;
      }
      out.normal.at(x, y) = glm::vec4(glm::vec3(normal), 1.0f);

      glm::vec3 rgb =
          alpha_sum > 0.0 ? glm::vec3(premultiplied / alpha_sum) : glm::vec3(samples.albedo.at(best_sx, best_sy));
      out.albedo.at(x, y) = glm::vec4(rgb, float(alpha_sum / n));
      apply_coverage_rules(out, x, y);
    }
  }
  return out;
}

}  // namespace relume::prerender
