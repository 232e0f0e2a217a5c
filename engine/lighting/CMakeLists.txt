# Lighting on the CPU: the lights a scene holds, the double-precision reference of the model
# (docs/LIGHTING.md) and per-tile light lists. No GPU code: tests run without a Vulkan device.
add_library(relume_lighting
  lights.cpp
  reference.cpp
  light_binning.cpp)
target_include_directories(relume_lighting PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(relume_lighting PUBLIC glm::glm relume_public_headers relume_core PRIVATE relume_gpu_interface relume_warnings)
