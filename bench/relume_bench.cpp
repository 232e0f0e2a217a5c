// relume-bench: every rendering path of the paper's benchmark in one run, side by side, each speed
// beside its error against the double-precision whole-frame reference (issue 10).
//
//   VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json build/bench/relume-bench [--out DIR]
//   ... --quick --scene map --resolution 1024x768 --lights 2d6p     a short smoke run
//
// Configurations: scene x resolution x light set (each filterable with a comma list):
//   --scene       map (the paper's testMap.yaml as `relume render` loads it), benchmark (DESIGN.md's
//                 scene: scene::benchmark_map, ground tiles filling the screen plus a sparse second layer)
//   --resolution  1024x768, 1920x1080
//   --lights      4d8p, 2d6p (the paper's two measured sets: directional + point lights of
//                 scene_from_paper_map, moving along fixed paths, frame n in round n), 100p, 1000p (that many
//                 range-limited inverse-square point lights, fixed, spread over the visible scene, plus the
//                 paper's 2 directional), 2d6p-s1 and 2d6p-s4 (the paper's 2 + 6 with the first 1 or 4
//                 point lights casting shadows: what shadows cost; the GL2 paths have none)
//   --paths       gl2-<variant> for each gl2::kVariants (the paper's GL2 renderer step by step), vk-default,
//                 vk-instance, vk-full-screen, vk-tile-lists, vk-all-lights (RendererDesc changed one at a
//                 time); "gl2" or "vk" selects a family
// Method: per configuration the reference of frame 0 first; each path renders frame 0, which is read back
// and compared with it; then --warmup rounds and --frames measured rounds. In a round every path renders
// the same frame, in an order that alternates (ABC, CBA, ...), so drift in machine load hits all alike.
// Time: Vulkan record + submit + wait (OffscreenTarget::render, no readback), GL2 gl2::Renderer::render
// (issue + glFinish). A GL2 variant runs only light sets it holds (gl2::light_limits); 100 and 1,000
// lights run on Vulkan only: the paper's renderer holds at most 4 + 8.
// Output into --out (default bench-results/): results.json, results.md (also printed), chart.png (and with
// --images, frame 0 of every path beside the reference and their difference x 32, in images/). The
// folder must be new, empty or one this program wrote (it holds a .relume-bench file): nothing else is
// overwritten. Exit codes as `relume`: 0 ok, 1 the folder is refused, 2 usage, 3 GPU/driver (also: the
// validation layers, when on, reported errors), 4 I/O, 5 internal.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/accuracy.h"
#include "bench/bench_common.h"
#include "bench/chart.h"
#include "engine/gpu/context.h"
#include "engine/gpu/target.h"
#include "engine/platform/host_memory.h"
#include "engine/runtime/reference_frame.h"
#include "engine/runtime/renderer.h"
#include "engine/runtime/scene_runtime.h"
#include "engine/scene/paper_map.h"
#include "engine/scene/scene.h"
#if RELUME_BENCH_GL2
#include "bench/gl2/gl2_renderer.h"
#endif

