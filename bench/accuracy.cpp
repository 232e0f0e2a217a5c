// relume-bench accuracy: speed against error for everything that trades one for the other (issue 11).
//
//   build/bench/relume-bench accuracy [--out DIR] [--frames N] [--quick] [--scene benchmark,models]
//
// Method, per scene:
//  1. Its models are pre-rendered with every layer encoding below (into DIR/sprites/<encoding>/<model>/).
//     The first run also keeps each view's resolved float layers (PrerenderOptions::on_view_resolved):
//     the values before any encoding.
//  2. The reference: frame 0 of the scene, placed exactly, lit by runtime::render_reference_frame in
//     double precision on those float layers (CpuObject::texels): the model's answer with no layer
//     encoding, no 8-bit diffuse, no light culling and no snapping. Which texels exist and which pass
//     draws them follow the stored sprite (coverage is the same in every encoding).
//  3. Every row renders that frame once; its 8-bit image against the reference: max and mean |error|
//     (8-bit units, every channel of every pixel), the share of pixels with a channel off by more than 1,
//     PSNR, mean FLIP (engine/image/flip.h, 67 px per degree). Bytes per sprite pixel: the stored layers'.
//  4. Time: rounds in which every row renders the same frame, each round starting one row further on and
//     every other one backwards (so drift in machine load and position in the round hit all alike); the
//     median of the measured rounds. Vulkan: record + submit + wait; GL2: issue + glFinish; readback
//     excluded.
// Scenes:
//  - benchmark: DESIGN.md's benchmark scene (scene::benchmark_map of the paper's map, 1024x768), every tile
//    re-rendered from the paper's tile models (seed-assets/tile-models-gltf) at the paper's settings:
//    128x96, 45.44 px per unit, Z up, facing 0;
//  - models: the shared glTF models Duck, BoxTextured, CesiumMan and Fox (rest pose), 8 facings each at
//    128x128, 40 objects on a screen grid, in the benchmark scene's view and lights;
//  - many-lights: the benchmark scene with relume-bench's 100p lights (100 windowed point lights spread
//    over the screen, the paper's 2 directional), the default encoding only: where light culling and
//    the tile size matter.
// In the paper's lighting model, with its 2 directional + 6 point lights (scene_from_paper_map) but
// for many-lights. A control row (the default's settings in a second renderer) shows the run's noise.
#include "bench/accuracy.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "bench/bench_common.h"
#include "bench/chart.h"
#include "engine/gpu/target.h"
#include "engine/image/flip.h"
#include "engine/lighting/reference.h"
#include "engine/platform/host_memory.h"
#include "engine/runtime/reference_frame.h"
#include "engine/runtime/renderer.h"
#include "engine/runtime/scene_runtime.h"
#include "engine/scene/paper_map.h"
#include "engine/scene/scene.h"
#include "engine/sprite/sprite_meta.h"
#include "prerender/layers/layer_images.h"
#include "prerender/prerender.h"

namespace relume::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr VkFormat kFormat = VK_FORMAT_R8G8B8A8_UNORM;  // what `relume render` draws into
// The frame every row draws: 1024x768, the paper's first resolution; --quick draws a quarter of it.
struct FrameSize {
  uint32_t width = 1024, height = 768;
};
constexpr uint32_t kWarmup = 3;
const fs::path kShared = RELUME_SHARED_DIR;

struct Encoding {
  std::string key;  // folder name
  std::string name;
  sprite::NormalEncoding normal;
  sprite::OffsetEncoding offset;
};
// The first is the default (prerender's): the reference's float layers come from its run.
const Encoding kEncodings[] = {
    {"oct16-depth16", "octahedral16 + depth16 (default)", sprite::NormalEncoding::octahedral16,
     sprite::OffsetEncoding::depth16},
    {"rgb8-rgb8box", "rgb8 + rgb8-box (the paper's)", sprite::NormalEncoding::rgb8, sprite::OffsetEncoding::rgb8_box},
    {"oct16-rgb16box", "octahedral16 + rgb16-box", sprite::NormalEncoding::octahedral16,
     sprite::OffsetEncoding::rgb16_box},
    {"rgb16-rgb16box", "rgb16 + rgb16-box", sprite::NormalEncoding::rgb16, sprite::OffsetEncoding::rgb16_box},
    {"rgb8-depth16", "rgb8 + depth16", sprite::NormalEncoding::rgb8, sprite::OffsetEncoding::depth16},
    {"oct8-depth16", "octahedral8 + depth16", sprite::NormalEncoding::octahedral8, sprite::OffsetEncoding::depth16},
    {"oct16-rgb8box", "octahedral16 + rgb8-box", sprite::NormalEncoding::octahedral16,
     sprite::OffsetEncoding::rgb8_box},
};

