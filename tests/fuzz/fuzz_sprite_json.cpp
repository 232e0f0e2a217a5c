// sprite.json: parse; what parses must write back to a text that parses to the same bytes.
#include "fuzz_support.h"

#include "engine/sprite/sprite_meta.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace relume;
  const std::string text(reinterpret_cast<const char*>(data), size);
  sprite::SpriteMeta parsed;
  try {
    parsed = sprite::parse_sprite_json(text, "fuzz-sprite.json");
  } catch (const Error& error) {
    fuzz::expect_clear_error(error, "fuzz-sprite.json");
    return 0;
  }
  const std::string written = sprite::to_json(parsed);
  sprite::SpriteMeta reparsed;
  try {
    reparsed = sprite::parse_sprite_json(written, "fuzz-sprite-written.json");
  } catch (const Error& error) {
    std::fprintf(stderr, "an accepted sprite.json does not read back: %s\n%s\n", error.what(), written.c_str());
    std::abort();
  }
  fuzz::expect(sprite::to_json(reparsed) == written, "a written sprite.json reads back to the same text");
  return 0;
}
