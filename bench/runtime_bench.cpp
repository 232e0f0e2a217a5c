// The runtime's whole frame with per-object data in push constants (ObjectPath::push_constants, the
// default) against the instance buffer (ObjectPath::instance_buffer), and what a push costs.
// docs/PERFORMANCE.md has the figures, the method, the explanation and the conclusion.
//
//   VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json build/bench/relume_bench_runtime
//   ... --benchmark_filter=Frame      the two paths side by side, per scene / resolution / light set
//   LP_NUM_THREADS=0 ... --benchmark_filter='Slope|Push'   per-object and per-draw costs
//   LP_NUM_THREADS=0 perf record -g ... --profile=push,tiny,40      one path only, for a profiler
//
// Families, every one interleaved so machine noise hits both sides alike:
//   Frame/<scene>/<w>x<h>/<lights>  one iteration = one push frame and one instance frame of the same
//       frame number (order alternating ABBA), time = record + submit + wait (OffscreenTarget::render),
//       readback excluded. Counters: medians, min/max, the median of the per-pair ratios push/instance,
//       the recording (CPU) time alone, objects, draws and page binds. Scenes: "map" = the paper's
//       testMap.yaml, "many" = its tiles repeated over 17 x 38 cells, three per stack, which covers
//       1920x1080 (1024x768 shows part of it). Lights: the paper's 4 directional + 8 point and
//       2 + 6 (scene_from_paper_map), and none (ambient only) to split the lighting's share out.
//   Slope/<kind>  frame time against object count (0..2048, on 1024x768, ambient only): the least-
//       squares slope per object for each path, so the fixed costs (lighting pass, clears) cancel.
//       Kinds: full (whole tiles), tiny (each object clipped to a ~3 px box: no raster work, only the
//       draw), same (tiny, every push identical), clipvary (tiny, the clip box differs per object).
//   PushMicro  the engine's textured-quad pipeline (48-byte push block read by both stages, no branch
//       on it), 2000 tiny quads per frame: draw only / firstInstance changing / push 16 B / 48 B
//       changed / 48 B unchanged / 48 B with a vertex-only push range.
//   PushInline the text overlay's pipeline, whose vertex shader branches on a push constant (what
//       lavapipe's uniform inlining looks for): the flag constant vs. flipping every draw.
//
// Own options (before the Google Benchmark ones): --pairs=N (Frame pairs, default 8), --sweeps=N
// (Slope / Push repetitions, default 3), --trim-threshold=MiB (glibc's M_TRIM_THRESHOLD; default: its
// initial 128 KiB, pinned so that results do not depend on what ran before; see PERFORMANCE.md),
// --profile=<push|instance>[,<tiny|full|same|clipvary|many>[,frames]] (no benchmarks: render one path
// only). A markdown summary of every family follows the Google Benchmark output.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include <malloc.h>

#include <benchmark/benchmark.h>

#include "bench_gpu.h"

#include "engine/gpu/context.h"
#include "engine/gpu/pipeline.h"
#include "engine/gpu/target.h"
#include "engine/lighting/light_binning.h"
#include "engine/runtime/renderer.h"
#include "engine/runtime/scene_runtime.h"
#include "engine/runtime/set_layouts.h"
#include "engine/scene/paper_map.h"
#include "engine/scene/scene.h"
#include "relume/push/text_overlay.h"
#include "relume/push/textured_quad.h"
#include "relume_shaders/text_overlay_frag.h"
#include "relume_shaders/text_overlay_vert.h"
#include "relume_shaders/textured_quad_frag.h"
#include "relume_shaders/textured_quad_vert.h"

namespace {

using namespace relume;
using bench::gpu;
using Clock = std::chrono::steady_clock;

constexpr VkFormat kFormat = VK_FORMAT_R8G8B8A8_UNORM;  // what `relume render` draws into
int g_pairs = 8;
int g_sweeps = 3;
int g_trim_mib = 0;  // --trim-threshold=MiB; 0: glibc's initial 128 KiB, pinned

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  double x = p * double(v.size() - 1);
  size_t i = size_t(x);
  double f = x - double(i);
  return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
}
double median(const std::vector<double>& v) { return percentile(v, 0.5); }

// Runs every variant once to warm up, then each benchmark iteration runs all of them in an order that
// alternates direction (ABC CBA ...), so drift in machine load hits every variant alike. Returns the
// samples (ms) per variant.
template <class Frame>
std::vector<std::vector<double>> interleaved(benchmark::State& state, int variants, Frame&& frame) {
  std::vector<std::vector<double>> samples(static_cast<size_t>(variants));
  for (int v = 0; v < variants; ++v) frame(v);
  int sweep = 0;
  for (auto _ : state) {
    double total = 0.0;
    for (int j = 0; j < variants; ++j) {
      int v = sweep % 2 == 0 ? j : variants - 1 - j;
      double t = frame(v);
      samples[size_t(v)].push_back(t);
      total += t;
    }
    state.SetIterationTime(total / 1e3);
    ++sweep;
  }
  return samples;
}

