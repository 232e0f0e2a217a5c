# The offline pre-renderer: glTF models -> lighting-ready sprite layers, on the shared Vulkan backend.
add_library(relume_prerender
  camera.cpp
  layers/layer_renderer.cpp
  output/texturepacker_json.cpp
  output/seed_format.cpp)
target_include_directories(relume_prerender PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(relume_prerender PUBLIC relume_engine relume_shaders glm::glm PRIVATE nlohmann_json::nlohmann_json relume_warnings)
