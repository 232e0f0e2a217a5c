// Peak memory of `relume prerender` against its number of views (facings x animation frames), with the
// resolved views kept for encoding (--resident-mib large) and with each view rendered twice instead
// (--resident-mib 0). Each run is a child process; its peak resident set comes from wait4, its time from
// the wall clock. Prints a Markdown table (docs/PERFORMANCE.md has one).
//   VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json build/bench/relume_bench_prerender_memory
//       [--size 256x256] [--fps 1,2,4,8]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace {

namespace fs = std::filesystem;

struct Run {
  double peak_mib = 0.0, seconds = 0.0;
  size_t views = 0;
};

Run prerender(const std::string& size, const std::string& fps, const std::string& resident_mib, const fs::path& out) {
  const std::string model = RELUME_SHARED_DIR "/models/CesiumMan/glTF-Binary/CesiumMan.glb";
  std::vector<std::string> args = {RELUME_CLI, "prerender", model, "--out", out.string(), "--size", size,
                                   "--facings", "8", "--animation", "all", "--fps", fps, "--resident-mib",
                                   resident_mib, "--force"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const fs::path log = out.string() + ".log";
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&files, 1, "/dev/null", O_WRONLY, 0);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], &files, nullptr, argv.data(), environ) != 0) {
    std::perror("posix_spawn");
    std::exit(3);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  posix_spawn_file_actions_destroy(&files);
  Run run;
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.peak_mib = double(usage.ru_maxrss) / 1024.0;  // kilobytes on Linux
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "relume prerender failed (see %s)\n", log.c_str());
    std::exit(3);
  }
  // "relume prerender: N views..." on stderr.
  FILE* f = std::fopen(log.c_str(), "r");
  char line[512];
  while (f && std::fgets(line, sizeof line, f))
    if (std::sscanf(line, "relume prerender: %zu views", &run.views) == 1) break;
  if (f) std::fclose(f);
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  std::string size = "256x256";
  std::vector<std::string> fps_list = {"1", "2", "4", "8"};
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--size") {
      size = value;
    } else if (key == "--fps") {
      fps_list.clear();
      for (size_t at = 0; at <= value.size();) {
        const size_t comma = std::min(value.find(',', at), value.size());
        fps_list.push_back(value.substr(at, comma - at));
        at = comma + 1;
      }
    } else {
      std::fprintf(stderr, "usage: %s [--size WxH] [--fps 1,2,4]\n", argv[0]);
      return 2;
    }
  }
  const fs::path work = fs::temp_directory_path() / ("relume-bench-memory-" + std::to_string(::getpid()));
  fs::create_directories(work);
  std::printf("CesiumMan, %s, 8 facings, its walk at each fps: peak resident memory and wall time of "
              "`relume prerender`\n\n",
              size.c_str());
  std::printf("| fps | views | views kept: peak MiB | s | each view rendered twice: peak MiB | s |\n");
  std::printf("| --- | --- | --- | --- | --- | --- |\n");
  for (const std::string& fps : fps_list) {
    const Run kept = prerender(size, fps, "65536", work / "kept");
    const Run twice = prerender(size, fps, "0", work / "twice");
    std::printf("| %s | %zu | %.0f | %.1f | %.0f | %.1f |\n", fps.c_str(), kept.views, kept.peak_mib, kept.seconds,
                twice.peak_mib, twice.seconds);
    std::fflush(stdout);
  }
  fs::remove_all(work);
  return 0;
}