struct Fit {
  double slope = 0.0, intercept = 0.0, r2 = 0.0;
};
Fit least_squares(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  double mx = std::accumulate(x.begin(), x.end(), 0.0) / n, my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  Fit f;
  f.slope = sxx > 0.0 ? sxy / sxx : 0.0;
  f.intercept = my - f.slope * mx;
  f.r2 = sxx > 0.0 && syy > 0.0 ? sxy * sxy / (sxx * syy) : 0.0;
  return f;
}

// ---- scenes ----

std::filesystem::path map_file() { return std::filesystem::path(RELUME_SHARED_DIR) / "seed-assets/maps/testMap.yaml"; }

const scene::PaperMap& paper_map() {
  static const scene::PaperMap map = scene::read_paper_map_yaml(map_file());
  return map;
}

// The paper's tiles repeated over cols x rows cells, `levels` tiles in every stack: level 0 and up
// follow the map's own stack where it has one, other levels take the bottom tile of another cell.
scene::PaperMap repeated_map(uint32_t cols, uint32_t rows, uint32_t levels) {
  const scene::PaperMap& base = paper_map();
  scene::PaperMap m;
  m.width = cols;
  m.height = rows;
  m.tiles = base.tiles;
  m.cells.assign(rows, std::vector<std::vector<uint32_t>>(cols));
  for (uint32_t r = 0; r < rows; ++r)
    for (uint32_t c = 0; c < cols; ++c) {
      const auto& stack = base.cells[r % base.height][c % base.width];
      for (uint32_t l = 0; l < levels; ++l) {
        const auto& other = base.cells[(r + 5 * l) % base.height][(c + 3 * l) % base.width];
        uint32_t tile = l < stack.size() ? stack[l] : (other.empty() ? 0u : other.front());
        m.cells[r][c].push_back(tile);
      }
    }
  for (uint32_t r = rows; r-- > 0;)  // the paper's draw order: farthest row first
    for (uint32_t c = 0; c < cols; ++c)
      for (uint32_t l = 0; l < m.cells[r][c].size(); ++l)
        m.placed.push_back({m.cells[r][c][l], c, r, l, scene::paper_cell_position(c, r, l)});
  return m;
}

// 17 x 38 cells of 128 x 32 px steps cover 1920x1080 (plus the stacks' rise); 1024x768 shows part.
const scene::PaperMap& many_map() {
  static const scene::PaperMap map = repeated_map(17, 38, 3);
  return map;
}

enum class SceneKind { map, many };
const scene::PaperMap& seed_of(SceneKind k) { return k == SceneKind::map ? paper_map() : many_map(); }

scene::Scene scene_for(SceneKind kind, uint32_t directional, uint32_t point) {
  scene::PaperSceneOptions options;
  options.seed_assets = "..";  // sprite paths relative to maps/, as runtime::read_scene_file does
  options.directional_lights = directional;
  options.point_lights = point;
  return scene::scene_from_paper_map(seed_of(kind), options);
}

runtime::SceneRuntime& scene_runtime(SceneKind kind) {
  // The map exactly as `relume render testMap.yaml` loads it; the repeated one from a built Scene.
  gpu();  // the device first, so it outlives these (statics are destroyed in reverse order)
  static std::unique_ptr<runtime::SceneRuntime> map, many;
  std::unique_ptr<runtime::SceneRuntime>& rt = kind == SceneKind::map ? map : many;
  if (!rt)
    rt = kind == SceneKind::map
             ? std::make_unique<runtime::SceneRuntime>(gpu().device, map_file())
             : std::make_unique<runtime::SceneRuntime>(gpu().device, scene_for(kind, 2, 2), map_file());
  return *rt;
}

struct LightConfig {
  const char* name;
  uint32_t directional, point;
};
// The paper's two measured light sets, and none (ambient only) to split the lighting's share out.
constexpr LightConfig kLightConfigs[] = {{"4d8p", 4, 8}, {"2d6p", 2, 6}, {"0d0p", 0, 0}};

runtime::Renderer make_renderer(const runtime::SceneRuntime& rt, runtime::ObjectPath path) {
  return runtime::Renderer(gpu().device, rt.pages(),
                           {.color_format = kFormat, .object_path = path, .frames_in_flight = 1});
}

