// glTF import: the bytes as a .glb (when they start with its magic) or a .gltf; what loads must pose,
// at rest and in every animation, to finite bounds.
#include "fuzz_support.h"

#include <cmath>
#include <cstring>

#include "prerender/model/model.h"

namespace {
bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace relume;
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::string name = binary ? "fuzz-model.glb" : "fuzz-model.gltf";
  const auto file = fuzz::write_scratch_file(name, data, size);
  prerender::LoadOptions options;
  options.max_file_bytes = 16u << 20;  // keeps each run fast; the limit itself is what is tested
  options.max_image_dimension = 1024;
  try {
    auto model = prerender::load_gltf(file, options);
    auto rest = model->pose(std::nullopt, 0.0);
    fuzz::expect(finite(rest.bounds_min) && finite(rest.bounds_max), "the rest pose has finite bounds");
    for (size_t a = 0; a < model->animations().size(); ++a) {
      auto posed = model->pose(a, 0.5 * model->animations()[a].duration_s);
      fuzz::expect(finite(posed.bounds_min) && finite(posed.bounds_max), "an animated pose has finite bounds");
    }
  } catch (const Error& error) {
    fuzz::expect_clear_error(error, name);
  }
  return 0;
}
