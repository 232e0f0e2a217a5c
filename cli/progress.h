// Progress of a long job on stderr. On a terminal: one bar per phase, redrawn in place, with the
// elapsed time and an estimate of what is left. Elsewhere (a log, a pipe): one line when a phase ends.
// Silent with --quiet; warnings and errors are not progress and print regardless.
#pragma once

#include <chrono>
#include <string>

#include "prerender/prerender.h"

namespace relume::cli {

class ProgressReporter {
 public:
  // `command` prefixes every line ("relume prerender"); `enabled` is false for --quiet.
  ProgressReporter(std::string command, bool enabled);
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  void operator()(const prerender::ProgressStep& step);
  // A callback for prerender_sprite() and the like; valid while this reporter lives.
  prerender::Progress callback() {
    return [this](const prerender::ProgressStep& step) { (*this)(step); };
  }
  // A warning on a line of its own: a bar being drawn is cleared first and redrawn after it.
  void warn(bool no_warnings, const std::string& text);
  // Ends the current phase (its line is printed) without starting another; a phase also ends by itself
  // when its last step arrives.
  void finish();

 private:
  void draw(bool final_line);

  std::string command_;
  bool enabled_ = false;
  bool terminal_ = false;
  std::string phase_;
  std::string unit_;
  size_t done_ = 0, total_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace relume::cli