double render_ms(gpu::OffscreenTarget& target, runtime::Renderer& r, const runtime::FrameDesc& f,
                 runtime::FrameStats& stats) {
  auto t0 = Clock::now();
  target.render([&](VkCommandBuffer cmd, const gpu::FrameTarget& t) { stats = r.record(cmd, t, f); });
  return ms_since(t0);
}

// ---- summaries printed after the run ----

struct FrameRow {
  std::string name;
  uint32_t objects = 0, push_draws = 0, inst_draws = 0, push_binds = 0, inst_binds = 0;
  double push_ms = 0, push_min = 0, push_max = 0, inst_ms = 0, inst_min = 0, inst_max = 0, ratio = 0, push_rec = 0,
         inst_rec = 0;
  int pairs = 0;
};
struct SlopeRow {
  std::string name;
  Fit push, inst;
  double push_draws_per_object = 0, inst_draws_per_object = 0, push_binds_per_object = 0, inst_binds_per_object = 0;
};
std::vector<FrameRow> g_frame_rows;
std::vector<SlopeRow> g_slope_rows;
std::vector<std::pair<std::string, double>> g_micro_rows, g_inline_rows;

// ---- Frame/<scene>/<res>/<lights> ----

void BM_Frame(benchmark::State& state, std::string name, SceneKind kind, uint32_t width, uint32_t height,
              LightConfig lights) {
  runtime::SceneRuntime& rt = scene_runtime(kind);
  rt.scene().lights = scene_for(kind, lights.directional, lights.point).lights;
  gpu::OffscreenTarget target(gpu().device, {.width = width, .height = height, .color_format = kFormat});
  runtime::Renderer push = make_renderer(rt, runtime::ObjectPath::push_constants);
  runtime::Renderer inst = make_renderer(rt, runtime::ObjectPath::instance_buffer);
  runtime::FrameStats ps, is;
  for (int i = 0; i < 2; ++i) {  // pipelines compiled, G-buffers made, caches warm
    render_ms(target, push, rt.frame(0), ps);
    render_ms(target, inst, rt.frame(0), is);
  }
  std::vector<double> push_ms, inst_ms, push_rec, inst_rec, ratio;
  uint32_t frame = 0;
  for (auto _ : state) {
    const bool push_first = frame % 2 == 0;
    double a = 0.0, b = 0.0;
    for (int k = 0; k < 2; ++k) {
      if ((k == 0) == push_first) {
        a = render_ms(target, push, rt.frame(frame), ps);
        push_rec.push_back(ps.cpu_ms);
      } else {
        b = render_ms(target, inst, rt.frame(frame), is);
        inst_rec.push_back(is.cpu_ms);
      }
    }
    push_ms.push_back(a);
    inst_ms.push_back(b);
    ratio.push_back(a / b);
    state.SetIterationTime((a + b) / 1e3);
    ++frame;
  }
  FrameRow row;
  row.name = name;
  row.objects = ps.objects_drawn;
  row.push_draws = ps.draws;
  row.inst_draws = is.draws;
  row.push_binds = ps.page_binds;
  row.inst_binds = is.page_binds;
  row.push_ms = median(push_ms), row.push_min = percentile(push_ms, 0), row.push_max = percentile(push_ms, 1);
  row.inst_ms = median(inst_ms), row.inst_min = percentile(inst_ms, 0), row.inst_max = percentile(inst_ms, 1);
  row.ratio = median(ratio);
  row.push_rec = median(push_rec), row.inst_rec = median(inst_rec);
  row.pairs = int(push_ms.size());
  state.counters["push_ms"] = row.push_ms;
  state.counters["push_min"] = row.push_min;
  state.counters["push_max"] = row.push_max;
  state.counters["inst_ms"] = row.inst_ms;
  state.counters["inst_min"] = row.inst_min;
  state.counters["inst_max"] = row.inst_max;
  state.counters["ratio"] = row.ratio;
  state.counters["push_rec_ms"] = row.push_rec;
  state.counters["inst_rec_ms"] = row.inst_rec;
  state.counters["objects"] = row.objects;
  state.counters["push_draws"] = row.push_draws;
  state.counters["inst_draws"] = row.inst_draws;
  state.counters["push_binds"] = row.push_binds;
  state.counters["inst_binds"] = row.inst_binds;
  g_frame_rows.push_back(row);
}

// ---- Slope/<kind> ----

enum class SlopeKind { full, tiny, same, clipvary };