// A model of a scene and how it is pre-rendered.
struct Model {
  std::string key;
  fs::path file;
  prerender::PrerenderOptions options;  // all but model, out and the encodings
};

struct Metrics {
  double max = 0.0, mean = 0.0, share_over_one = 0.0, psnr = 0.0, flip = 0.0;
};

struct Row {
  std::string name, group;  // group: "encoding", "runtime", "gl2"
  size_t encoding = 0;
  bool is_default = false;
  std::function<double()> render;  // renders the frame; ms
  std::function<CpuImage()> read;  // the frame last rendered
  const runtime::ReferenceFrame* reference = nullptr;
  int reference_frame = 0;  // 0: the frame at zoom 1, 1: at zoom 1.5 (another frame: not on either front)
  Metrics metrics;
  double bytes_per_pixel = 0.0;
  std::vector<double> ms;
  double median_ms = 0.0;
  bool front_time = false, front_bytes = false;
};

// The reference as display values in [0, 1], what FLIP compares.
std::vector<glm::dvec3> display_of(const runtime::ReferenceFrame& reference) {
  std::vector<glm::dvec3> out(reference.display.size());
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = glm::clamp(reference.display[i], glm::dvec3(0.0), glm::dvec3(255.0)) / 255.0;
  return out;
}

Metrics measure(const CpuImage& image, const runtime::ReferenceFrame& reference, const FlipReference& flip_reference) {
  Metrics m;
  const size_t n = size_t(reference.width) * reference.height;
  std::vector<glm::dvec3> got(n);
  double sum = 0.0, squares = 0.0;
  size_t over = 0;
  for (uint32_t y = 0; y < reference.height; ++y)
    for (uint32_t x = 0; x < reference.width; ++x) {
      const size_t i = size_t(y) * reference.width + x;
      bool off = false;
      for (uint32_t c = 0; c < 3; ++c) {
        const double e = std::abs(double(image.u8(x, y, c)) - reference.display[i][int(c)]);
        m.max = std::max(m.max, e);
        sum += e, squares += e * e;
        off |= e > 1.0;
        got[i][int(c)] = image.u8(x, y, c) / 255.0;
      }
      over += off;
    }
  m.mean = sum / (3.0 * double(n));
  m.share_over_one = double(over) / double(n);
  const double mse = squares / (3.0 * double(n));
  m.psnr = mse > 0.0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : 999.0;
  m.flip = flip_reference.compare(got).mean;
  return m;
}

double bytes_per_pixel(const fs::path& sprite_folder) {
  const sprite::SpriteMeta meta = sprite::read_sprite_json(sprite_folder / "sprite.json");
  double bytes = 0.0;
  for (const auto& [name, layer] : meta.layers) bytes += layer.channels * layer.bits / 8.0;
  return bytes;
}

// The pre-renderer's unquantised texel, as the reference lights it (reference_frame.h, TexelSource).
runtime::DecodedTexel float_texel(const prerender::ViewLayers& v, uint32_t x, uint32_t y) {
  runtime::DecodedTexel t;
  const glm::vec4 albedo = v.albedo.at(x, y), normal = v.normal.at(x, y), position = v.position.at(x, y),
                  material = v.material.at(x, y);
  t.covered = position.w > 0.0f;
  for (int c = 0; c < 3; ++c) t.albedo_code[c] = lighting::srgb_encode(albedo[c]);  // the code, unrounded
  t.alpha = albedo.a;
  const glm::dvec3 n(normal);
  t.normal = glm::length(n) > 0.0 ? glm::normalize(n) : glm::dvec3(0.0, 0.0, 1.0);
  t.offset = glm::dvec3(position);
  t.gloss = material.x;
  t.metallic = material.y;
  return t;
}

