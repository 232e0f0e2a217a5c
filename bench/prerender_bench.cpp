// Pre-renderer throughput: layer images written per second, PNG encoding included, for Box, Duck and
// CesiumMan (animated) at 128x96 and 512x512, 8 facings, with and without 4x4 supersampling.
// Run: build/bench/relume_bench_prerender [--benchmark_filter=...]
#include <filesystem>
#include <string>

#include <unistd.h>

#include <benchmark/benchmark.h>

#include "bench_gpu.h"

#include "engine/gpu/context.h"
#include "prerender/prerender.h"

namespace {

namespace fs = std::filesystem;
const fs::path kModels = RELUME_SHARED_DIR "/models";

using relume::bench::gpu;

void BM_Prerender(benchmark::State& state, const char* model, bool animated) {
  relume::prerender::PrerenderOptions options;
  options.model = kModels / model;
  options.out = fs::temp_directory_path() / ("relume-bench-" + std::to_string(::getpid()));
  options.width = options.height = uint32_t(state.range(0));
  if (options.width == 128) options.height = 96;
  options.supersample = uint32_t(state.range(1));
  options.rotations = relume::prerender::evenly_spaced_facings(8);
  options.fit = true;
  if (animated) {
    options.animations = {"all"};
    options.fps = 4;  // keeps a run short; throughput per image does not depend on the frame count
  }
  size_t images = 0;
  for (auto _ : state) images += relume::prerender::prerender_sprite(gpu().device, options).images_written;
  fs::remove_all(options.out);
  state.counters["images/s"] = benchmark::Counter(double(images), benchmark::Counter::kIsRate);
  state.counters["images"] = double(images) / double(state.iterations());
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int64_t size : {128, 512})
    for (int64_t supersample : {1, 4}) b->Args({size, supersample});
  b->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
}

BENCHMARK_CAPTURE(BM_Prerender, Box, "Box/glTF-Binary/Box.glb", false)->Apply(sizes);
BENCHMARK_CAPTURE(BM_Prerender, Duck, "Duck/glTF-Binary/Duck.glb", false)->Apply(sizes);
BENCHMARK_CAPTURE(BM_Prerender, CesiumMan_animated, "CesiumMan/glTF-Binary/CesiumMan.glb", true)->Apply(sizes);

}  // namespace

int main(int argc, char** argv) { return relume::bench::run_benchmarks(argc, argv); }