// max_n objects on a 1024x768 frame of the map's view; the first n of them are the n-object frame.
std::vector<runtime::DrawObject> slope_objects(SlopeKind kind, runtime::SceneRuntime& rt, uint32_t max_n,
                                               const runtime::FrameView& view, int width, int height) {
  std::vector<runtime::SpriteId> sprites;
  for (const runtime::DrawObject& o : rt.objects()) sprites.push_back(o.sprite);
  const lighting::View lv{view.angle_deg, view.centre, view.zoom, width, height};
  uint64_t seed = 0x9E3779B97F4A7C15ull;
  auto next = [&]() {  // deterministic: every run draws the same objects
    seed ^= seed << 13, seed ^= seed >> 7, seed ^= seed << 17;
    return double(seed >> 11) / double(1ull << 53);
  };
  std::vector<runtime::DrawObject> out;
  const double reach = double(width + height);
  while (out.size() < max_n) {
    glm::dvec3 p = view.centre + glm::dvec3((next() - 0.5) * 2.0 * reach, (next() - 0.5) * 2.0 * reach, 0.0);
    glm::dvec2 s = lighting::to_screen(lv, p);
    if (s.x < 8 || s.y < 8 || s.x > width - 8 || s.y > height - 8) continue;
    runtime::DrawObject o{sprites[out.size() % sprites.size()], p, 0.0, {}};
    if (kind != SlopeKind::full) o.clip = runtime::ClipBox{glm::dvec3(-1.0), glm::dvec3(1.0)};
    if (kind == SlopeKind::same) o.position = view.centre, o.sprite = sprites[0];
    if (kind == SlopeKind::clipvary) o.clip->max.x += 0.001 * double(out.size() % 997);
    out.push_back(o);
  }
  return out;
}

void BM_Slope(benchmark::State& state, std::string name, SlopeKind kind) {
  constexpr int kWidth = 1024, kHeight = 768;
  const uint32_t counts[] = {0, 512, 1024, 2048};
  runtime::SceneRuntime& rt = scene_runtime(SceneKind::map);
  gpu::OffscreenTarget target(gpu().device, {.width = kWidth, .height = kHeight, .color_format = kFormat});
  runtime::Renderer push = make_renderer(rt, runtime::ObjectPath::push_constants);
  runtime::Renderer inst = make_renderer(rt, runtime::ObjectPath::instance_buffer);
  runtime::FrameDesc f = rt.frame(0);
  lighting::LightSet ambient_only;
  ambient_only.ambient.colour = glm::vec3(0.1f);
  f.lights = &ambient_only;  // the lighting pass is a fixed cost here; the slope is what objects add
  const std::vector<runtime::DrawObject> objects = slope_objects(kind, rt, counts[3], f.view, kWidth, kHeight);
  runtime::FrameStats ps, is;
  auto frame_of = [&](uint32_t n) {
    runtime::FrameDesc g = f;
    g.objects = std::span<const runtime::DrawObject>(objects.data(), n);
    return g;
  };
  render_ms(target, push, frame_of(counts[3]), ps);
  render_ms(target, inst, frame_of(counts[3]), is);
  std::vector<double> xs_push, ys_push, xs_inst, ys_inst;
  int sweep = 0;
  for (auto _ : state) {
    double total = 0.0;
    for (int j = 0; j < 4; ++j) {
      const uint32_t n = counts[sweep % 2 == 0 ? j : 3 - j];
      for (int k = 0; k < 2; ++k) {
        if ((k == 0) == ((sweep + j) % 2 == 0)) {
          double t = render_ms(target, push, frame_of(n), ps);
          xs_push.push_back(double(n)), ys_push.push_back(t), total += t;
        } else {
          double t = render_ms(target, inst, frame_of(n), is);
          xs_inst.push_back(double(n)), ys_inst.push_back(t), total += t;
        }
      }
    }
    state.SetIterationTime(total / 1e3);
    ++sweep;
  }
  runtime::FrameStats pmax, imax;
  render_ms(target, push, frame_of(counts[3]), pmax);
  render_ms(target, inst, frame_of(counts[3]), imax);
  SlopeRow row;
  row.name = name;
  row.push = least_squares(xs_push, ys_push);
  row.inst = least_squares(xs_inst, ys_inst);
  row.push_draws_per_object = double(pmax.draws) / double(counts[3]);
  row.inst_draws_per_object = double(imax.draws) / double(counts[3]);
  row.push_binds_per_object = double(pmax.page_binds) / double(counts[3]);
  row.inst_binds_per_object = double(imax.page_binds) / double(counts[3]);
  state.counters["push_us_obj"] = row.push.slope * 1e3;
  state.counters["inst_us_obj"] = row.inst.slope * 1e3;
  state.counters["extra_us_obj"] = (row.push.slope - row.inst.slope) * 1e3;
  state.counters["push_fixed_ms"] = row.push.intercept;
  state.counters["inst_fixed_ms"] = row.inst.intercept;
  state.counters["push_r2"] = row.push.r2;
  state.counters["inst_r2"] = row.inst.r2;
  state.counters["push_draws_obj"] = row.push_draws_per_object;
  state.counters["inst_draws_obj"] = row.inst_draws_per_object;
  state.counters["push_binds_obj"] = row.push_binds_per_object;
  state.counters["inst_binds_obj"] = row.inst_binds_per_object;
  g_slope_rows.push_back(row);
}