// One scene: its models, pre-rendered in every encoding, and one runtime per encoding.
struct SceneSet {
  std::string name;
  std::vector<Model> models;
  std::map<std::string, std::vector<prerender::ViewLayers>> float_views;  // model key -> views
  std::vector<std::unique_ptr<runtime::SceneRuntime>> runtimes;           // by encoding
  std::vector<double> bytes;                                              // by encoding, per sprite pixel
  std::vector<std::string> sprite_models;  // by scene sprite index: the model it shows
  size_t encodings = std::size(kEncodings);  // the first this many of kEncodings
  lighting::LightSet many_lights;            // the many-lights scene's
};

std::vector<Model> tile_models(const scene::PaperMap& map) {
  std::vector<Model> models;
  for (const std::string& tile : map.tiles) {
    const std::string key = fs::path(tile).filename().string();
    if (std::any_of(models.begin(), models.end(), [&](const Model& m) { return m.key == key; })) continue;
    Model m{key, kShared / "seed-assets/tile-models-gltf" / (key + ".glb"), {}};
    m.options.up_axis = prerender::UpAxis::z;
    m.options.angle_deg = 30.0;
    m.options.width = 128, m.options.height = 96;
    m.options.pixels_per_unit = 45.44;
    m.options.rotations = {0.0};
    models.push_back(std::move(m));
  }
  return models;
}

std::vector<Model> shared_models() {
  std::vector<Model> models;
  for (const auto& [key, file] : {std::pair<const char*, const char*>{"duck", "Duck/glTF-Binary/Duck.glb"},
                                  {"box-textured", "BoxTextured/glTF-Binary/BoxTextured.glb"},
                                  {"cesium-man", "CesiumMan/glTF-Binary/CesiumMan.glb"},
                                  {"fox", "Fox.glb"}}) {
    Model m{key, kShared / "models" / file, {}};
    m.options.width = 128, m.options.height = 128;
    m.options.fit = true;
    m.options.rotations = prerender::evenly_spaced_facings(8);
    models.push_back(std::move(m));
  }
  return models;
}

void prerender_models(const gpu::Device& device, SceneSet& set, const fs::path& out) {
  for (size_t e = 0; e < set.encodings; ++e)
    for (const Model& model : set.models) {
      prerender::PrerenderOptions o = model.options;
      o.model = model.file;
      o.out = out / "sprites" / kEncodings[e].key / model.key;
      o.normal_encoding = kEncodings[e].normal;
      o.offset_encoding = kEncodings[e].offset;
      std::vector<prerender::ViewLayers>* keep = e == 0 ? &set.float_views[model.key] : nullptr;
      if (keep)
        o.on_view_resolved = [keep](size_t view, const prerender::ViewLayers& layers) {
          if (keep->size() <= view) keep->resize(view + 1);
          (*keep)[view] = layers;
        };
      prerender::prerender_sprite(device, o);
    }
}

scene::Scene benchmark_scene(const scene::PaperMap& map, FrameSize size) {
  scene::PaperSceneOptions options;
  options.directional_lights = 2, options.point_lights = 6;  // the paper's second light set
  options.cull_hidden_sides = true;                          // the paper's clip boxes, as relume-bench draws it
  options.output = {size.width, size.height};
  return scene::scene_from_paper_map(map, options);
}

