// The subcommands of the `relume` executable; each returns the process exit code.
#pragma once

#include <filesystem>
#include <string>

#include "prerender/prerender.h"

namespace CLI {
class App;
}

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

// What the CLI parses for `relume prerender`, turned into PrerenderOptions by run_prerender().
struct PrerenderCommand {
  CLI::App* app = nullptr;
  prerender::PrerenderOptions options;
  std::string up_axis = "y";
  uint32_t facings = 8;
  std::string size = "128x96";
  double pixels_per_unit = 0.0;
  std::string animation;
  std::filesystem::path texture;
  std::string normal_encoding = "octahedral16";
  std::string offset_encoding = "rgb16-box";
  std::string compat;
  bool quiet = false;
};
void add_prerender_command(CLI::App& app, PrerenderCommand& command);
int run_prerender(const GlobalOptions& global, PrerenderCommand& command);

}  // namespace relume::cli