// ---- PushMicro: the push mechanism itself, on a pipeline with no branch on push data ----

enum class MicroVariant {
  empty,
  draw_only,
  draw_first_instance,
  push16_changed,
  push48_changed,
  push48_same,
  push48_vertex_only
};
constexpr const char* kMicroNames[] = {"no draws",
                                       "draw only (push once)",
                                       "draw only, firstInstance = i (the instance path's forward pass)",
                                       "push 16 B changed + draw",
                                       "push 48 B changed + draw",
                                       "push 48 B unchanged + draw",
                                       "push 48 B changed, vertex stage only + draw"};

void BM_PushMicro(benchmark::State& state) {
  constexpr uint32_t kWidth = 1024, kHeight = 768, kDraws = 2000;
  runtime::SceneRuntime& rt = scene_runtime(SceneKind::map);
  gpu::OffscreenTarget target(gpu().device, {.width = kWidth, .height = kHeight, .color_format = kFormat});
  const gpu::SetBindings sets[2] = {runtime::frame_set_bindings(), runtime::texture_set_bindings()};
  gpu::GraphicsPipelineDesc d;
  d.vertex = &shaders::textured_quad_vert;
  d.fragment = &shaders::textured_quad_frag;
  d.color_format = kFormat;
  d.declared_sets = sets;
  d.debug_name = "bench textured quad";
  gpu::Pipeline pipeline = gpu::create_graphics_pipeline(gpu().device, d);
  // The same shaders with the push range declared for the vertex stage only, so a push dirties no
  // fragment-stage state in the driver. The fragment shader still reads push.tint, which this layout
  // leaves undefined (out of spec, colour irrelevant): a driver experiment, not a rendering path.
  shaders::ShaderBlob fragment_without_push = shaders::textured_quad_frag;
  fragment_without_push.push_constant_size = 0;
  d.fragment = &fragment_without_push;
  d.debug_name = "bench textured quad, vertex-only push";
  gpu::Pipeline vertex_only = gpu::create_graphics_pipeline(gpu().device, d);
  const VkDescriptorSet page = rt.pages().page_set(runtime::PageId{0});
  std::vector<gpu::TexturedQuadPush> quads(kDraws);
  uint64_t seed = 12345;
  auto next = [&]() {
    seed ^= seed << 13, seed ^= seed >> 7, seed ^= seed << 17;
    return float(double(seed >> 11) / double(1ull << 53));
  };
  for (gpu::TexturedQuadPush& q : quads) {  // 2 x 2 px quads anywhere on the target
    float x = next() * 1.9f - 0.95f, y = next() * 1.9f - 0.95f;
    q.rect = {x, y, x + 4.0f / float(kWidth), y + 4.0f / float(kHeight)};
    q.uv_rect = {0.0f, 0.0f, 0.01f, 0.01f};
    q.tint = {1.0f, 1.0f, 1.0f, 1.0f};
  }
  auto frame = [&](MicroVariant v) {
    auto t0 = Clock::now();
    target.render([&](VkCommandBuffer cmd, const gpu::FrameTarget& t) {
      gpu::begin_rendering(cmd, t);
      const gpu::Pipeline& p = v == MicroVariant::push48_vertex_only ? vertex_only : pipeline;
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.get());
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.layout.get(), gpu::kSetPage, 1, &page, 0,
                              nullptr);
      vkCmdPushConstants(cmd, p.layout.get(), p.push_constant_stages, 0, sizeof(gpu::TexturedQuadPush), &quads[0]);
      const uint32_t n = v == MicroVariant::empty ? 0 : kDraws;
      for (uint32_t i = 0; i < n; ++i) {
        if (v == MicroVariant::push48_vertex_only)
          vkCmdPushConstants(cmd, p.layout.get(), p.push_constant_stages, 0, sizeof(gpu::TexturedQuadPush), &quads[i]);
        else if (v == MicroVariant::push16_changed)
          vkCmdPushConstants(cmd, pipeline.layout.get(), pipeline.push_constant_stages, 0, 16, &quads[i].rect);
        else if (v == MicroVariant::push48_changed)
          vkCmdPushConstants(cmd, pipeline.layout.get(), pipeline.push_constant_stages, 0,
                             sizeof(gpu::TexturedQuadPush), &quads[i]);
        else if (v == MicroVariant::push48_same)
          vkCmdPushConstants(cmd, pipeline.layout.get(), pipeline.push_constant_stages, 0,
                             sizeof(gpu::TexturedQuadPush), &quads[0]);
        vkCmdDraw(cmd, 6, 1, 0, v == MicroVariant::draw_first_instance ? i : 0);
      }
      gpu::end_rendering(cmd);
    });
    return ms_since(t0);
  };
  constexpr int kVariants = 7;
  const std::vector<std::vector<double>> samples =
      interleaved(state, kVariants, [&](int v) { return frame(MicroVariant(v)); });
  const double base = median(samples[0]);
  state.counters["empty_frame_ms"] = base;
  const char* keys[] = {"",          "draw_us",        "draw_first_instance_us", "push16_us",
                        "push48_us", "push48_same_us", "push48_vs_only_us"};
  g_micro_rows.clear();
  g_micro_rows.push_back({kMicroNames[0], base * 1e3});
  for (int v = 1; v < kVariants; ++v) {
    double per_draw_us = (median(samples[v]) - base) * 1e3 / kDraws;
    state.counters[keys[v]] = per_draw_us;
    g_micro_rows.push_back({kMicroNames[v], per_draw_us});
  }
}