// The benchmark scene's view and lights with the shared models on a screen grid (8 x 5, 120 x 130 px).
scene::Scene models_scene(const scene::PaperMap& map, const std::vector<Model>& models, FrameSize size) {
  scene::Scene s = benchmark_scene(map, size);
  s.sprites.clear();
  s.objects.clear();
  for (const Model& m : models) s.sprites.push_back({m.key, ""});
  const lighting::View view{s.view.angle_deg, {s.view.center_x, s.view.center_y, 0.0}, s.view.zoom, int(size.width),
                            int(size.height)};
  for (int row = 0; row < 5; ++row)
    for (int col = 0; col < 8; ++col) {
      const glm::dvec2 screen{size.width / 2.0 + (col - 3.5) * 120.0, size.height / 2.0 + (row - 2.0) * 130.0 + 40.0};
      const std::optional<glm::dvec3> at = lighting::from_screen(view, screen, 0.0);
      scene::SceneObject o;
      o.sprite = models[size_t(col + row) % models.size()].key;
      o.position = *at;
      o.rotation_deg = double((col * 45 + row * 90) % 360);
      s.objects.push_back(std::move(o));
    }
  return s;
}

// Loads `scene` once per encoding, its sprite paths pointed at that encoding's pre-renders.
void load_runtimes(const gpu::Device& device, SceneSet& set, const scene::Scene& scene, const fs::path& out) {
  set.sprite_models.clear();
  for (const scene::SceneSprite& s : scene.sprites) {
    const std::string key = s.path.empty() ? s.name : fs::path(s.name).filename().string();
    set.sprite_models.push_back(key);
  }
  for (size_t k = 0; k < set.encodings; ++k) {
    const Encoding& e = kEncodings[k];
    scene::Scene copy = scene;
    for (size_t i = 0; i < copy.sprites.size(); ++i)
      copy.sprites[i].path = (out / "sprites" / e.key / set.sprite_models[i]).string();
    set.runtimes.push_back(std::make_unique<runtime::SceneRuntime>(device, std::move(copy), out / "scene.json"));
    set.bytes.push_back(bytes_per_pixel(out / "sprites" / e.key / set.models.front().key));
  }
}

// Pareto front among `candidates`: a row is on it unless another is no worse in mean error (within
// kErrorTie) and cheaper by more than `margin` (a share of the cost), or better in error by more than
// kErrorTie and no dearer beyond the margin. The margin is the timing noise of one run (5%); bytes are exact.
constexpr double kErrorTie = 0.002;  // 8-bit units of mean error: what two runs of one row differ by

