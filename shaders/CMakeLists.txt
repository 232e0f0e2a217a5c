# The shared C++/GLSL interface (relume/interface.h, relume/push/*.h) as a header-only target.
add_library(relume_gpu_interface INTERFACE)
target_include_directories(relume_gpu_interface INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/glsl)
target_link_libraries(relume_gpu_interface INTERFACE glm::glm)

# Every shader compiled to SPIR-V at build time; engine/ and prerender/ both link this library.
relume_add_shader_library(relume_shaders
  SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/glsl
  SHADERS
    fullscreen.vert
    test_pattern.frag
    textured_quad.vert
    textured_quad.frag
    text_overlay.vert
    text_overlay.frag
    prerender_layers.vert
    prerender_layers.frag
    sprite.vert
    sprite_gbuffer.frag
    sprite_forward.frag
    lighting_rects.vert
    lighting_resolve.frag)
target_link_libraries(relume_shaders PUBLIC relume_gpu_interface)