namespace {

using namespace relume;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;
using bench::ms_since;
using bench::machine_block;
using bench::prepare_out_dir;
using bench::read_first_line;
using bench::write_text;
using bench::reference_image;
using bench::range_limited_lights;
#if RELUME_BENCH_GL2
using bench::gl2_context;
#endif

constexpr VkFormat kFormat = VK_FORMAT_R8G8B8A8_UNORM;  // what `relume render` draws into
const fs::path kMapFile = fs::path(RELUME_SHARED_DIR) / "seed-assets/maps/testMap.yaml";


// ---- what is measured ----

struct Resolution {
  std::string name;
  uint32_t width = 0, height = 0;
};
const Resolution kResolutions[] = {{"1024x768", 1024, 768}, {"1920x1080", 1920, 1080}};

struct LightSpec {
  std::string name;
  uint32_t directional = 0, point = 0;  // the paper's sets (scene_from_paper_map)
  uint32_t range_limited = 0;           // > 0: that many inverse-square point lights + 2 directional
  uint32_t shadowed = 0;                // the first this many point lights cast shadows (Vulkan only)
  std::string describe() const {
    if (range_limited)
      return std::to_string(range_limited) + " range-limited inverse-square point lights (fixed) + 2 directional";
    return std::to_string(directional) + " directional + " + std::to_string(point) +
           " point lights (the paper's, squared falloff, moving)" +
           (shadowed ? ", " + std::to_string(shadowed) + " of them casting shadows" : std::string());
  }
};
const LightSpec kLightSpecs[] = {{"4d8p", 4, 8, 0},      {"2d6p", 2, 6, 0},      {"100p", 2, 0, 100},
                                 {"1000p", 2, 0, 1000},  {"2d6p-s1", 2, 6, 0, 1}, {"2d6p-s4", 2, 6, 0, 4}};

const char* const kScenes[] = {"map", "benchmark"};

struct VulkanMode {
  const char* name;
  runtime::RendererDesc desc;
};
const VulkanMode kVulkanModes[] = {
    {"vk-default", {}},
    {"vk-instance", {.object_path = runtime::ObjectPath::instance_buffer}},
    {"vk-full-screen", {.lighting_bounds = runtime::LightingBounds::full_screen}},
    {"vk-tile-lists", {.light_loop = runtime::LightLoop::tile_lists}},
    {"vk-all-lights", {.light_loop = runtime::LightLoop::all_lights}},
};

std::vector<std::string> all_path_names() {
  std::vector<std::string> names;
#if RELUME_BENCH_GL2
  for (gl2::Variant v : gl2::kVariants) names.push_back("gl2-" + std::string(gl2::name(v)));
#endif
  for (const VulkanMode& m : kVulkanModes) names.push_back(m.name);
  return names;
}

// One frame of one path.
struct Sample {
  double ms = 0.0, cpu_ms = 0.0;
  uint32_t draws = 0, binds = 0;
  uint64_t bytes_uploaded = 0;
  uint64_t px_gbuffer = 0, px_lighting = 0, px_forward = 0, px_total = 0;
};

struct Path {
  std::string name, family;  // family: "vulkan" | "gl2"
  std::function<Sample(const runtime::FrameDesc&, const runtime::CpuFrameDesc&)> render;
  std::function<CpuImage()> read_color;  // the last frame rendered
  std::vector<Sample> samples;
  uint32_t frame_cap = 0;  // > 0: measured on this many frames only (a path slower than --slow-ms)
  runtime::FrameError error;
  uint32_t lights_dropped = 0;
};

struct Options {
  fs::path out = "bench-results";
  uint32_t frames = 200, warmup = 5;
  bool quick = false;
  bool images = false;  // frame 0 of every path, the reference and |difference| x 32 as PNGs in out/images
  std::vector<std::string> scenes{std::begin(kScenes), std::end(kScenes)};
  std::vector<std::string> resolutions{"1024x768", "1920x1080"};
  std::vector<std::string> lights{"4d8p", "2d6p", "100p", "1000p", "2d6p-s1", "2d6p-s4"};
  std::vector<std::string> paths;  // empty: every path
  // A path whose first frame takes longer (every light at every pixel with 1,000 lights: ~17 s at
  // 1920x1080) is measured on slow_frames frames, so the whole table stays under an hour.
  double slow_ms = 1000.0;
  uint32_t slow_frames = 10;
};

bool wanted(const Options& o, const std::string& path, const std::string& family) {
  if (o.paths.empty()) return true;
  const std::string group = family == "vulkan" ? "vk" : "gl2";
  return std::find(o.paths.begin(), o.paths.end(), path) != o.paths.end() ||
         std::find(o.paths.begin(), o.paths.end(), group) != o.paths.end();
}

bool any_gl2_wanted(const Options& o) {
  return o.paths.empty() ||
         std::any_of(o.paths.begin(), o.paths.end(), [](const std::string& p) { return p.rfind("gl2", 0) == 0; });
}

// ---- scenes and lights ----

// The scene and the map it was built from (the light sets are rebuilt from the map: their orbits
// depend on its size and centre).
struct SceneSetup {
  scene::PaperMap map;
  std::unique_ptr<runtime::SceneRuntime> runtime;
};

SceneSetup load_scene(const gpu::Device& device, const std::string& kind, const Resolution& res) {
  SceneSetup s;
  const scene::PaperMap paper = scene::read_paper_map_yaml(kMapFile);
  // Enough cells to fill the screen (paper_map.h): a benchmark scene per resolution, as the paper's.
  s.map = kind == "map" ? paper : scene::benchmark_map(paper, res.width / 128 + 2, res.height / 32 + 4);
  scene::PaperSceneOptions options;
  options.seed_assets = "..";  // sprite paths relative to maps/, as runtime::read_scene_file does
  // The paper's clip boxes (its cull-pixels row) in the frame every path draws: GL2 variants before
  // cull-pixels ignore them, as the paper's did; from cull-pixels on, and in Vulkan, they cut.
  options.cull_hidden_sides = true;
  s.runtime = std::make_unique<runtime::SceneRuntime>(device, scene::scene_from_paper_map(s.map, options), kMapFile);
  return s;
}

scene::SceneLights paper_lights(const scene::PaperMap& map, uint32_t directional, uint32_t point) {
  scene::PaperSceneOptions options;
  options.directional_lights = directional;
  options.point_lights = point;
  return scene::scene_from_paper_map(map, options).lights;
}


// ---- paths ----

void add_vulkan_paths(std::vector<Path>& paths, const gpu::Device& device, const runtime::SceneRuntime& rt,
                      const Resolution& res, const Options& o) {
  for (const VulkanMode& m : kVulkanModes) {
    if (!wanted(o, m.name, "vulkan")) continue;
    runtime::RendererDesc desc = m.desc;
    desc.color_format = kFormat;
    desc.frames_in_flight = 1;  // each frame is waited for: slot 0 is always free
    auto renderer = std::make_shared<runtime::Renderer>(device, rt.pages(), desc);
    auto target = std::make_shared<gpu::OffscreenTarget>(
        device, gpu::OffscreenDesc{.width = res.width, .height = res.height, .color_format = kFormat});
    Path p{m.name, "vulkan"};
    p.render = [renderer, target](const runtime::FrameDesc& f, const runtime::CpuFrameDesc&) {
      runtime::FrameStats stats;
      const auto t0 = Clock::now();
      target->render([&](VkCommandBuffer cmd, const gpu::FrameTarget& t) { stats = renderer->record(cmd, t, f); });
      Sample s{ms_since(t0), stats.cpu_ms, stats.draws, stats.page_binds, stats.bytes_uploaded};
      s.px_gbuffer = stats.gbuffer_pixels, s.px_lighting = stats.lighting_pixels, s.px_forward = stats.forward_pixels;
      s.px_total = s.px_gbuffer + s.px_lighting + s.px_forward;
      return s;
    };
    p.read_color = [target] { return target->read_color(); };
    paths.push_back(std::move(p));
  }
}

struct Skip {
  std::string path, reason;
};

#if RELUME_BENCH_GL2
// One GL context for the whole run; its failure is reported once and the GL2 paths are skipped.

void add_gl2_paths(std::vector<Path>& paths, std::vector<Skip>& skipped, const runtime::SceneRuntime& rt,
                   const Resolution& res, const LightSpec& lights, const Options& o) {
  if (!any_gl2_wanted(o)) return;
  if (lights.range_limited) {
    skipped.push_back({"gl2-*", "the paper's renderer holds at most 4 + 8 lights"});
    return;
  }
  if (lights.shadowed) {
    skipped.push_back({"gl2-*", "the paper's renderer casts no shadows"});
    return;
  }
  std::vector<const runtime::SpriteTexels*> sprites;
  for (const runtime::SpriteTexels& t : rt.texels()) sprites.push_back(&t);
  for (gl2::Variant v : gl2::kVariants) {
    const std::string name = "gl2-" + std::string(gl2::name(v));
    if (!wanted(o, name, "gl2")) continue;
    std::string error;
    gl2::Context* context = gl2_context(&error);
    if (!context) {
      skipped.push_back({name, "no GL context: " + error});
      continue;
    }
    const gl2::LightLimits limits = gl2::light_limits(v);
    if (lights.directional > limits.directional || lights.point > limits.point) {
      skipped.push_back({name, "holds " + std::to_string(limits.directional) + " + " + std::to_string(limits.point) +
                                   " lights only"});
      continue;
    }
    auto renderer = std::make_shared<gl2::Renderer>(*context, sprites, v, res.width, res.height);
    Path p{name, "gl2"};
    p.render = [renderer](const runtime::FrameDesc&, const runtime::CpuFrameDesc& cpu) {
      const auto t0 = Clock::now();
      const gl2::Gl2Stats stats = renderer->render(cpu);
      Sample s{ms_since(t0), stats.cpu_ms, stats.draws, stats.texture_binds, stats.uniform_bytes};
      s.px_total = stats.pixels_rasterized;
      return s;
    };
    p.read_color = [renderer] { return renderer->read_color(); };
    paths.push_back(std::move(p));
  }
}
#endif

// ---- summaries ----

struct Summary {
  double min = 0, median = 0, mean = 0, max = 0;
};
Summary summarise(std::vector<double> v) {
  Summary s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  s.min = v.front(), s.max = v.back();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / double(n);
  return s;
}

struct Config {
  std::string scene;
  Resolution res;
  LightSpec lights;
  std::vector<Path> paths;
  std::vector<Skip> skipped;
  double reference_ms = 0.0;
  uint32_t objects = 0;
  std::string ratio_base;  // the path (and light set) the ratios divide by; empty: none measured
  double ratio_base_ms = 0.0;
  std::string title() const { return scene + " " + res.name + " " + lights.name; }
};

// The GL2 renderer's final form is the ratios' base: less-lights where it ran, else (4 + 8 lights) the
// last variant that holds them, else (many lights) less-lights on 2 + 6 of the same scene and resolution.
void choose_ratio_base(Config& c, const std::map<std::string, double>& final_2d6p) {
  auto median_of = [&](const std::string& name) -> std::optional<double> {
    for (const Path& p : c.paths)
      if (p.name == name && !p.samples.empty()) {
        std::vector<double> ms;
        for (const Sample& s : p.samples) ms.push_back(s.ms);
        return summarise(ms).median;
      }
    return std::nullopt;
  };
  if (auto m = median_of("gl2-less-lights")) {
    c.ratio_base = "gl2-less-lights", c.ratio_base_ms = *m;
  } else if (auto m2 = median_of("gl2-cull-pixels")) {
    c.ratio_base = "gl2-cull-pixels (less-lights holds only 2 + 6)", c.ratio_base_ms = *m2;
  } else if (auto it = final_2d6p.find(c.scene + " " + c.res.name); it != final_2d6p.end()) {
    c.ratio_base = "gl2-less-lights on 2d6p", c.ratio_base_ms = it->second;
  }
}

json record_of(const Config& c, const Path& p) {
  std::vector<double> ms, cpu;
  for (const Sample& s : p.samples) ms.push_back(s.ms), cpu.push_back(s.cpu_ms);
  const Summary t = summarise(ms), tc = summarise(cpu);
  const Sample last = p.samples.empty() ? Sample{} : p.samples.back();
  json r = {{"scene", c.scene},
            {"resolution", c.res.name},
            {"width", c.res.width},
            {"height", c.res.height},
            {"lights", c.lights.name},
            {"path", p.name},
            {"family", p.family},
            {"frames", p.samples.size()},
            {"ms", {{"min", t.min}, {"median", t.median}, {"mean", t.mean}, {"max", t.max}}},
            {"cpu_ms", {{"median", tc.median}, {"mean", tc.mean}}},
            {"draws", last.draws},
            {p.family == "gl2" ? "texture_binds" : "page_binds", last.binds},
            {"bytes_uploaded", last.bytes_uploaded},
            {"error",
             {{"max_opaque", p.error.max_opaque},
              {"max_translucent", p.error.max_translucent},
              {"max_background", p.error.max_background},
              {"max", p.error.max},
              {"percent_over_1", 100.0 * p.error.share_over_one},
              {"percent_over_half", 100.0 * p.error.share_over_half},
              {"worst_pixel", {p.error.worst_x, p.error.worst_y}}}}};
  if (p.family == "vulkan")
    r["pixels"] = {{"gbuffer", last.px_gbuffer}, {"lighting", last.px_lighting}, {"forward", last.px_forward}};
  else
    r["pixels"] = {{"rasterized", last.px_total}}, r["lights_dropped"] = p.lights_dropped;
  r["ratio_to_gl2_final"] = c.ratio_base_ms > 0.0 ? json(t.median / c.ratio_base_ms) : json(nullptr);
  r["ratio_base"] = c.ratio_base.empty() ? json(nullptr) : json(c.ratio_base);
  return r;
}

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string markdown_table(const Config& c) {
  std::ostringstream md;
  md << "### " << c.title() << "\n\n"
     << c.res.width << "x" << c.res.height << ", " << c.objects << " objects in the scene, " << c.lights.describe()
     << ". Ratio base: " << (c.ratio_base.empty() ? "none (no GL2 path measured)" : c.ratio_base)
     << ". Reference frame: " << format("%.0f", c.reference_ms) << " ms on the CPU.\n\n"
     << "| path | median ms | min | mean | x GL2 final | CPU ms | draws | binds | uploaded KiB | pixels shaded "
        "(G-buffer / lighting / forward; GL2: rasterized) | max error opaque / transl. / bg | % px > 1 |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---:|\n";
  for (const Path& p : c.paths) {
    std::vector<double> ms, cpu;
    for (const Sample& s : p.samples) ms.push_back(s.ms), cpu.push_back(s.cpu_ms);
    const Summary t = summarise(ms);
    const Sample last = p.samples.empty() ? Sample{} : p.samples.back();
    const std::string pixels = p.family == "vulkan"
                                   ? std::to_string(last.px_gbuffer) + " / " + std::to_string(last.px_lighting) +
                                         " / " + std::to_string(last.px_forward)
                                   : std::to_string(last.px_total);
    md << "| " << p.name << " | " << format("%.2f", t.median) << " | " << format("%.2f", t.min) << " | "
       << format("%.2f", t.mean) << " | " << (c.ratio_base_ms > 0 ? format("%.2f", t.median / c.ratio_base_ms) : "-")
       << " | " << format("%.2f", summarise(cpu).median) << " | " << last.draws << " | " << last.binds << " | "
       << format("%.1f", double(last.bytes_uploaded) / 1024.0) << " | " << pixels << " | "
       << format("%.2f", p.error.max_opaque) << " / " << format("%.2f", p.error.max_translucent) << " / "
       << format("%.2f", p.error.max_background) << " | " << format("%.3f", 100.0 * p.error.share_over_one) << " |\n";
  }
  for (const Skip& s : c.skipped)
    md << "\n" << (s.reason.rfind("measured on", 0) == 0 ? "Note: " : "Not run: ") << s.path << " (" << s.reason << ").";
  if (!c.skipped.empty()) md << "\n";
  md << "\n";
  return md.str();
}

bench::ChartDesc chart_of(const std::vector<Config>& configs) {
  bench::ChartDesc chart;
  chart.title = "relume-bench: frame time vs error (dashed: 1 unit; discs GL2, squares Vulkan)";
  chart.x_label = "max error vs reference (8-bit units)";
  chart.y_label = "median frame time (ms)";
  chart.x_mark = 1.0;
  for (const Config& c : configs) {
    bench::ChartPanel panel{c.title(), {}};
    for (const Path& p : c.paths) {
      auto it = std::find_if(chart.series.begin(), chart.series.end(),
                             [&](const bench::ChartSeries& s) { return s.name == p.name; });
      if (it == chart.series.end()) it = chart.series.insert(chart.series.end(), {p.name, p.family == "vulkan"});
      std::vector<double> ms;
      for (const Sample& s : p.samples) ms.push_back(s.ms);
      panel.points.push_back({p.error.max, summarise(ms).median, uint32_t(it - chart.series.begin())});
    }
    chart.panels.push_back(std::move(panel));
  }
  return chart;
}

// ---- the run ----

void run_config(Config& c, const gpu::Device& device, SceneSetup& setup, const Options& o) {
  runtime::SceneRuntime& rt = *setup.runtime;
  rt.scene().lights = c.lights.range_limited ? paper_lights(setup.map, 2, 0)
                                             : paper_lights(setup.map, c.lights.directional, c.lights.point);
  for (uint32_t i = 0; i < c.lights.shadowed && i < rt.scene().lights.point.size(); ++i)
    rt.scene().lights.point[i].shadow = scene::SceneShadow{};
  // Range-limited lights stay where they are; the directional ones are fixed in the paper's sets too.
  lighting::LightSet many;
  if (c.lights.range_limited) {
    const runtime::FrameDesc f0 = rt.frame(0);
    many = *f0.lights;
    many.point = range_limited_lights(c.lights.range_limited, f0.view, c.res.width, c.res.height);
  }
  auto frame_at = [&](uint32_t n) {
    runtime::FrameDesc f = rt.frame(n);
    if (c.lights.range_limited) f.lights = &many;
    return f;
  };
  c.objects = uint32_t(rt.objects().size());

#if RELUME_BENCH_GL2
  add_gl2_paths(c.paths, c.skipped, rt, c.res, c.lights, o);
#else
  if (any_gl2_wanted(o)) c.skipped.push_back({"gl2-*", "relume_gl2 was not built into this program"});
#endif
  add_vulkan_paths(c.paths, device, rt, c.res, o);

  // Frame 0: the reference, and every path's image of it.
  {
    const runtime::FrameDesc f = frame_at(0);
    const runtime::CpuFrameDesc cpu = rt.cpu_frame(f, c.res.width, c.res.height);
    const auto t0 = Clock::now();
    const runtime::ReferenceFrame reference = runtime::render_reference_frame(cpu);
    c.reference_ms = ms_since(t0);
    std::string stem = c.title();
    std::replace(stem.begin(), stem.end(), ' ', '-');
    if (o.images) {
      fs::create_directories(o.out / "images");
      write_image_file(o.out / "images" / (stem + "-reference.png"), reference_image(reference));
    }
    for (Path& p : c.paths) {
      p.render(f, cpu);  // the first frame builds pipelines: the second tells how slow the path is
      if (p.render(f, cpu).ms > o.slow_ms && o.slow_frames < o.frames) {
        p.frame_cap = o.slow_frames;
        c.skipped.push_back({p.name, "measured on " + std::to_string(o.slow_frames) + " frames only: a frame takes over " +
                                         std::to_string(int(o.slow_ms)) + " ms"});
      }
      const CpuImage image = p.read_color();
      p.error = runtime::compare_to_reference(image, reference);
      if (!o.images) continue;
      write_image_file(o.out / "images" / (stem + "-" + p.name + ".png"), image);
      write_image_file(o.out / "images" / (stem + "-" + p.name + "-diff.png"), reference_image(reference, &image));
    }
  }
  std::fprintf(stderr, "relume-bench: %s: reference %.1f s, %zu paths x (%u warm-up + %u frames)\n", c.title().c_str(),
               c.reference_ms / 1e3, c.paths.size(), o.warmup, o.frames);
  // Rounds: every path renders frame n, the order reversed every other round.
  for (uint32_t round = 0; round < o.warmup + o.frames; ++round) {
    const uint32_t n = round < o.warmup ? round : round - o.warmup;
    const runtime::FrameDesc f = frame_at(n);
    const runtime::CpuFrameDesc cpu = rt.cpu_frame(f, c.res.width, c.res.height);
    const std::string* family = nullptr;
    for (size_t j = 0; j < c.paths.size(); ++j) {
      Path& p = c.paths[round % 2 ? c.paths.size() - 1 - j : j];
      if (p.frame_cap && round >= o.warmup && p.samples.size() >= p.frame_cap) continue;
      if (p.frame_cap && round < o.warmup && round > 0) continue;  // one warm-up frame is enough there
      // The first frame after the other API's ran measurably slower (up to 12% on the benchmark scene:
      // the other driver's threads and caches): one unmeasured frame settles it.
      if (family && *family != p.family && round >= o.warmup) p.render(f, cpu);
      family = &p.family;
      const Sample s = p.render(f, cpu);
      if (round >= o.warmup) p.samples.push_back(s);
    }
  }
}

int run(const Options& o) {
  prepare_out_dir(o.out);
  gpu::Instance instance({.app_name = "relume-bench", .message_prefix = "relume-bench"});
  gpu::Device device(instance, {});
  platform::tune_allocator_for(device);  // as `relume render` runs (docs/PERFORMANCE.md)
  json results;
  results["machine"] = machine_block(device, instance.validation_enabled(), any_gl2_wanted(o));
  results["settings"] = {{"frames", o.frames},
                         {"warmup", o.warmup},
                         {"quick", o.quick},
                         {"scenes", o.scenes},
                         {"resolutions", o.resolutions},
                         {"lights", o.lights},
                         {"paths", o.paths.empty() ? all_path_names() : o.paths}};
  std::printf("# relume-bench\n\n%s, %s; %s; LP_NUM_THREADS %s; %u hardware threads; %d measured frames per path\n\n",
              device.info().name.c_str(), device.info().driver_info.c_str(),
              results["machine"]["cpu"].get<std::string>().c_str(),
              results["machine"]["LP_NUM_THREADS"].get<std::string>().c_str(), std::thread::hardware_concurrency(),
              int(o.frames));

  std::vector<Config> configs;
  std::map<std::string, double> final_2d6p;  // "scene resolution" -> gl2-less-lights median on 2d6p
  std::string markdown;
  for (const std::string& scene_name : o.scenes)
    for (const Resolution& res : kResolutions) {
      if (std::find(o.resolutions.begin(), o.resolutions.end(), res.name) == o.resolutions.end()) continue;
      SceneSetup setup = load_scene(device, scene_name, res);
      for (const LightSpec& lights : kLightSpecs) {
        if (std::find(o.lights.begin(), o.lights.end(), lights.name) == o.lights.end()) continue;
        Config c{scene_name, res, lights};
        run_config(c, device, setup, o);
        choose_ratio_base(c, final_2d6p);
        if (lights.name == "2d6p" && c.ratio_base == "gl2-less-lights")
          final_2d6p[scene_name + " " + res.name] = c.ratio_base_ms;
        const std::string table = markdown_table(c);
        std::fputs(table.c_str(), stdout);
        std::fflush(stdout);
        markdown += table;
        // Only what the summaries need outlives the configuration: renderers and targets go now.
        for (Path& p : c.paths) p.render = nullptr, p.read_color = nullptr;
        configs.push_back(std::move(c));
      }
    }

  results["machine"]["load_average_end"] = read_first_line("/proc/loadavg");
  json& records = results["records"] = json::array();
  json& skipped = results["skipped"] = json::array();
  for (const Config& c : configs) {
    for (const Path& p : c.paths) records.push_back(record_of(c, p));
    for (const Skip& s : c.skipped)
      skipped.push_back({{"scene", c.scene},
                         {"resolution", c.res.name},
                         {"lights", c.lights.name},
                         {"path", s.path},
                         {"reason", s.reason}});
  }
  const json& m = results["machine"];
  std::string header = "# relume-bench results\n\n| | |\n|---|---|\n";
  for (const char* key :
       {"device", "driver_info", "mesa", "llvm", "vulkan_api", "GL_RENDERER", "GL_VERSION", "cpu", "hardware_threads",
        "LP_NUM_THREADS", "malloc_trim_threshold", "validation", "date", "load_average_start", "load_average_end"})
    header +=
        std::string("| ") + key + " | " + (m[key].is_string() ? m[key].get<std::string>() : m[key].dump()) + " |\n";
  header += "\n" + std::to_string(o.frames) + " measured frames per path after " + std::to_string(o.warmup) +
            " warm-up rounds, interleaved (ABC, CBA, ...). Time: Vulkan record + submit + wait, GL2 issue + glFinish; "
            "readback excluded. Error: frame 0 against the double-precision reference, 8-bit units.\n\n";
  write_text(o.out / "results.json", results.dump(2) + "\n");
  write_text(o.out / "results.md", header + markdown);
  write_image_file(o.out / "chart.png", bench::draw_chart(chart_of(configs)));
  std::printf("wrote %s, %s, %s\n", (o.out / "results.json").c_str(), (o.out / "results.md").c_str(),
              (o.out / "chart.png").c_str());
  if (instance.validation_enabled() && instance.validation_counts().errors.load() > 0) {
    std::fprintf(stderr, "relume-bench: the validation layers reported %u errors (printed above)\n",
                 instance.validation_counts().errors.load());
    return 3;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"relume-bench: every rendering path side by side, each speed beside its error", "relume-bench"};
  app.add_option("--out", o.out, "output folder (new, empty or relume-bench's own)");
  app.add_option("--frames", o.frames, "measured frames per path")->check(CLI::PositiveNumber);
  app.add_option("--warmup", o.warmup, "warm-up rounds before measuring");
  app.add_option("--slow-ms", o.slow_ms, "a path whose first frame takes longer is measured on --slow-frames frames");
  app.add_option("--slow-frames", o.slow_frames, "frames measured for such a path");
  app.add_flag("--quick", o.quick, "a short smoke run: 10 frames, 1 warm-up round");
  app.add_flag("--images", o.images, "also write frame 0 of every path, the reference and |difference| x 32 (images/)");
  app.add_option("--scene", o.scenes, "map, benchmark")->delimiter(',')->check(CLI::IsMember({"map", "benchmark"}));
  app.add_option("--resolution", o.resolutions, "1024x768, 1920x1080")
      ->delimiter(',')
      ->check(CLI::IsMember({"1024x768", "1920x1080"}));
  app.add_option("--lights", o.lights, "4d8p, 2d6p, 100p, 1000p, 2d6p-s1, 2d6p-s4 (1 or 4 lights casting shadows)")
      ->delimiter(',')
      ->check(CLI::IsMember({"4d8p", "2d6p", "100p", "1000p", "2d6p-s1", "2d6p-s4"}));
  std::vector<std::string> path_names = all_path_names();
  path_names.push_back("vk");
  path_names.push_back("gl2");
  app.add_option("--paths", o.paths, "gl2-<variant>, vk-<mode>, or gl2 / vk for a family")
      ->delimiter(',')
      ->check(CLI::IsMember(path_names));
  bench::AccuracyOptions accuracy;
  CLI::App* accuracy_cmd = app.add_subcommand(
      "accuracy", "speed against error for every encoding and runtime option, against the float-layer reference "
                  "(accuracy.md, accuracy.json, pareto-time.png, pareto-bytes.png)");
  accuracy_cmd->add_option("--out", accuracy.out, "output folder (new, empty or relume-bench's own)")
      ->capture_default_str();
  accuracy_cmd->add_option("--frames", accuracy.frames, "measured frames per row")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  accuracy_cmd->add_flag("--quick", accuracy.quick, "a smoke run: 3 measured frames per row, at 512x384");
  accuracy_cmd->add_flag("--images", accuracy.images,
                         "also write every row's frame, the references and |difference| x 32 (images/)");
  accuracy_cmd->add_option("--scene", accuracy.scenes, "benchmark, models, many-lights")
      ->delimiter(',')
      ->check(CLI::IsMember({"benchmark", "models", "many-lights"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (o.quick) o.frames = 10, o.warmup = 1;
  try {
    if (*accuracy_cmd) return bench::run_accuracy(accuracy);
    return run(o);
  } catch (const Error& e) {
    std::fprintf(stderr, "relume-bench: %s\n", e.what());
    switch (e.kind()) {
      case ErrorKind::usage: return 2;
      case ErrorKind::input: return 1;
      case ErrorKind::gpu: return 3;
      case ErrorKind::io: return 4;
    }
    return 5;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "relume-bench: internal error: %s\n", e.what());
    return 5;
  }
}
