// Per-screen-tile light lists, built on the CPU every frame (the runtime uploads them), so each pixel
// evaluates only the point and spot lights that can reach it. Directional and ambient lights are
// global and never binned. Error bound (docs/LIGHTING.md): a light left out of a tile adds exactly 0
// there if its falloff has a finite range; all the others a tile leaves out add less than `threshold`
// together (of full scale, per channel), however many.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "engine/lighting/lights.h"

namespace relume::lighting {

struct View {
  double angle_deg = 30.0;    // dimetric angle (docs/CONVENTIONS.md)
  glm::dvec3 centre{0.0};     // world point shown at the centre of the screen
  double zoom = 1.0;          // screen px per world px
  int width = 0, height = 0;  // screen size in px
};

// Screen position of a world point in pixel units: x right, y down, (0,0) the top-left corner, pixel
// (col,row) covers [col,col+1) x [row,row+1). Camera-relative in double first, so far scenes keep precision.
glm::dvec2 to_screen(const View& view, const glm::dvec3& world);
// Its inverse at a given height: the world point at height z that to_screen puts at `screen`; none in a
// side view (angle 0), where the ground is edge-on.
std::optional<glm::dvec3> from_screen(const View& view, const glm::dvec2& screen, double z);

// The most (light, tile) pairs one frame's lists may hold (1 GiB of indices): offsets stay 32-bit and
// the GPU buffer bounded. Binning more throws relume::Error (kind input) naming the counts, before
// allocating; so do more lights than that of one kind.
inline constexpr uint64_t kMaxTileListEntries = uint64_t(1) << 28;

// Compressed lists: tile t = ty*tiles_x + tx holds indices[offsets[t] .. offsets[t+1]), ascending.
struct TileLists {
  int tile_size = 16;
  int tiles_x = 0, tiles_y = 0;
  std::vector<uint32_t> offsets;  // tiles_x*tiles_y + 1 entries
  std::vector<uint32_t> indices;  // into the light array that was binned

  std::span<const uint32_t> tile(int tx, int ty) const {
    size_t t = size_t(ty) * size_t(tiles_x) + size_t(tx);
    return {indices.data() + offsets[t], indices.data() + offsets[t + 1]};
  }
};

struct BinStats {
  uint32_t max_per_tile = 0;
  double mean_per_tile = 0.0;
  size_t total = 0;  // sum of all list lengths
};

// Whether the light adds exactly nothing past some distance (a windowed inverse square).
bool has_finite_range(const PointLight& light);

// World radius beyond which a light adds less than `threshold` (influence_radius), or nothing at all
// (the range of a windowed inverse square: those lists are exact).
double binning_radius(const PointLight& light, double threshold);

// A light is listed in every tile its projected disc (centre to_screen(position), radius binning_radius
// * zoom) touches. Of the m lights without a finite range, what a tile leaves out must also sum to less
// than `threshold`, however many there are: a light past its disc but within the disc at
// threshold / (2m) is listed too in the tiles where such lights could add threshold / 2 together (each
// bounded by its peak at the tile's nearest point). Spot lights are binned by their sphere.
TileLists bin_point_lights(std::span<const PointLight> lights, const View& view, int tile_size = 16,
                           double threshold = kDefaultThreshold);
TileLists bin_spot_lights(std::span<const SpotLight> lights, const View& view, int tile_size = 16,
                          double threshold = kDefaultThreshold);

// The same into an existing TileLists, reusing its memory: what a frame loop calls.
void bin_point_lights(std::span<const PointLight> lights, const View& view, TileLists& out, int tile_size = 16,
                      double threshold = kDefaultThreshold);
void bin_spot_lights(std::span<const SpotLight> lights, const View& view, TileLists& out, int tile_size = 16,
                     double threshold = kDefaultThreshold);

BinStats stats(const TileLists& lists);

}  // namespace relume::lighting
