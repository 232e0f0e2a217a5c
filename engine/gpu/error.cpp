#include "engine/gpu/error.h"

namespace relume::gpu {

const char* vk_result_name(VkResult result) {
  switch (result) {
#define RELUME_RESULT_CASE(r) \
  case r: return #r;
    RELUME_RESULT_CASE(VK_SUCCESS)
    RELUME_RESULT_CASE(VK_NOT_READY)
    RELUME_RESULT_CASE(VK_TIMEOUT)
    RELUME_RESULT_CASE(VK_EVENT_SET)
    RELUME_RESULT_CASE(VK_EVENT_RESET)
    RELUME_RESULT_CASE(VK_INCOMPLETE)
    RELUME_RESULT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    RELUME_RESULT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    RELUME_RESULT_CASE(VK_ERROR_INITIALIZATION_FAILED)
    RELUME_RESULT_CASE(VK_ERROR_DEVICE_LOST)
    RELUME_RESULT_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    RELUME_RESULT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    RELUME_RESULT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    RELUME_RESULT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    RELUME_RESULT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    RELUME_RESULT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    RELUME_RESULT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    RELUME_RESULT_CASE(VK_ERROR_FRAGMENTED_POOL)
    RELUME_RESULT_CASE(VK_ERROR_UNKNOWN)
    RELUME_RESULT_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    RELUME_RESULT_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
    RELUME_RESULT_CASE(VK_ERROR_FRAGMENTATION)
    RELUME_RESULT_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
    RELUME_RESULT_CASE(VK_PIPELINE_COMPILE_REQUIRED)
    RELUME_RESULT_CASE(VK_ERROR_SURFACE_LOST_KHR)
    RELUME_RESULT_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
    RELUME_RESULT_CASE(VK_SUBOPTIMAL_KHR)
    RELUME_RESULT_CASE(VK_ERROR_OUT_OF_DATE_KHR)
    RELUME_RESULT_CASE(VK_ERROR_INCOMPATIBLE_DISPLAY_KHR)
    RELUME_RESULT_CASE(VK_ERROR_VALIDATION_FAILED_EXT)
    RELUME_RESULT_CASE(VK_ERROR_INVALID_SHADER_NV)
#undef RELUME_RESULT_CASE
    default: return "VK_RESULT_UNKNOWN";
  }
}

namespace {
// What a user can do about the results that end a run, so they never just see a code.
const char* hint(VkResult result) {
  switch (result) {
    case VK_ERROR_DEVICE_LOST:
      return " (the GPU stopped responding: a driver crash, reset or hang; the run cannot continue)";
    case VK_ERROR_OUT_OF_DEVICE_MEMORY:
      return " (GPU memory is exhausted: reduce the image size or the number of sprite pages)";
    case VK_ERROR_OUT_OF_HOST_MEMORY: return " (system memory is exhausted)";
    case VK_TIMEOUT: return " (the GPU did not finish in time; the work was abandoned instead of hanging)";
    case VK_ERROR_LAYER_NOT_PRESENT:
      return " (install the Khronos validation layer: apt-get install vulkan-validationlayers)";
    case VK_ERROR_INCOMPATIBLE_DRIVER: return " (no Vulkan driver: install mesa-vulkan-drivers for lavapipe)";
    default: return "";
  }
}
}  // namespace

VulkanError::VulkanError(VkResult result, std::string_view doing)
    : Error(ErrorKind::gpu, std::string(doing) + " failed: " + vk_result_name(result) + hint(result)),
      result_(result) {}

}  // namespace relume::gpu
