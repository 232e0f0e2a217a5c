#include "engine/lighting/light_binning.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "relume/error.h"

#include "engine/view/dimetric.h"

namespace relume::lighting {

namespace {

struct Disc {
  glm::dvec2 centre;
  double radius;  // screen px; may be +infinity
};

// A light as the lists see it: listed wherever `strong` touches a tile; between `strong` and `weak` it
// is a weak candidate, listed only in tiles where the weak candidates together could add more than half
// the threshold (their bounds summed); past `weak` it adds less than threshold / (2 m) anywhere, m being
// the number of lights with no finite range. So what a tile leaves out sums to less than the threshold,
// however many lights it leaves out.
struct BinnedLight {
  Disc strong, weak;
  const PointLight* light = nullptr;  // for the weak candidates' bounds
  double zoom = 1.0;
};

// Screen distance from a point to a tile's closed rectangle.
double distance_to_tile(glm::dvec2 c, int tx, int ty, int ts) {
  const double dx = std::max({double(tx * ts) - c.x, 0.0, c.x - double((tx + 1) * ts)});
  const double dy = std::max({double(ty * ts) - c.y, 0.0, c.y - double((ty + 1) * ts)});
  return std::hypot(dx, dy);
}

// Visits every tile whose closed rectangle [tx*ts, (tx+1)*ts] x [...] the disc touches, a row at a time:
// f(first tile index of the row, x0, x1). Huge or infinite radii are clamped in double before
// converting, so they cannot overflow an int.
template <typename F>
void visit_rows(const Disc& d, const TileLists& grid, F&& f) {
  if (!(d.radius >= 0.0)) return;  // NaN or negative: reaches nothing
  if (!std::isfinite(d.centre.x) || !std::isfinite(d.centre.y)) return;
  const int ts = grid.tile_size;
  double r = d.radius, cx = d.centre.x, cy = d.centre.y;
  auto clamp_tile = [](double t, int count) { return int(std::clamp(t, -1.0, double(count))); };
  int y0 = std::max(0, clamp_tile(std::floor((cy - r) / ts), grid.tiles_y));
  int y1 = std::min(grid.tiles_y - 1, clamp_tile(std::floor((cy + r) / ts), grid.tiles_y));
  double r2 = r * r;
  for (int ty = y0; ty <= y1; ++ty) {
    // The disc's chord at the row's nearest y gives the row's tile span directly: no per-tile test.
    double ny = std::clamp(cy, double(ty * ts), double((ty + 1) * ts)) - cy;
    double rest = r2 - ny * ny;
    if (rest < 0.0) continue;
    double w = std::sqrt(rest);
    // Closed rectangles: tile tx touches [cx - w, cx + w] iff tx*ts <= cx + w and (tx+1)*ts >= cx - w.
    int x0 = std::max(0, clamp_tile(std::ceil((cx - w) / ts) - 1.0, grid.tiles_x));
    int x1 = std::min(grid.tiles_x - 1, clamp_tile(std::floor((cx + w) / ts), grid.tiles_x));
    if (x0 <= x1) f(size_t(ty) * size_t(grid.tiles_x), x0, x1);
  }
}

// Passes over each light's rows of tiles: the weak candidates' bounds summed per tile (only when some
// light has no finite range), the total (in 64 bits, refused past the limit before anything is
// allocated), the counts, then the fill. Filling in light order makes every list ascending and the
// result independent of anything but the input.
void bin_lights(const std::vector<BinnedLight>& lights, const View& view, int tile_size, double threshold,
                TileLists& out) {
  out.tile_size = std::max(1, tile_size);
  const int ts = out.tile_size;
  out.tiles_x = std::max(0, (view.width + ts - 1) / ts);
  out.tiles_y = std::max(0, (view.height + ts - 1) / ts);
  const size_t tiles = size_t(out.tiles_x) * size_t(out.tiles_y);
  out.offsets.assign(tiles + 1, 0);  // assign/resize keep the capacity of a reused TileLists
  out.indices.clear();
  if (tiles == 0) return;
  if (lights.size() > kMaxTileListEntries)
    throw Error(ErrorKind::input, "light lists: " + std::to_string(lights.size()) + " lights of one kind; at most " +
                                      std::to_string(kMaxTileListEntries) + " are binned");

  // Which tiles list their weak candidates: where those could add half the threshold or more together.
  std::vector<uint8_t> take_weak;
  const bool any_weak = std::any_of(lights.begin(), lights.end(),
                                    [](const BinnedLight& b) { return !(b.weak.radius <= b.strong.radius); });
  if (any_weak) {  // only lights without a finite range have weak candidates; the strong disc bounds them
    std::vector<double> weak_sum(tiles, 0.0);
    for (const BinnedLight& b : lights) {
      if (b.weak.radius <= b.strong.radius) continue;
      visit_rows(b.weak, out, [&](size_t row, int x0, int x1) {
        const int ty = int(row / size_t(out.tiles_x));
        for (int tx = x0; tx <= x1; ++tx) {
          const double d = distance_to_tile(b.weak.centre, tx, ty, ts);
          if (d <= b.strong.radius) continue;  // listed anyway
          weak_sum[row + size_t(tx)] += peak_contribution(*b.light, d / b.zoom);
        }
      });
    }
    take_weak.resize(tiles);
    for (size_t t = 0; t < tiles; ++t) take_weak[t] = weak_sum[t] >= 0.5 * threshold;
  }
  // f(tile) for every tile the light is listed in.
  auto listed = [&](const BinnedLight& b, auto&& f) {
    const bool weak = !take_weak.empty() && !(b.weak.radius <= b.strong.radius);
    visit_rows(weak ? b.weak : b.strong, out, [&](size_t row, int x0, int x1) {
      const int ty = int(row / size_t(out.tiles_x));
      for (int tx = x0; tx <= x1; ++tx) {
        const size_t t = row + size_t(tx);
        if (!weak || take_weak[t] || distance_to_tile(b.strong.centre, tx, ty, ts) <= b.strong.radius) f(t);
      }
    });
  };

  // Counted by row spans where no tile-by-tile test is needed: a frame of millions of unbounded lights is
  // refused at once (a weak candidate's tiles are counted one by one, at most the frame's tiles each).
  uint64_t total = 0;
  for (const BinnedLight& b : lights) {
    if (take_weak.empty() || b.weak.radius <= b.strong.radius)
      visit_rows(b.strong, out, [&](size_t, int x0, int x1) { total += uint64_t(x1 - x0 + 1); });
    else
      listed(b, [&](size_t) { ++total; });
  }
  if (total > kMaxTileListEntries)
    throw Error(ErrorKind::input,
                "light lists: " + std::to_string(lights.size()) + " lights reach " + std::to_string(total) +
                    " (light, tile) pairs of a " + std::to_string(view.width) + "x" + std::to_string(view.height) +
                    " frame, more than the " + std::to_string(kMaxTileListEntries) +
                    " the lists hold; give the lights a range (or fewer lights, a smaller frame)");

  for (const BinnedLight& b : lights) listed(b, [&](size_t t) { ++out.offsets[t + 1]; });
  for (size_t t = 0; t < tiles; ++t) out.offsets[t + 1] += out.offsets[t];
  out.indices.resize(out.offsets[tiles]);
  // offsets[t] serves as tile t's write cursor; afterwards it has advanced to the next tile's start,
  // so shifting the array down by one restores it.
  for (size_t i = 0; i < lights.size(); ++i)
    listed(lights[i], [&](size_t t) { out.indices[out.offsets[t]++] = uint32_t(i); });
  for (size_t t = tiles; t > 0; --t) out.offsets[t] = out.offsets[t - 1];
  out.offsets[0] = 0;
}

// An orthographic projection maps a sphere of radius r to a disc of radius r (times zoom): the rotation
// keeps lengths, and dropping the depth axis takes the sphere's silhouette.
BinnedLight binned(const PointLight& light, const View& view, double threshold, size_t unbounded) {
  const glm::dvec2 centre = to_screen(view, light.position);
  BinnedLight b{{centre, binning_radius(light, threshold) * view.zoom}, {}, &light, view.zoom};
  b.weak = b.strong;
  if (unbounded > 1 && !has_finite_range(light))
    b.weak.radius = binning_radius(light, threshold / (2.0 * double(unbounded))) * view.zoom;
  return b;
}

template <typename Light>
void bin(std::span<const Light> lights, const View& view, TileLists& out, int tile_size, double threshold,
         const PointLight& (*point_of)(const Light&)) {
  size_t unbounded = 0;
  for (const Light& l : lights) unbounded += !has_finite_range(point_of(l));
  std::vector<BinnedLight> binned_lights;
  binned_lights.reserve(lights.size());
  for (const Light& l : lights) binned_lights.push_back(binned(point_of(l), view, threshold, unbounded));
  bin_lights(binned_lights, view, tile_size, threshold, out);
}

const PointLight& point_of_point(const PointLight& l) { return l; }
const PointLight& point_of_spot(const SpotLight& l) { return l.light; }

}  // namespace

glm::dvec2 to_screen(const View& view, const glm::dvec3& world) {
  glm::dvec2 s = view::project(view.angle_deg, world - view.centre) * view.zoom;
  return {0.5 * view.width + s.x, 0.5 * view.height - s.y};
}

std::optional<glm::dvec3> from_screen(const View& view, const glm::dvec2& screen, double z) {
  const glm::dvec2 s{(screen.x - 0.5 * view.width) / view.zoom, (0.5 * view.height - screen.y) / view.zoom};
  std::optional<glm::dvec3> p = view::unproject(view.angle_deg, s, z - view.centre.z);
  if (!p) return std::nullopt;
  return view.centre + *p;
}

bool has_finite_range(const PointLight& light) { return light.falloff == Falloff::inverse_square && light.range > 0.0f; }

double binning_radius(const PointLight& light, double threshold) {
  // A windowed light is listed wherever it adds anything at all, however little: exact lists.
  if (has_finite_range(light)) return double(light.range);
  return influence_radius(light, threshold);
}

void bin_point_lights(std::span<const PointLight> lights, const View& view, TileLists& out, int tile_size,
                      double threshold) {
  bin(lights, view, out, tile_size, threshold, point_of_point);
}

void bin_spot_lights(std::span<const SpotLight> lights, const View& view, TileLists& out, int tile_size,
                     double threshold) {
  bin(lights, view, out, tile_size, threshold, point_of_spot);
}

TileLists bin_point_lights(std::span<const PointLight> lights, const View& view, int tile_size, double threshold) {
  TileLists out;
  bin_point_lights(lights, view, out, tile_size, threshold);
  return out;
}

TileLists bin_spot_lights(std::span<const SpotLight> lights, const View& view, int tile_size, double threshold) {
  TileLists out;
  bin_spot_lights(lights, view, out, tile_size, threshold);
  return out;
}

BinStats stats(const TileLists& lists) {
  BinStats s;
  size_t tiles = lists.offsets.empty() ? 0 : lists.offsets.size() - 1;
  for (size_t t = 0; t < tiles; ++t) s.max_per_tile = std::max(s.max_per_tile, lists.offsets[t + 1] - lists.offsets[t]);
  s.total = lists.indices.size();
  s.mean_per_tile = tiles ? double(s.total) / double(tiles) : 0.0;
  return s;
}

}  // namespace relume::lighting
