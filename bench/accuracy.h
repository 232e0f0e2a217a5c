// `relume-bench accuracy`: every choice that trades accuracy for speed or memory, side by side, against
// one reference: the double-precision lighting model evaluated on the pre-renderer's unquantised float
// layers of the same models, placed exactly (issue 11). See accuracy.cpp for the method.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace relume::bench {

struct AccuracyOptions {
  std::filesystem::path out = "bench-results/accuracy";
  uint32_t frames = 30;  // measured frames per row (after 3 warm-up rounds)
  bool quick = false;    // a smoke run: 3 frames per row, at 512x384
  bool images = false;   // also each row's frame and |difference| x 32 against its reference, in images/
  std::vector<std::string> scenes = {"benchmark", "models", "many-lights"};
};

// Writes accuracy.md, accuracy.json, pareto-time.png and pareto-bytes.png into options.out (and the
// pre-rendered sprites under sprites/). Returns the exit code; throws relume::Error.
int run_accuracy(const AccuracyOptions& options);

}  // namespace relume::bench
