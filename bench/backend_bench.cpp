// Costs of the shared backend's basic operations: one offscreen frame, a readback, an upload.
// Run: build/bench/relume_bench_backend  (add VK_ICD_FILENAMES=... to pin a driver)
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_gpu.h"

#include "engine/gpu/context.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/target.h"
#include "tests/support/test_pattern.h"

namespace {

using relume::bench::gpu;

void BM_TestPatternFrame(benchmark::State& state) {
  uint32_t width = uint32_t(state.range(0)), height = uint32_t(state.range(1));
  relume::gpu::OffscreenTarget target(gpu().device, {.width = width, .height = height});
  relume::testing::TestPattern pattern(gpu().device, VK_FORMAT_R8G8B8A8_SRGB);
  for (auto _ : state)
    target.render([&](VkCommandBuffer cmd, const relume::gpu::FrameTarget& f) { pattern.record(cmd, f, 0); });
  state.counters["Mpix/s"] =
      benchmark::Counter(double(width) * height * double(state.iterations()) / 1e6, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TestPatternFrame)->Args({1024, 768})->Args({1920, 1080})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Readback(benchmark::State& state) {
  uint32_t width = uint32_t(state.range(0)), height = uint32_t(state.range(1));
  relume::gpu::OffscreenTarget target(gpu().device, {.width = width, .height = height});
  target.render([](VkCommandBuffer cmd, const relume::gpu::FrameTarget& f) {
    relume::gpu::begin_rendering(cmd, f);
    relume::gpu::end_rendering(cmd);
  });
  for (auto _ : state) benchmark::DoNotOptimize(target.read_color());
  state.SetBytesProcessed(int64_t(state.iterations()) * width * height * 4);
}
BENCHMARK(BM_Readback)->Args({1024, 768})->Args({1920, 1080})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_UploadImage(benchmark::State& state) {
  uint32_t size = uint32_t(state.range(0));
  relume::gpu::Image image =
      relume::gpu::create_image(gpu().device, {.width = size,
                                               .height = size,
                                               .format = VK_FORMAT_R8G8B8A8_UNORM,
                                               .usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT});
  std::vector<std::byte> texels(size_t(size) * size * 4, std::byte{0x7f});
  for (auto _ : state) relume::gpu::upload_image(gpu().device, image, texels);
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(texels.size()));
}
BENCHMARK(BM_UploadImage)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) { return relume::bench::run_benchmarks(argc, argv); }
