#include "prerender/procedural/demo_textures.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/common.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "engine/lighting/reference.h"

namespace relume::prerender {

namespace {

uint32_t hash(int32_t x, int32_t y, uint32_t seed) {
  uint32_t h = uint32_t(x) * 0x8DA6B343u ^ uint32_t(y) * 0xD8163841u ^ seed * 0xCB1AB31Fu;
  h ^= h >> 15, h *= 0x2C1B3C6Du, h ^= h >> 12, h *= 0x297A2D39u, h ^= h >> 15;
  return h;
}
double unit(uint32_t h) { return double(h) / 4294967296.0; }
int32_t wrap(int32_t i, int32_t period) { return ((i % period) + period) % period; }

// Value noise on a lattice of period_u x period_v cells over the texture, wrapping: u, v in [0, 1).
// Unequal periods stretch it (wood grain, bark furrows).
double value_noise(double u, double v, int32_t period_u, int32_t period_v, uint32_t seed) {
  const double x = u * period_u, y = v * period_v;
  const auto x0 = int32_t(std::floor(x)), y0 = int32_t(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  const double sx = fx * fx * (3.0 - 2.0 * fx), sy = fy * fy * (3.0 - 2.0 * fy);
  auto at = [&](int32_t i, int32_t j) { return unit(hash(wrap(i, period_u), wrap(j, period_v), seed)); };
  const double a = at(x0, y0), b = at(x0 + 1, y0), c = at(x0, y0 + 1), d = at(x0 + 1, y0 + 1);
  return glm::mix(glm::mix(a, b, sx), glm::mix(c, d, sx), sy);
}
double value_noise(double u, double v, int32_t period, uint32_t seed) { return value_noise(u, v, period, period, seed); }

// Octaves of value noise, each twice the frequency and half the weight of the one before: in [0, 1].
double fbm(double u, double v, int32_t period, int octaves, uint32_t seed) {
  double sum = 0.0, weight = 0.5, total = 0.0;
  for (int i = 0; i < octaves; ++i) {
    sum += weight * value_noise(u, v, period << i, seed + uint32_t(i) * 101u);
    total += weight;
    weight *= 0.5;
  }
  return sum / total;
}

// Cellular noise: distances (in cells) to the nearest and second-nearest jittered feature point, and
// the nearest point's cell id, on a wrapping grid of `period` cells.
struct Cells {
  double f1 = 9.0, f2 = 9.0;
  uint32_t id = 0;
};
Cells cells(double u, double v, int32_t period, uint32_t seed, double jitter = 0.8) {
  const double x = u * period, y = v * period;
  const auto cx = int32_t(std::floor(x)), cy = int32_t(std::floor(y));
  Cells out;
  for (int32_t j = -1; j <= 1; ++j)
    for (int32_t i = -1; i <= 1; ++i) {
      const int32_t gx = wrap(cx + i, period), gy = wrap(cy + j, period);
      const uint32_t h = hash(gx, gy, seed);
      const double px = cx + i + 0.5 + jitter * (unit(h) - 0.5), py = cy + j + 0.5 + jitter * (unit(h * 7919u + 13u) - 0.5);
      const double d = std::hypot(x - px, y - py);
      if (d < out.f1) {
        out.f2 = out.f1;
        out.f1 = d;
        out.id = h;
      } else if (d < out.f2) {
        out.f2 = d;
      }
    }
  return out;
}

glm::dvec3 mix3(glm::dvec3 a, glm::dvec3 b, double t) { return a + (b - a) * std::clamp(t, 0.0, 1.0); }
double smooth(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Linear colour of each texture at (u, v) in [0, 1).
glm::dvec3 grass(double u, double v) {
  const double patches = fbm(u, v, 4, 4, 11), blades = value_noise(u, v, 64, 12), fine = value_noise(u, v, 128, 13);
  glm::dvec3 c = mix3({0.035, 0.11, 0.018}, {0.10, 0.26, 0.035}, 0.6 * patches + 0.25 * blades + 0.3 * fine - 0.1);
  c = mix3(c, {0.20, 0.22, 0.05}, smooth(0.62, 0.8, fbm(u, v, 2, 3, 14)) * 0.6);  // sun-dried patches
  const uint32_t h = hash(int32_t(u * 128), int32_t(v * 128), 15);
  if (h % 997 < 3) c = (h & 1) ? glm::dvec3(0.8, 0.75, 0.2) : glm::dvec3(0.75, 0.7, 0.75);  // flowers
  return c;
}

glm::dvec3 dirt(double u, double v) {
  const double base = fbm(u, v, 8, 4, 21);
  glm::dvec3 c = mix3({0.12, 0.07, 0.035}, {0.27, 0.17, 0.09}, base);
  const Cells pebble = cells(u, v, 16, 22);
  if (pebble.f1 < 0.22 && pebble.id % 3 == 0) {
    const double shade = 0.7 + 0.3 * unit(pebble.id);
    c = mix3(c, glm::dvec3(0.30, 0.26, 0.21) * shade, smooth(0.22, 0.14, pebble.f1));
  }
  return c * (0.85 + 0.3 * value_noise(u, v, 128, 23));
}

glm::dvec3 soil(double u, double v) {
  const double strata = 0.5 + 0.5 * std::sin(v * 2.0 * M_PI * 3.0 + 2.5 * fbm(u, v, 4, 3, 31));
  glm::dvec3 c = mix3({0.07, 0.04, 0.02}, {0.17, 0.10, 0.05}, 0.55 * strata + 0.45 * fbm(u, v, 16, 3, 32));
  const Cells stone = cells(u, v, 12, 33);
  if (stone.f1 < 0.25 && stone.id % 4 == 0) c = mix3(c, {0.22, 0.2, 0.18}, smooth(0.25, 0.18, stone.f1));
  return c;
}

glm::dvec3 stone(double u, double v) {
  // Four courses per texture, blocks of varying length, every other course offset by half a block.
  const int courses = 4;
  const double row_f = v * courses;
  const auto row = int32_t(std::floor(row_f));
  const double in_row = row_f - row;
  const double shifted = u * 3.0 + (row % 2 ? 0.5 : 0.0);
  const auto block = int32_t(std::floor(shifted));
  const double in_block = shifted - block;
  const uint32_t id = hash(wrap(block, 3), row, 41);
  const double mortar = std::min({smooth(0.0, 0.06, in_row), smooth(1.0, 0.94, in_row), smooth(0.0, 0.04, in_block),
                                  smooth(1.0, 0.96, in_block)});
  const double grey = 0.16 + 0.12 * unit(id);
  glm::dvec3 c = glm::dvec3(grey, grey * 0.97, grey * 0.9) * (0.8 + 0.4 * fbm(u, v, 16, 3, 42));
  c *= 0.92 + 0.16 * (1.0 - in_row);  // each block a little lighter at its top edge
  return mix3({0.05, 0.045, 0.04}, c, mortar);
}

glm::dvec3 cobble(double u, double v) {
  const double speck = value_noise(u, v, 128, 51), cloud = fbm(u, v, 8, 3, 52);
  return glm::dvec3(0.20, 0.195, 0.185) * (0.7 + 0.35 * cloud + 0.25 * speck);
}

glm::dvec3 roof(double u, double v) {
  // Eight rows of rounded clay tiles; within a row, darker under the row above.
  const int rows = 8, per_row = 6;
  const double row_f = v * rows;
  const auto row = int32_t(std::floor(row_f));
  const double in_row = row_f - row;
  const double col_f = u * per_row + (row % 2 ? 0.5 : 0.0);
  const auto col = int32_t(std::floor(col_f));
  const double across = col_f - col;
  const double arch = 0.18 * (1.0 - std::pow(2.0 * across - 1.0, 2.0));  // the tile's rounded lower edge
  const uint32_t id = hash(wrap(col, per_row), wrap(row, rows), 61);
  glm::dvec3 c = mix3({0.30, 0.075, 0.03}, {0.45, 0.15, 0.06}, unit(id)) * (0.85 + 0.2 * fbm(u, v, 16, 2, 62));
  const double shade = 0.55 + 0.45 * smooth(0.0, 0.5, in_row - arch);
  const double edge = in_row > 1.0 - arch * 0.3 ? 0.6 : 1.0;
  return c * shade * edge * (0.9 + 0.1 * (1.0 - std::abs(2.0 * across - 1.0)));
}

glm::dvec3 plaster(double u, double v) {
  const double n = fbm(u, v, 4, 5, 71);
  glm::dvec3 c = mix3({0.42, 0.38, 0.31}, {0.60, 0.56, 0.47}, n);
  return c * (0.92 + 0.08 * value_noise(u, v, 128, 72));
}

glm::dvec3 wood(double u, double v) {
  const int planks = 4;
  const double row_f = v * planks;
  const auto plank = int32_t(std::floor(row_f));
  const double in_plank = row_f - plank;
  const uint32_t id = hash(plank, 0, 81);
  const double grain = value_noise(u, v, 4, 64, 82 + id % 7);  // stretched along u
  glm::dvec3 c = mix3({0.13, 0.065, 0.025}, {0.33, 0.19, 0.085}, 0.35 + 0.4 * unit(id) + 0.5 * (grain - 0.5));
  const double gap = std::min(smooth(0.0, 0.05, in_plank), smooth(1.0, 0.95, in_plank));
  return c * (0.35 + 0.65 * gap);
}

glm::dvec3 bark(double u, double v) {
  const double furrows = value_noise(u, v, 16, 2, 91);
  const double n = fbm(u, v, 8, 3, 92);
  return mix3({0.04, 0.025, 0.015}, {0.16, 0.10, 0.06}, 0.6 * furrows + 0.4 * n);
}

glm::dvec3 leaves(double u, double v) {
  const Cells leaf = cells(u, v, 24, 101, 0.9);
  const double clump = fbm(u, v, 4, 3, 102);
  const double lit = 1.0 - smooth(0.0, 0.7, leaf.f1);
  glm::dvec3 c = mix3({0.02, 0.07, 0.015}, {0.09, 0.25, 0.04}, 0.5 * clump + 0.5 * lit * unit(leaf.id));
  return c * (leaf.f2 - leaf.f1 < 0.06 ? 0.55 : 1.0);  // dark gaps between leaves
}

}  // namespace

const char* to_string(DemoTexture texture) {
  switch (texture) {
    case DemoTexture::grass: return "grass";
    case DemoTexture::dirt: return "dirt";
    case DemoTexture::soil: return "soil";
    case DemoTexture::stone: return "stone";
    case DemoTexture::cobble: return "cobble";
    case DemoTexture::roof: return "roof";
    case DemoTexture::plaster: return "plaster";
    case DemoTexture::wood: return "wood";
    case DemoTexture::bark: return "bark";
    case DemoTexture::leaves: return "leaves";
  }
  return "?";
}

const CpuImage& demo_texture(DemoTexture texture) {
  static const std::array<CpuImage, kDemoTextureCount> all = [] {  // thread-safe: a function-local static
    std::array<CpuImage, kDemoTextureCount> made;
    for (size_t i = 0; i < kDemoTextureCount; ++i) made[i] = make_demo_texture(DemoTexture(i));
    return made;
  }();
  return all.at(size_t(texture));
}

CpuImage make_demo_texture(DemoTexture texture) {
  glm::dvec3 (*colour)(double, double) = nullptr;
  switch (texture) {
    case DemoTexture::grass: colour = grass; break;
    case DemoTexture::dirt: colour = dirt; break;
    case DemoTexture::soil: colour = soil; break;
    case DemoTexture::stone: colour = stone; break;
    case DemoTexture::cobble: colour = cobble; break;
    case DemoTexture::roof: colour = roof; break;
    case DemoTexture::plaster: colour = plaster; break;
    case DemoTexture::wood: colour = wood; break;
    case DemoTexture::bark: colour = bark; break;
    case DemoTexture::leaves: colour = leaves; break;
  }
  const uint32_t n = kDemoTextureSize;
  CpuImage image = CpuImage::make(n, n, 4, PixelType::u8);
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      const glm::dvec3 c = colour((x + 0.5) / n, (y + 0.5) / n);
      std::byte* p = image.pixel(x, y);
      for (int i = 0; i < 3; ++i) p[i] = std::byte(std::lround(255.0 * lighting::srgb_encode(c[i])));
      p[3] = std::byte(255);
    }
  return image;
}

}  // namespace relume::prerender
