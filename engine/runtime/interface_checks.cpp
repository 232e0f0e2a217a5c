// Compile-time ties between the C++ types and the numbers the shaders use (shaders/glsl/relume/*.h):
// a reordered enum or a grown push block fails the build instead of shading with the wrong code.
#include "engine/lighting/lights.h"
#include "engine/lighting/reference.h"
#include "relume/push/sprite.h"
#include "relume/runtime.h"
#include "relume_shaders/sprite_vert.h"

namespace relume::runtime {

static_assert(uint32_t(lighting::Falloff::paper_linear) == gpu::kFalloffPaperLinear);
static_assert(uint32_t(lighting::Falloff::paper_squared) == gpu::kFalloffPaperSquared);
static_assert(uint32_t(lighting::Falloff::inverse_square) == gpu::kFalloffInverseSquare);

static_assert(uint32_t(lighting::ToneMap::clamp) == gpu::kToneMapClamp);
static_assert(uint32_t(lighting::ToneMap::reinhard) == gpu::kToneMapReinhard);
static_assert(uint32_t(lighting::ToneMap::aces_fitted) == gpu::kToneMapAcesFitted);

// Per-object data is read in the vertex shader only (docs/PERFORMANCE.md): its reflected push range is
// exactly the C++ block, and within the 128 bytes every device guarantees.
static_assert(sizeof(gpu::SpritePush) == shaders::sprite_vert_push_constant_size);
static_assert(sizeof(gpu::SpritePush) <= gpu::kMaxPushConstantBytes);

}  // namespace relume::runtime
