#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <new>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "engine/core/limits.h"
#include "engine/gpu/abandon.h"
#include "relume/error.h"

namespace {

using namespace relume::cli;

// The one mapping from what went wrong to the exit code README.md documents.
int exit_code(relume::ErrorKind kind) {
  switch (kind) {
    case relume::ErrorKind::usage: return kUsage;
    case relume::ErrorKind::input: return kBadInput;
    case relume::ErrorKind::gpu: return kGpuError;
    case relume::ErrorKind::io: return kIoError;
  }
  return kInternalError;
}

// The word of a command line that names the subcommand: the first that is neither a global option nor
// the value of one (CLI11's own option table says which options take a value), or "" if none. Known
// before parsing, so that even a parse error names the command it is about.
std::string named_command(const CLI::App& app, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.empty() || arg[0] != '-') return arg;
    if (arg.find('=') != std::string::npos) continue;  // --device=1
    const CLI::Option* option = app.get_option_no_throw(arg);
    if (option && option->get_items_expected_min() > 0) ++i;  // --device 1: skip the value
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Relume: real 3D lighting for 2D games (pre-rendered sprites lit on the GPU)", "relume"};
  app.set_version_flag("--version", std::string("relume ") + RELUME_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 ok, 1 bad input (or an output Relume will not replace), 2 usage, 3 GPU or driver "
      "error, 4 I/O error, 5 internal error.");

  GlobalOptions global;
  app.add_flag("--validation", global.validation,
               "Enable the Khronos validation layers (also RELUME_VALIDATION=1); a missing layer is an error");
  app.add_option("--device", global.device,
                 "Vulkan device to use: its index in `relume info` or part of its name (also RELUME_DEVICE)");

  app.add_option("--limit", global.limits,
                 "Raise or lower a limit on inputs, NAME=VALUE (K, M, G suffixes; repeatable; also RELUME_LIMITS=\"NAME=VALUE,...\"): " +
                     relume::to_string(relume::Limits{}))
      ->type_name("NAME=VALUE");

  app.add_subcommand("info", "List the Vulkan devices, the one chosen and why, its driver and limits");

  DemoOptions demo;
  add_demo_command(app, demo);
  RenderOptions render;
  add_render_command(app, render);
  ViewOptions view;
  add_view_command(app, view);
  PrerenderCommand prerender;
  add_prerender_command(app, prerender);

  const std::string command = named_command(app, argc, argv);
  set_command_name(command);
  bool known = command.empty();
  for (const CLI::App* sub : app.get_subcommands({})) known |= sub->get_name() == command;
  if (!known) {
    std::string names;
    for (const CLI::App* sub : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
    std::fprintf(stderr, "relume: unknown command '%s'; the commands are %s (relume --help describes them)\n",
                 command.c_str(), names.c_str());
    return kUsage;
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --help-all, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s (relume %s--help lists the options)\n", command_prefix().c_str(), e.what(),
                 command.empty() ? "" : (command + " ").c_str());
    return kUsage;
  }

  try {
    // Before anything is read: every reader checks its input against these.
    relume::Limits limits;
    if (const char* env = std::getenv("RELUME_LIMITS")) limits = relume::parse_limits(env, limits, "RELUME_LIMITS");
    for (const std::string& entry : global.limits) limits = relume::parse_limits(entry, limits, "--limit");
    relume::set_current_limits(limits);
    if (app.got_subcommand("info")) return run_info(global);
    if (app.got_subcommand("demo")) return run_demo(global, demo);
    if (app.got_subcommand("prerender")) return run_prerender(global, prerender);
    if (app.got_subcommand("render")) return run_render(global, render);
    if (app.got_subcommand("view")) return run_view(global, view);
  } catch (const relume::Error& e) {
    const bool gpu = e.kind() == relume::ErrorKind::gpu;
    std::fprintf(stderr, "%s: %s%s\n", command_prefix().c_str(), gpu ? "GPU or driver error: " : "", e.what());
    // After a timeout or a lost device the driver may still be running our work on its own threads:
    // end the process here, without the library teardown of a normal exit pulling the driver from
    // under them (engine/gpu/abandon.h).
    if (relume::gpu::gpu_abandoned()) {
      std::fflush(nullptr);
      std::_Exit(exit_code(e.kind()));
    }
    return exit_code(e.kind());
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "%s: %s\n", command_prefix().c_str(), e.what());
    return kIoError;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: out of memory\n", command_prefix().c_str());
    return kInternalError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error (please report it): %s\n", command_prefix().c_str(), e.what());
    return kInternalError;
  }
  return kUsage;
}
