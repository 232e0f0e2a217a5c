// scene.json: parse; what parses must write back (to_json) to a text that parses to the same bytes.
#include "fuzz_support.h"

#include "engine/scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace relume;
  const auto parse = [](const std::string& text, const std::string& file) {
    return scene::parse_scene_json(text, file);
  };
  const auto write = [](const scene::Scene& s) { return scene::to_json(s); };
  if (auto parsed = fuzz::accepted(parse, std::string(reinterpret_cast<const char*>(data), size), "fuzz-scene.json"))
    fuzz::expect_round_trip(parse, write, *parsed);
  return 0;
}
