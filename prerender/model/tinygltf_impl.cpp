// The only translation unit with tinygltf's implementation. The TINYGLTF_NO_* options come from
// prerender/CMakeLists.txt so that every file including tiny_gltf.h sees the same class layout: no
// stb_image (images are decoded by engine/image after a magic-byte check), no image writing, and no
// loading of external images (the loader reads them itself, confined to the model's folder).
// tinygltf's only live asserts are in Value::Get(); the loader checks the type before every call.
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
