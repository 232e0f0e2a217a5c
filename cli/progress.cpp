#include "cli/progress.h"

#include <cstdio>

#include <unistd.h>

#include "cli/commands.h"

namespace relume::cli {

namespace {

std::string seconds(double s) {
  char text[32];
  if (s < 60.0)
    std::snprintf(text, sizeof text, "%.1f s", s);
  else
    std::snprintf(text, sizeof text, "%d min %02d s", int(s) / 60, int(s) % 60);
  return text;
}

}  // namespace

ProgressReporter::ProgressReporter(std::string command, bool enabled)
    : command_(std::move(command)), enabled_(enabled), terminal_(::isatty(STDERR_FILENO) != 0) {}

ProgressReporter::~ProgressReporter() { finish(); }

void ProgressReporter::operator()(const prerender::ProgressStep& step) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (step.phase != phase_) {
    finish();
    phase_ = step.phase;
    unit_ = step.unit;
    start_ = now;
    last_draw_ = {};
  }
  done_ = step.done;
  total_ = step.total;
  if (total_ > 0 && done_ >= total_) {  // a phase that is complete ends here, before whatever follows it
    finish();
    return;
  }
  // A terminal is redrawn at most 10 times a second.
  if (terminal_ && now - last_draw_ > std::chrono::milliseconds(100)) {
    last_draw_ = now;
    draw(false);
  }
}

void ProgressReporter::warn(bool no_warnings, const std::string& text) {
  const bool drawing = enabled_ && terminal_ && !phase_.empty();
  if (drawing && !no_warnings) std::fprintf(stderr, "\r\033[K");
  cli::warn(no_warnings, text);
  if (drawing && !no_warnings) draw(false);
}

void ProgressReporter::finish() {
  if (!enabled_ || phase_.empty()) return;
  draw(true);
  phase_.clear();
}

void ProgressReporter::draw(bool final_line) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string line =
      command_ + ": " + phase_ + " " + std::to_string(done_) + "/" + std::to_string(total_) + " " + unit_;
  if (terminal_) {
    constexpr size_t kWidth = 30;
    const size_t filled = total_ ? kWidth * std::min(done_, total_) / total_ : 0;
    line = command_ + ": " + phase_ + " [" + std::string(filled, '#') + std::string(kWidth - filled, ' ') + "] " +
           std::to_string(done_) + "/" + std::to_string(total_) + " " + unit_;
  }
  line += ", " + seconds(elapsed);
  if (!final_line && done_ > 0 && done_ < total_)
    line += ", about " + seconds(elapsed / double(done_) * double(total_ - done_)) + " left";
  if (terminal_)
    std::fprintf(stderr, "\r%s\033[K%s", line.c_str(), final_line ? "\n" : "");
  else if (final_line)
    std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

}  // namespace relume::cli
