// The paper's tile map (YAML): parse; what parses must become a scene that writes and reads back.
#include "fuzz_support.h"

#include "engine/scene/paper_map.h"
#include "engine/scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace relume;
  const std::string text(reinterpret_cast<const char*>(data), size);
  scene::PaperMap map;
  try {
    map = scene::parse_paper_map_yaml(text, "fuzz-map.yaml");
  } catch (const Error& error) {
    fuzz::expect_clear_error(error, "fuzz-map.yaml");
    return 0;
  }
  scene::PaperSceneOptions options;
  options.cull_hidden_sides = (size & 1) != 0;
  options.cell_clip_boxes = (size & 2) != 0;
  const std::string written = scene::to_json(scene::scene_from_paper_map(map, options));
  try {
    scene::parse_scene_json(written, "fuzz-map-scene.json");
  } catch (const Error& error) {
    std::fprintf(stderr, "the scene of an accepted map does not read back: %s\n", error.what());
    std::abort();
  }
  return 0;
}