template <typename Cost, typename Candidate>
void mark_front(std::vector<Row>& rows, Cost cost, double margin, Candidate candidate, bool Row::*flag) {
  for (Row& a : rows) {
    if (!candidate(a)) continue;
    a.*flag = std::none_of(rows.begin(), rows.end(), [&](const Row& b) {
      if (&a == &b || !candidate(b)) return false;
      const bool cheaper = cost(b) < cost(a) * (1.0 - margin), no_dearer = cost(b) <= cost(a) * (1.0 + margin);
      return (b.metrics.mean <= a.metrics.mean + kErrorTie && cheaper) ||
             (b.metrics.mean < a.metrics.mean - kErrorTie && no_dearer);
    });
  }
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

struct SceneResult {
  std::string name, description;
  std::vector<Row> rows;
  double reference_s = 0.0;
  double time_margin = 0.05;  // the share of frame time below which rows are not told apart
  FrameSize size;
  std::vector<std::string> notes;
};

SceneResult run_scene(const gpu::Device& device, const std::string& name, const AccuracyOptions& o) {
  SceneResult result;
  result.name = name;
  const scene::PaperMap paper = scene::read_paper_map_yaml(kShared / "seed-assets/maps/testMap.yaml");
  const FrameSize size = o.quick ? FrameSize{512, 384} : FrameSize{};
  result.size = size;
  const scene::PaperMap map = scene::benchmark_map(paper, size.width / 128 + 2, size.height / 32 + 4);
  SceneSet set;
  set.name = name;
  set.models = name == "models" ? shared_models() : tile_models(map);
  if (name == "many-lights") set.encodings = 1;  // what it measures is the light culling
  const fs::path out = o.out / name;
  fs::create_directories(out);
  std::fprintf(stderr, "relume-bench accuracy: %s: pre-rendering %zu models in %zu encodings\n", name.c_str(),
               set.models.size(), set.encodings);
  prerender_models(device, set, out);
  const scene::Scene scene = name == "models" ? models_scene(map, set.models, size) : benchmark_scene(map, size);
  result.description =
      name == "models" ? std::to_string(scene.objects.size()) + " objects of Duck, BoxTextured, CesiumMan, Fox"
                       : "DESIGN.md's benchmark scene, " + std::to_string(scene.objects.size()) +
                             " tiles re-rendered from the paper's tile models" +
                             (name == "many-lights" ? ", with 100 range-limited point lights and the paper's 2 directional"
                                                    : "");
  load_runtimes(device, set, scene, out);

  // Per sprite, its float layers as a TexelSource (facing f of the sprite is view f of its model).
  runtime::SceneRuntime& base = *set.runtimes[0];
  std::vector<runtime::TexelSource> sources;
  for (size_t i = 0; i < base.texels().size(); ++i) {
    const runtime::SpriteTexels* sprite = &base.texels()[i];
    const std::vector<prerender::ViewLayers>* views = &set.float_views.at(set.sprite_models[i]);
    if (views->size() != sprite->facings.size())
      throw Error(ErrorKind::input, sprite->folder.string() + ": " + std::to_string(sprite->facings.size()) +
                                        " facings, but the pre-render resolved " + std::to_string(views->size()) +
                                        " views");
    sources.push_back([sprite, views](uint32_t facing, uint32_t c, uint32_t r) {
      const runtime::FacingTexels& f = sprite->facings[facing];
      return float_texel((*views)[facing], f.x + c, f.y + r);
    });
  }

  // Frame 0 of each runtime; the FrameDescs point into the runtimes, which are not asked again.
  std::vector<runtime::FrameDesc> frames;
  for (auto& rt : set.runtimes) frames.push_back(rt->frame(0));
  if (name == "many-lights") {  // relume-bench's 100p: fixed windowed lights over the screen
    set.many_lights = *frames[0].lights;
    set.many_lights.point = range_limited_lights(100, frames[0].view, size.width, size.height);
    for (runtime::FrameDesc& f : frames) f.lights = &set.many_lights;
  }
  auto reference_of = [&](double zoom) {
    runtime::FrameDesc f = frames[0];
    f.view.zoom = zoom;
    f.view.placement = view::Placement::exact;
    runtime::CpuFrameDesc cpu = base.cpu_frame(f, size.width, size.height);
    std::vector<runtime::CpuObject> objects(cpu.objects.begin(), cpu.objects.end());
    for (runtime::CpuObject& obj : objects) obj.texels = &sources[size_t(obj.sprite - base.texels().data())];
    cpu.objects = objects;
    return runtime::render_reference_frame(cpu);
  };
  const auto t0 = Clock::now();
  const runtime::ReferenceFrame reference = reference_of(1.0);
  const runtime::ReferenceFrame reference_zoomed = reference_of(1.5);
  result.reference_s = ms_since(t0) / 2e3;

  std::vector<Row>& rows = result.rows;
  auto vulkan_row = [&](std::string row_name, std::string group, size_t encoding, runtime::RendererDesc desc,
                        runtime::FrameDesc frame, const runtime::ReferenceFrame* ref) {
    desc.color_format = kFormat;
    desc.frames_in_flight = 1;
    auto renderer = std::make_shared<runtime::Renderer>(device, set.runtimes[encoding]->pages(), desc);
    auto target = std::make_shared<gpu::OffscreenTarget>(
        device, gpu::OffscreenDesc{.width = size.width, .height = size.height, .color_format = kFormat});
    Row r;
    r.name = std::move(row_name), r.group = std::move(group), r.encoding = encoding, r.reference = ref;
    r.reference_frame = ref == &reference ? 0 : 1;
    r.render = [renderer, target, frame] {
      const auto start = Clock::now();
      target->render([&](VkCommandBuffer cmd, const gpu::FrameTarget& t) { renderer->record(cmd, t, frame); });
      return ms_since(start);
    };
    r.read = [target] { return target->read_color(); };
    rows.push_back(std::move(r));
  };
  for (size_t e = 0; e < set.encodings; ++e)
    vulkan_row(kEncodings[e].name, "encoding", e, {}, frames[e], &reference);
  rows[0].is_default = true;
  // The same renderer settings a second time: how far two identical rows' times differ in this run.
  vulkan_row("default again (the timing noise)", "control", 0, {}, frames[0], &reference);
  runtime::FrameDesc exact = frames[0];
  exact.view.placement = view::Placement::exact;
  vulkan_row("placement exact", "runtime", 0, {}, exact, &reference);
  for (int tile : {8, 32, 64}) vulkan_row("tile " + std::to_string(tile) + " px", "runtime", 0, {.tile_size = tile}, frames[0], &reference);
  vulkan_row("all lights (no culling)", "runtime", 0, {.light_loop = runtime::LightLoop::all_lights}, frames[0],
             &reference);
  vulkan_row("instance buffer", "runtime", 0, {.object_path = runtime::ObjectPath::instance_buffer}, frames[0],
             &reference);
  vulkan_row("full-screen lighting", "runtime", 0, {.lighting_bounds = runtime::LightingBounds::full_screen},
             frames[0], &reference);
  runtime::FrameDesc zoomed = frames[0];
  zoomed.view.zoom = 1.5;
  vulkan_row("zoom 1.5, placement pixel", "runtime", 0, {}, zoomed, &reference_zoomed);
  zoomed.view.placement = view::Placement::exact;
  vulkan_row("zoom 1.5, placement exact", "runtime", 0, {}, zoomed, &reference_zoomed);

#if RELUME_BENCH_GL2
  std::string gl_error = "the paper's renderer holds at most 4 + 8 lights";
  if (gl2::Context* context = name == "many-lights" ? nullptr : gl2_context(&gl_error)) {
    for (size_t e : {size_t(1), size_t(0)}) {
      runtime::SceneRuntime& rt = *set.runtimes[e];
      std::vector<const runtime::SpriteTexels*> sprites;
      for (const runtime::SpriteTexels& t : rt.texels()) sprites.push_back(&t);
      auto renderer = std::make_shared<gl2::Renderer>(*context, sprites, gl2::Variant::less_lights, size.width,
                                                     size.height);
      const runtime::CpuFrameDesc cpu = rt.cpu_frame(frames[e], size.width, size.height);
      auto objects = std::make_shared<std::vector<runtime::CpuObject>>(cpu.objects.begin(), cpu.objects.end());
      Row r;
      r.name = "GL2 (the paper's final renderer), " + kEncodings[e].name;
      r.group = "gl2", r.encoding = e, r.reference = &reference;
      r.render = [renderer, objects, cpu] {
        runtime::CpuFrameDesc f = cpu;
        f.objects = *objects;
        const auto start = Clock::now();
        renderer->render(f);
        return ms_since(start);
      };
      r.read = [renderer] { return renderer->read_color(); };
      rows.push_back(std::move(r));
    }
  } else {
    result.notes.push_back("No GL2 rows: " + gl_error);
  }
#else
  result.notes.push_back("No GL2 rows: relume-bench was built without the GL2 path");
#endif

  const fs::path images = o.out / "images";
  if (o.images) {
    fs::create_directories(images);
    write_image_file(images / (name + "-reference.png"), reference_image(reference));
    write_image_file(images / (name + "-reference-zoom1.5.png"), reference_image(reference_zoomed));
  }
  // FLIP filters each reference once, not once per row.
  const FlipReference flip_reference(reference.width, reference.height, display_of(reference));
  const FlipReference flip_reference_zoomed(reference_zoomed.width, reference_zoomed.height,
                                            display_of(reference_zoomed));
  for (Row& r : rows) {
    r.render();
    const CpuImage image = r.read();
    r.metrics = measure(image, *r.reference, r.reference == &reference ? flip_reference : flip_reference_zoomed);
    r.bytes_per_pixel = set.bytes[r.encoding];
    if (!o.images) continue;
    std::string stem = name + "-" + r.name;
    for (char& c : stem)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.') c = '_';
    write_image_file(images / (stem + ".png"), image);
    write_image_file(images / (stem + "-diff.png"), reference_image(*r.reference, &image));
  }
  const uint32_t frames_measured = o.quick ? 3 : o.frames;
  // Each round starts one row further on and every other round runs backwards, so no row always runs
  // first or after the same neighbour (the first row of a fixed order measured 4-5% slow).
  for (uint32_t round = 0; round < kWarmup + frames_measured; ++round)
    for (size_t j = 0; j < rows.size(); ++j) {
      const size_t k = (j + round) % rows.size();
      Row& r = rows[round % 2 ? rows.size() - 1 - k : k];
      const double ms = r.render();
      if (round >= kWarmup) r.ms.push_back(ms);
    }
  for (Row& r : rows) {
    std::vector<double> v = r.ms;
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    r.median_ms = v[v.size() / 2];
    r.read = nullptr, r.render = nullptr;  // renderers and targets go now
  }
  // Time: Relume's runtime options against its default, on the frame at zoom 1 (every encoding draws from
  // the same page formats, so encodings differ in time by noise only; GL2 is the paper's renderer, shown
  // beside them, not a choice). Bytes: the encodings.
  // Rows are told apart in time only by more than the spread among rows that draw the same frame with
  // the same renderer settings (the control row, the other encodings), and never by less than 5%.
  double base_ms = rows[0].median_ms, spread = 0.0;
  for (const Row& r : rows)
    if ((r.group == "control" || r.group == "encoding") && !r.is_default)
      spread = std::max(spread, std::abs(r.median_ms / base_ms - 1.0));
  result.time_margin = std::max(0.05, spread);
  mark_front(
      rows, [](const Row& r) { return r.median_ms; }, result.time_margin,
      [](const Row& r) { return (r.group == "runtime" || r.is_default) && r.reference_frame == 0; },
      &Row::front_time);
  mark_front(
      rows, [](const Row& r) { return r.bytes_per_pixel; }, 0.0, [](const Row& r) { return r.group == "encoding"; },
      &Row::front_bytes);
  return result;
}

std::string markdown(const SceneResult& s) {
  std::ostringstream md;
  double base_ms = 0.0;
  for (const Row& r : s.rows)
    if (r.is_default) base_ms = r.median_ms;
  md << "## " << s.name << ": " << s.description << ", " << s.size.width << "x" << s.size.height << "\n\n"
     << "| row | max | mean | px > 1 | PSNR dB | FLIP | B/px | ms | time / default | front (time, bytes) |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const Row& r : s.rows) {
    md << "| " << r.name << " | " << fmt("%.2f", r.metrics.max) << " | " << fmt("%.3f", r.metrics.mean) << " | "
       << fmt("%.2f%%", 100.0 * r.metrics.share_over_one) << " | " << fmt("%.1f", r.metrics.psnr) << " | "
       << fmt("%.4f", r.metrics.flip) << " | " << fmt("%g", r.bytes_per_pixel) << " | " << fmt("%.2f", r.median_ms)
       << " | " << fmt("%.2f", base_ms > 0.0 ? r.median_ms / base_ms : 0.0) << " | "
       << (r.front_time ? "time" : "") << (r.front_time && r.front_bytes ? ", " : "") << (r.front_bytes ? "bytes" : "")
       << " |\n";
  }
  md << "\nReference: " << fmt("%.1f", s.reference_s) << " s per frame on the CPU. Fronts: times within "
     << fmt("%.0f", 100.0 * s.time_margin) << "% (this run's noise) and mean errors within " << fmt("%g", kErrorTie)
     << " are not told apart.";
  for (const std::string& n : s.notes) md << " " << n << ".";
  md << "\n\n";
  return md.str();
}

