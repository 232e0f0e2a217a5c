// scene.json: parse; what parses must write back (to_json) to a text that parses to the same bytes.
#include "fuzz_support.h"

#include "engine/scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace relume;
  const std::string text(reinterpret_cast<const char*>(data), size);
  scene::Scene parsed;
  try {
    parsed = scene::parse_scene_json(text, "fuzz-scene.json");
  } catch (const Error& error) {
    fuzz::expect_clear_error(error, "fuzz-scene.json");
    return 0;
  }
  const std::string written = scene::to_json(parsed);
  scene::Scene reparsed;
  try {
    reparsed = scene::parse_scene_json(written, "fuzz-scene-written.json");
  } catch (const Error& error) {
    std::fprintf(stderr, "an accepted scene does not read back: %s\n%s\n", error.what(), written.c_str());
    std::abort();
  }
  fuzz::expect(scene::to_json(reparsed) == written, "a written scene reads back to the same text");
  return 0;
}
