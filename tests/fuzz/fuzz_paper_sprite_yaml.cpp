// The paper's sprite.yaml: parse; what parses must be a sprite.json that reads back unchanged.
#include "fuzz_support.h"

#include "engine/sprite/paper_sprite.h"
#include "engine/sprite/sprite_meta.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace relume;
  const auto parse_yaml = [](const std::string& text, const std::string& file) {
    return sprite::parse_paper_sprite_yaml(text, file);
  };
  const auto parse_json = [](const std::string& text, const std::string& file) {
    return sprite::parse_sprite_json(text, file);
  };
  const auto write = [](const sprite::SpriteMeta& m) { return sprite::to_json(m); };
  if (auto parsed =
          fuzz::accepted(parse_yaml, std::string(reinterpret_cast<const char*>(data), size), "fuzz-sprite.yaml"))
    fuzz::expect_round_trip(parse_json, write, *parsed);
  return 0;
}
