// The paper's sprite.yaml: parse; what parses must be a sprite.json that reads back.
#include "fuzz_support.h"

#include "engine/sprite/paper_sprite.h"
#include "engine/sprite/sprite_meta.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace relume;
  const std::string text(reinterpret_cast<const char*>(data), size);
  sprite::SpriteMeta parsed;
  try {
    parsed = sprite::parse_paper_sprite_yaml(text, "fuzz-sprite.yaml");
  } catch (const Error& error) {
    fuzz::expect_clear_error(error, "fuzz-sprite.yaml");
    return 0;
  }
  try {
    sprite::parse_sprite_json(sprite::to_json(parsed), "fuzz-sprite-written.json");
  } catch (const Error& error) {
    std::fprintf(stderr, "an accepted sprite.yaml is no valid sprite.json: %s\n", error.what());
    std::abort();
  }
  return 0;
}
