# The runtime: sprite pages on the GPU and the lit frame (G-buffer, lighting, forward passes).
add_library(relume_runtime sprite_source.cpp sprite_pages.cpp renderer.cpp scene_runtime.cpp)
target_include_directories(relume_runtime PUBLIC ${PROJECT_SOURCE_DIR})
# The layer decoders live beside their encoders in prerender/layers/encoding (one place per formula).
target_link_libraries(relume_runtime PUBLIC relume_engine relume_lighting relume_scene relume_shaders
                      PRIVATE relume_prerender relume_warnings)