// ---- PushInline: lavapipe's uniform inlining on an engine pipeline whose shader branches on a push
// constant (the text overlay's vertex shader tests params.w & kTextFlagPadLeft). lvp_execute.c re-runs
// NIR inlining and compiles a new shader for every draw after a push while the pipeline stage "can
// inline"; it gives up for good once an inlined variant is not at least half the size. Draws of the
// background box only (instance 0, the branch that reads the flag).
enum class InlineVariant { empty, draw_only, draw_first_instance, push_same_flag, push_flag_flips };
constexpr const char* kInlineNames[] = {"no draws", "draw only (push once)",
                                        "draw only, firstInstance alternates 0/1 (shader reads gl_InstanceIndex)",
                                        "push 128 B, flag constant + draw", "push 128 B, flag flips + draw"};

void BM_PushInline(benchmark::State& state) {
  constexpr uint32_t kWidth = 1024, kHeight = 768, kDraws = 500;
  gpu::OffscreenTarget target(gpu().device, {.width = kWidth, .height = kHeight, .color_format = kFormat});
  gpu::GraphicsPipelineDesc d;
  d.vertex = &shaders::text_overlay_vert;
  d.fragment = &shaders::text_overlay_frag;
  d.color_format = kFormat;
  d.debug_name = "bench text overlay";
  gpu::Pipeline pipeline = gpu::create_graphics_pipeline(gpu().device, d);
  std::vector<gpu::TextOverlayPush> runs(kDraws);
  for (uint32_t i = 0; i < kDraws; ++i) {
    gpu::TextOverlayPush& r = runs[i];
    std::memset(&r, 0, sizeof r);
    r.origin_extent = {float(8 + (i * 37) % (kWidth - 32)), float(8 + (i * 53) % (kHeight - 32)), float(kWidth),
                       float(kHeight)};
    r.params = {1u, 1u, 0xFFFFFFFFu, 0u};
  }
  auto frame = [&](InlineVariant v) {
    auto t0 = Clock::now();
    target.render([&](VkCommandBuffer cmd, const gpu::FrameTarget& t) {
      gpu::begin_rendering(cmd, t);
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.get());
      vkCmdPushConstants(cmd, pipeline.layout.get(), pipeline.push_constant_stages, 0, sizeof(gpu::TextOverlayPush),
                         &runs[0]);
      const uint32_t n = v == InlineVariant::empty ? 0 : kDraws;
      for (uint32_t i = 0; i < n; ++i) {
        if (v == InlineVariant::push_same_flag || v == InlineVariant::push_flag_flips) {
          gpu::TextOverlayPush p = runs[i];
          if (v == InlineVariant::push_flag_flips) p.params.w = i % 2;
          vkCmdPushConstants(cmd, pipeline.layout.get(), pipeline.push_constant_stages, 0, sizeof p, &p);
        }
        vkCmdDraw(cmd, 6, 1, 0, v == InlineVariant::draw_first_instance ? i % 2 : 0);
      }
      gpu::end_rendering(cmd);
    });
    return ms_since(t0);
  };
  constexpr int kVariants = 5;
  const std::vector<std::vector<double>> samples =
      interleaved(state, kVariants, [&](int v) { return frame(InlineVariant(v)); });
  const double base = median(samples[0]);
  const char* keys[] = {"empty_frame_ms", "draw_us", "draw_first_instance_us", "push_same_us", "push_flip_us"};
  state.counters[keys[0]] = base;
  g_inline_rows.clear();
  g_inline_rows.push_back({kInlineNames[0], base * 1e3});
  for (int v = 1; v < kVariants; ++v) {
    double per_draw_us = (median(samples[v]) - base) * 1e3 / kDraws;
    state.counters[keys[v]] = per_draw_us;
    g_inline_rows.push_back({kInlineNames[v], per_draw_us});
  }
}

