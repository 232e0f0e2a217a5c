// A sprite layer's PNG, read from a file as the runtime reads layers, with the size a sprite.json
// states as its limit; and the same bytes as an image inside a glTF buffer.
#include "fuzz_support.h"

#include <span>

#include "engine/image/cpu_image.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace relume;
  const auto file = fuzz::write_scratch_file("fuzz-layer.png", data, size);
  ReadLimits limits;
  limits.max_width = 512;
  limits.max_height = 512;
  try {
    CpuImage image = read_png_file(file, limits);
    fuzz::expect(image.width >= 1 && image.width <= 512 && image.height >= 1 && image.height <= 512,
                 "a decoded layer keeps within its stated size");
    fuzz::expect(
        image.pixels.size() == size_t(image.width) * image.height * image.channels * pixel_type_size(image.type),
        "a decoded layer holds exactly its pixels");
  } catch (const Error& error) {
    fuzz::expect_clear_error(error, "fuzz-layer.png");
  }
  try {
    decode_image_memory(std::span(reinterpret_cast<const std::byte*>(data), size), "fuzz-buffer-image", limits);
  } catch (const Error& error) {
    fuzz::expect_clear_error(error, "fuzz-buffer-image");
  }
  return 0;
}
