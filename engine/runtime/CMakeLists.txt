# The runtime: sprite pages on the GPU and the lit frame (G-buffer, lighting, forward passes). It reads
# sprites through relume_sprite and never links the pre-renderer.
add_library(relume_runtime sprite_source.cpp facing_coverage.cpp sprite_pages.cpp renderer.cpp scene_runtime.cpp reference_frame.cpp
            interface_checks.cpp)
target_include_directories(relume_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(relume_runtime PUBLIC relume_engine relume_lighting relume_sprite relume_scene relume_shaders
                      PRIVATE relume_warnings Threads::Threads)