ChartDesc chart(const std::vector<SceneResult>& scenes, bool time) {
  ChartDesc c;
  c.title = time ? "Error against frame time (squares: on the Pareto front)"
                 : "Error against bytes per sprite pixel (squares: on the Pareto front)";
  c.x_label = "mean |error|, 8-bit units";
  c.y_label = time ? "frame ms" : "bytes per sprite pixel";
  c.x_mark = 0.5;
  // Series: 0 encoding, 1 encoding on the front, 2 runtime option, 3 runtime option on the front, 4 GL2
  // (the paper's renderer, shown beside Relume's choices, never on their front).
  c.series = {{"encoding", false}, {"encoding, front", true}, {"runtime", false}, {"runtime, front", true},
              {"GL2", false}};
  for (const SceneResult& s : scenes) {
    ChartPanel panel{s.name, {}};
    for (const Row& r : s.rows) {
      const bool front = time ? r.front_time : r.front_bytes;
      const uint32_t series = r.group == "gl2"        ? 4u
                              : r.group == "encoding" ? (front ? 1u : 0u)
                                                      : (front ? 3u : 2u);  // the control row is a runtime row
      panel.points.push_back({r.metrics.mean, time ? r.median_ms : r.bytes_per_pixel, series});
    }
    c.panels.push_back(std::move(panel));
  }
  return c;
}

}  // namespace

