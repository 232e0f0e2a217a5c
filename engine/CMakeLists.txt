# The one Vulkan backend: offline layer rendering (prerender/) and runtime lighting both use it.
add_library(relume_engine
  atlas/binary_tree_packer.cpp
  gpu/error.cpp
  gpu/device_selection.cpp
  gpu/context.cpp
  gpu/resources.cpp
  gpu/pipeline.cpp
  gpu/target.cpp
  image/image_io.cpp
  platform/window.cpp
  platform/swapchain.cpp
  demo/test_pattern.cpp
  overlay/text_overlay.cpp
  sprite/sprite_meta.cpp)
# view/dimetric.h is header-only: the projection shared by prerender/ and the runtime.
target_include_directories(relume_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(relume_engine
  PUBLIC Vulkan::Vulkan relume_shaders relume_gpu_interface glm::glm
  PRIVATE glfw PkgConfig::OpenImageIO nlohmann_json::nlohmann_json relume_warnings)
add_subdirectory(lighting)
add_subdirectory(scene)
add_subdirectory(runtime)
