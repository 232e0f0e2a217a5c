// Per-frame CPU cost of the runtime's light lists (engine/lighting/light_binning): 10,000 range-limited
// point lights over a 1920x1080 view in 16 px tiles, reusing one TileLists as a frame loop does.
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "engine/lighting/light_binning.h"

namespace {

using namespace relume::lighting;

void BM_BinPointLights(benchmark::State& state) {
  View view;
  view.width = 1920;
  view.height = 1080;
  view.centre = {5000.0, 5000.0, 0.0};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<PointLight> lights(size_t(state.range(0)));
  for (PointLight& l : lights) {  // spread over the ground the view shows, up to 200 px high
    l.position = view.centre + glm::dvec3(1400.0 * u(rng), 1400.0 * u(rng), 100.0 + 100.0 * u(rng));
    l.falloff = Falloff::inverse_square;
    l.k = 0.001f;
    l.range = float(70.0 + 50.0 * u(rng));
  }
  TileLists lists;
  for (auto _ : state) {
    bin_point_lights(lights, view, lists, 16);
    benchmark::DoNotOptimize(lists.indices.data());
  }
  state.counters["entries"] = double(lists.indices.size());
}
BENCHMARK(BM_BinPointLights)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
