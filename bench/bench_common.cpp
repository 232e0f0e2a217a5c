// relume-bench's shared pieces (bench_common.h).
#include "bench/bench_common.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <memory>
#include <regex>
#include <thread>

#include "relume/error.h"

namespace relume::bench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kMarker = ".relume-bench";

std::string first_match(const std::string& text, const std::string& pattern) {
  std::smatch m;
  return std::regex_search(text, m, std::regex(pattern)) ? m[1].str() : std::string();
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buf;
}

}  // namespace

std::string read_first_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  return line;
}

#if RELUME_BENCH_GL2
gl2::Context* gl2_context(std::string* error) {
  static std::unique_ptr<gl2::Context> context;
  static std::string failure;
  static bool tried = false;
  if (!tried) {
    tried = true;
    try {
      context = std::make_unique<gl2::Context>();
    } catch (const std::exception& e) {
      failure = e.what();
      std::fprintf(stderr, "relume-bench: no GL2 path: %s\n", e.what());
    }
  }
  if (error) *error = failure;
  return context.get();
}
#endif

json machine_block(const gpu::Device& device, bool validation, bool gl2_wanted) {
  const gpu::DeviceInfo& info = device.info();
  const char* threads = std::getenv("LP_NUM_THREADS");
  json m = {{"device", info.name},
            {"driver", info.driver_name},
            {"driver_info", info.driver_info},
            {"mesa", first_match(info.driver_info, "Mesa ([0-9][^ ]*)")},
            {"llvm", first_match(info.name, "LLVM ([0-9][0-9.]*)")},
            {"vulkan_api", std::to_string(VK_API_VERSION_MAJOR(info.api_version)) + "." +
                               std::to_string(VK_API_VERSION_MINOR(info.api_version)) + "." +
                               std::to_string(VK_API_VERSION_PATCH(info.api_version))},
            {"LP_NUM_THREADS", threads ? threads : "unset (llvmpipe: one per core)"},
            {"hardware_threads", std::thread::hardware_concurrency()},
            {"cpu", cpu_model()},
            {"date", utc_now()},
            {"load_average_start", read_first_line("/proc/loadavg")},
            {"malloc_trim_threshold", info.type == VK_PHYSICAL_DEVICE_TYPE_CPU
                                          ? "256 MiB (CPU device: as relume render, platform::tune_allocator_for)"
                                          : "glibc default"},
            {"validation", validation}};
#if RELUME_BENCH_GL2
  std::string error = "no GL2 path was asked for";
  if (gl2::Context* gl = gl2_wanted ? gl2_context(&error) : nullptr)
    m["GL_RENDERER"] = gl->renderer(), m["GL_VERSION"] = gl->version();
  else
    m["GL_RENDERER"] = "unavailable: " + error, m["GL_VERSION"] = nullptr;
#else
  m["GL_RENDERER"] = "not built: relume_gl2 did not link when this program was configured";
  m["GL_VERSION"] = nullptr;
#endif
  return m;
}

// ---- output ----

void prepare_out_dir(const fs::path& dir) {
  if (fs::exists(dir)) {
    if (!fs::is_directory(dir))
      throw Error(ErrorKind::input, dir.string() + ": exists and is not a folder; name a new or empty folder");
    if (!fs::is_empty(dir) && !fs::exists(dir / kMarker))
      throw Error(ErrorKind::input, dir.string() + ": is not empty and was not written by relume-bench (no " + kMarker +
                                        " file in it); name a new or empty folder");
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  std::ofstream marker(dir / kMarker, std::ios::trunc);
  marker << "Written by relume-bench: its next run may replace results.json, results.md, chart.png and images/ here.\n";
  if (ec || !marker.flush()) throw Error(ErrorKind::io, dir.string() + ": cannot be written");
}

void write_text(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.flush()) throw Error(ErrorKind::io, tmp.string() + ": cannot be written");
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) throw Error(ErrorKind::io, file.string() + ": cannot be written (" + ec.message() + ")");
}

CpuImage reference_image(const runtime::ReferenceFrame& ref, const CpuImage* against) {
  CpuImage out = CpuImage::make(ref.width, ref.height, 4, PixelType::u8);
  for (uint32_t y = 0; y < ref.height; ++y)
    for (uint32_t x = 0; x < ref.width; ++x)
      for (uint32_t ch = 0; ch < 4; ++ch) {
        double v = ch == 3 ? 255.0 : ref.display[size_t(y) * ref.width + x][int(ch)];
        if (against && ch < 3) v = 32.0 * std::abs(against->u8(x, y, ch) - v);
        out.pixel(x, y)[ch] = std::byte(uint8_t(std::clamp(std::lround(v), 0l, 255l)));
      }
  return out;
}

std::vector<lighting::PointLight> range_limited_lights(uint32_t count, const runtime::FrameView& view, uint32_t width,
                                                       uint32_t height) {
  uint64_t state = 0x5EED0000ull + count;
  auto next = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) / double(1ull << 53);
  };
  const double a = view.angle_deg * M_PI / 180.0;
  std::vector<lighting::PointLight> lights;
  for (uint32_t i = 0; i < count; ++i) {
    // A screen point and a height, back to world space (docs/CONVENTIONS.md): sx = (x + y)/sqrt 2,
    // sy = (y - x)/sqrt 2 sin a + z cos a, relative to the view centre.
    const double sx = (next() - 0.5) * width / view.zoom, sy = (next() - 0.5) * height / view.zoom;
    const double z = 30.0 + 80.0 * next();
    const double sum = sx * std::sqrt(2.0), diff = (sy - z * std::cos(a)) * std::sqrt(2.0) / std::sin(a);
    lighting::PointLight l;
    l.position = view.centre + glm::dvec3((sum - diff) / 2.0, (sum + diff) / 2.0, z);
    l.colour = {float(0.3 + 0.7 * next()), float(0.3 + 0.7 * next()), float(0.3 + 0.7 * next())};
    l.intensity = float(std::min(1.0, 60.0 / count));
    l.falloff = lighting::Falloff::inverse_square;
    l.k = 0.0004f;
    l.range = float(96.0 + 96.0 * next());
    lights.push_back(l);
  }
  return lights;
}

}  // namespace relume::bench
