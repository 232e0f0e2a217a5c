// What every subcommand shares: the message prefix, warnings, and the flags of commands that write.
#include <cstdio>
#include <optional>

#include <CLI/CLI.hpp>

#include "cli/commands.h"

namespace relume::cli {

namespace {
std::string g_prefix = "relume";
}

void set_command_name(const std::string& name) { g_prefix = name.empty() ? "relume" : "relume " + name; }

const std::string& command_prefix() { return g_prefix; }

void warn(bool no_warnings, const std::string& text) {
  if (!no_warnings) std::fprintf(stderr, "%s: warning: %s\n", g_prefix.c_str(), text.c_str());
}

void add_output_flags(CLI::App& command, OutputFlags& flags) {
  command.add_flag("-q,--quiet", flags.quiet, "No progress or statistics (warnings still print)");
  command.add_flag("--no-warnings", flags.no_warnings, "Do not print warnings");
  command.add_flag("--force", flags.force,
                   "Replace --out even when Relume did not write it (a folder or file of yours is deleted)");
}

view::Placement placement_option(const std::string& option, view::Placement scene_placement) {
  if (option.empty()) return scene_placement;
  if (std::optional<view::Placement> p = view::parse_placement(option)) return *p;
  throw Error(ErrorKind::usage, "--placement " + option + ": expected pixel or exact");
}

}  // namespace relume::cli