int run_accuracy(const AccuracyOptions& o) {
  prepare_out_dir(o.out);
  gpu::Instance instance({.app_name = "relume-bench", .message_prefix = "relume-bench"});
  gpu::Device device(instance, {});
  platform::tune_allocator_for(device);
  json results;
  results["machine"] = machine_block(device, instance.validation_enabled(), true);
  results["settings"] = {{"frames", o.quick ? 3u : o.frames}, {"warmup", kWarmup}, {"scenes", o.scenes},
                         {"width", o.quick ? 512u : FrameSize{}.width},
                         {"height", o.quick ? 384u : FrameSize{}.height},
                         {"flip_pixels_per_degree", FlipOptions{}.pixels_per_degree}};
  std::vector<SceneResult> scenes;
  for (const std::string& name : o.scenes) scenes.push_back(run_scene(device, name, o));

  std::string md = "# relume-bench accuracy\n\n" + results["machine"]["device"].get<std::string>() + ", " +
                   results["machine"]["driver_info"].get<std::string>() + "; " +
                   results["machine"]["cpu"].get<std::string>() + "; " + std::to_string(o.quick ? 3u : o.frames) +
                   " measured frames per row.\n\nError: frame 0 against the double-precision model on the "
                   "pre-renderer's float layers, placed exactly (8-bit units over every channel; px > 1: pixels "
                   "with a channel off by more than 1). Time: median; time / default against the first row, "
                   "measured in the same rounds.\n\n";
  json& records = results["records"] = json::array();
  for (const SceneResult& s : scenes) {
    md += markdown(s);
    for (const Row& r : s.rows)
      records.push_back({{"scene", s.name},
                         {"row", r.name},
                         {"group", r.group},
                         {"default", r.is_default},
                         {"max_error", r.metrics.max},
                         {"mean_error", r.metrics.mean},
                         {"share_over_one", r.metrics.share_over_one},
                         {"psnr_db", r.metrics.psnr},
                         {"flip_mean", r.metrics.flip},
                         {"bytes_per_sprite_pixel", r.bytes_per_pixel},
                         {"median_ms", r.median_ms},
                         {"frame_ms", r.ms},
                         {"pareto_time", r.front_time},
                         {"pareto_bytes", r.front_bytes}});
  }
  results["machine"]["load_average_end"] = read_first_line("/proc/loadavg");
  std::fputs(md.c_str(), stdout);
  write_text(o.out / "accuracy.json", results.dump(2) + "\n");
  write_text(o.out / "accuracy.md", md);
  write_image_file(o.out / "pareto-time.png", draw_chart(chart(scenes, true)));
  write_image_file(o.out / "pareto-bytes.png", draw_chart(chart(scenes, false)));
  std::printf("wrote %s, accuracy.json, pareto-time.png, pareto-bytes.png\n", (o.out / "accuracy.md").c_str());
  if (instance.validation_enabled() && instance.validation_counts().errors.load() > 0) return 3;
  return 0;
}

}  // namespace relume::bench
