// sprite.json: parse; what parses must write back to a text that parses to the same bytes.
#include "fuzz_support.h"

#include "engine/sprite/sprite_meta.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace relume;
  const auto parse = [](const std::string& text, const std::string& file) {
    return sprite::parse_sprite_json(text, file);
  };
  const auto write = [](const sprite::SpriteMeta& m) { return sprite::to_json(m); };
  if (auto parsed = fuzz::accepted(parse, std::string(reinterpret_cast<const char*>(data), size), "fuzz-sprite.json"))
    fuzz::expect_round_trip(parse, write, *parsed);
  return 0;
}
