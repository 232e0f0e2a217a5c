// The subcommands of the `relume` executable; each returns the process exit code.
#pragma once

#include <filesystem>
#include <string>

namespace relume::cli {

// Exit codes shared by every subcommand.
enum ExitCode : int { kOk = 0, kBadInput = 1, kUsage = 2, kGpuError = 3 };

struct GlobalOptions {
  bool validation = false;
  std::string device;  // index or part of the name
};

int run_info(const GlobalOptions& global);

struct DemoOptions {
  std::filesystem::path out = "out/demo.png";
  uint32_t width = 1024;
  uint32_t height = 768;
  bool window = false;
  uint32_t frames = 0;                // window: stop after this many frames (0 = until closed)
  std::filesystem::path screenshot;   // window: save the last frame here
};

int run_demo(const GlobalOptions& global, const DemoOptions& options);

}  // namespace relume::cli