// ---- --profile=<push|instance>[,<tiny|full|same|clipvary|many>[,frames]]: one path only, for perf ----
int run_profile(const std::string& spec) {
  std::string path = spec, kind = "tiny";
  int frames = 40;
  if (size_t c = path.find(','); c != std::string::npos) {
    kind = path.substr(c + 1), path = path.substr(0, c);
    if (size_t c2 = kind.find(','); c2 != std::string::npos)
      frames = std::max(1, std::atoi(kind.c_str() + c2 + 1)), kind.resize(c2);
  }
  const std::map<std::string, SlopeKind> slope_kinds = {{"full", SlopeKind::full},
                                                        {"tiny", SlopeKind::tiny},
                                                        {"same", SlopeKind::same},
                                                        {"clipvary", SlopeKind::clipvary}};
  if ((path != "push" && path != "instance") || (kind != "many" && !slope_kinds.count(kind))) {
    std::fprintf(stderr, "--profile=<push|instance>[,<tiny|full|same|clipvary|many>[,frames]]\n");
    return 1;
  }
  const auto object_path = path == "push" ? runtime::ObjectPath::push_constants : runtime::ObjectPath::instance_buffer;
  const SceneKind scene_kind = kind == "many" ? SceneKind::many : SceneKind::map;
  runtime::SceneRuntime& rt = scene_runtime(scene_kind);
  rt.scene().lights = scene_for(scene_kind, 2, 6).lights;
  constexpr int kWidth = 1024, kHeight = 768;
  gpu::OffscreenTarget target(gpu().device, {.width = kWidth, .height = kHeight, .color_format = kFormat});
  runtime::Renderer r = make_renderer(rt, object_path);
  runtime::FrameDesc f = rt.frame(0);
  std::vector<runtime::DrawObject> objects;
  lighting::LightSet ambient_only;
  ambient_only.ambient.colour = glm::vec3(0.1f);
  if (kind != "many") {
    objects = slope_objects(slope_kinds.at(kind), rt, 2048, f.view, kWidth, kHeight);
    f.objects = objects;
    f.lights = &ambient_only;
  }
  runtime::FrameStats stats;
  render_ms(target, r, f, stats);
  std::vector<double> ms;
  for (int i = 0; i < frames; ++i) ms.push_back(render_ms(target, r, f, stats));
  std::printf("profile %s %s: %d frames, median %.2f ms, %u objects, %u draws, %u page binds (trim threshold %s)\n",
              path.c_str(), kind.c_str(), frames, median(ms), stats.objects_drawn, stats.draws, stats.page_binds,
              g_trim_mib > 0 ? (std::to_string(g_trim_mib) + " MiB").c_str() : "128 KiB");
  return 0;
}

void register_benchmarks() {
  const std::pair<uint32_t, uint32_t> resolutions[] = {{1024, 768}, {1920, 1080}};
  for (SceneKind kind : {SceneKind::map, SceneKind::many})
    for (auto [w, h] : resolutions)
      for (const LightConfig& l : kLightConfigs) {
        std::string name = std::string("Frame/") + (kind == SceneKind::map ? "map/" : "many/") + std::to_string(w) +
                           "x" + std::to_string(h) + "/" + l.name;
        benchmark::RegisterBenchmark(name.c_str(), BM_Frame, name, kind, w, h, l)
            ->Iterations(g_pairs)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
      }
  const std::pair<const char*, SlopeKind> slopes[] = {{"full", SlopeKind::full},
                                                      {"tiny", SlopeKind::tiny},
                                                      {"same", SlopeKind::same},
                                                      {"clipvary", SlopeKind::clipvary}};
  for (auto [name, kind] : slopes)
    benchmark::RegisterBenchmark((std::string("Slope/") + name).c_str(), BM_Slope, std::string("Slope/") + name, kind)
        ->Iterations(g_sweeps)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("PushMicro", BM_PushMicro)
      ->Iterations(g_sweeps)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("PushInline", BM_PushInline)
      ->Iterations(g_sweeps)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
}

