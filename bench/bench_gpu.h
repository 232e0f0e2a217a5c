// What every benchmark program shares: one Vulkan device for the whole run, and a main() that
// prints the device and driver beside every result.
#pragma once

#include <benchmark/benchmark.h>

#include "engine/gpu/context.h"

namespace relume::bench {

struct Gpu {
  gpu::Instance instance{{}};
  gpu::Device device{instance, {}};
};

inline Gpu& gpu() {
  static Gpu g;
  return g;
}

inline int run_benchmarks(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const gpu::DeviceInfo& info = gpu().device.info();
  benchmark::AddCustomContext("device", info.name);
  benchmark::AddCustomContext("driver", info.driver_name + " " + info.driver_info);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace relume::bench
