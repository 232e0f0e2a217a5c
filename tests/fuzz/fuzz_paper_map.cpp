// The paper's tile map (YAML): parse; what parses must become a scene that writes and reads back.
#include "fuzz_support.h"

#include "engine/scene/paper_map.h"
#include "engine/scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace relume;
  const auto parse_map = [](const std::string& text, const std::string& file) {
    return scene::parse_paper_map_yaml(text, file);
  };
  const auto parse_scene = [](const std::string& text, const std::string& file) {
    return scene::parse_scene_json(text, file);
  };
  const auto write = [](const scene::Scene& s) { return scene::to_json(s); };
  if (auto map = fuzz::accepted(parse_map, std::string(reinterpret_cast<const char*>(data), size), "fuzz-map.yaml")) {
    scene::PaperSceneOptions options;
    options.cull_hidden_sides = (size & 1) != 0;
    options.cell_clip_boxes = (size & 2) != 0;
    fuzz::expect_round_trip(parse_scene, write, scene::scene_from_paper_map(*map, options));
  }
  return 0;
}