void print_summary() {
  if (!g_frame_rows.empty()) {
    std::printf(
        "\n| configuration | objects | draws push / inst | page binds push / inst | push ms (min-max) | "
        "instance ms (min-max) | push/inst | record ms push / inst | pairs |\n"
        "|---|---|---|---|---|---|---|---|---|\n");
    for (const FrameRow& r : g_frame_rows)
      std::printf("| %s | %u | %u / %u | %u / %u | %.1f (%.1f-%.1f) | %.1f (%.1f-%.1f) | %.2f | %.2f / %.2f | %d |\n",
                  r.name.c_str(), r.objects, r.push_draws, r.inst_draws, r.push_binds, r.inst_binds, r.push_ms,
                  r.push_min, r.push_max, r.inst_ms, r.inst_min, r.inst_max, r.ratio, r.push_rec, r.inst_rec, r.pairs);
  }
  if (!g_slope_rows.empty()) {
    std::printf(
        "\n| slope | push us/object (r2) | instance us/object (r2) | push - instance | fixed ms push / inst | "
        "draws/object push / inst | page binds/object push / inst |\n|---|---|---|---|---|---|---|\n");
    for (const SlopeRow& r : g_slope_rows)
      std::printf("| %s | %.1f (%.3f) | %.1f (%.3f) | %.1f | %.1f / %.1f | %.2f / %.2f | %.2f / %.2f |\n",
                  r.name.c_str(), r.push.slope * 1e3, r.push.r2, r.inst.slope * 1e3, r.inst.r2,
                  (r.push.slope - r.inst.slope) * 1e3, r.push.intercept, r.inst.intercept, r.push_draws_per_object,
                  r.inst_draws_per_object, r.push_binds_per_object, r.inst_binds_per_object);
  }
  if (!g_micro_rows.empty()) {
    std::printf("\n| textured quad, 2000 draws | us per draw |\n|---|---|\n");
    for (size_t i = 0; i < g_micro_rows.size(); ++i)
      std::printf(i == 0 ? "| %s (frame, us) | %.0f |\n" : "| %s | %.2f |\n", g_micro_rows[i].first.c_str(),
                  g_micro_rows[i].second);
  }
  if (!g_inline_rows.empty()) {
    std::printf("\n| text overlay (branch on a push constant), 500 draws | us per draw |\n|---|---|\n");
    for (size_t i = 0; i < g_inline_rows.size(); ++i)
      std::printf(i == 0 ? "| %s (frame, us) | %.0f |\n" : "| %s | %.2f |\n", g_inline_rows[i].first.c_str(),
                  g_inline_rows[i].second);
  }
}

// Takes --name=N out of argv (before Google Benchmark sees it).
void take_int_flag(int& argc, char** argv, const char* name, int& value, int min_value = 1) {
  const size_t len = std::strlen(name);
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], name, len) == 0 && argv[i][len] == '=') {
      value = std::max(min_value, std::atoi(argv[i] + len + 1));
      for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
      --argc;
      --i;
    }
}

}  // namespace

int main(int argc, char** argv) {
  take_int_flag(argc, argv, "--pairs", g_pairs);
  take_int_flag(argc, argv, "--sweeps", g_sweeps);
  take_int_flag(argc, argv, "--trim-threshold", g_trim_mib, 0);
  // How much freed memory glibc keeps before handing it back to the kernel decides whether llvmpipe's
  // per-draw scene memory page-faults (docs/PERFORMANCE.md). glibc raises the threshold by itself after
  // freeing a large mmapped block, so without pinning it results would depend on what ran before.
  const size_t trim_bytes = g_trim_mib > 0 ? size_t(g_trim_mib) << 20 : size_t(128) << 10;
  mallopt(M_TRIM_THRESHOLD, int(std::min<size_t>(trim_bytes, size_t(1) << 30)));
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--profile=", 10) == 0) return run_profile(argv[i] + 10);
  register_benchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const relume::gpu::DeviceInfo& info = relume::bench::gpu().device.info();
  benchmark::AddCustomContext("device", info.name);
  benchmark::AddCustomContext("driver", info.driver_name + " " + info.driver_info);
  const char* threads = std::getenv("LP_NUM_THREADS");
  benchmark::AddCustomContext("LP_NUM_THREADS", threads ? threads : "unset (llvmpipe: one per core)");
  benchmark::AddCustomContext("malloc trim threshold", g_trim_mib > 0 ? std::to_string(g_trim_mib) + " MiB"
                                                                      : std::string("128 KiB (glibc default, pinned)"));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_summary();
  return 0;
}
