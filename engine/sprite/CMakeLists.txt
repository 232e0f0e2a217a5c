# The sprite format, in one place (docs/SPRITE_FORMAT.md, docs/ENCODINGS.md): our sprite.json, the
# paper's sprite.yaml (read and written) and every layer codec. Pure CPU: no Vulkan, no glTF. The
# pre-renderer writes through it and the runtime reads through it.
add_library(relume_sprite sprite_meta.cpp encoding.cpp paper_sprite_read.cpp paper_sprite_write.cpp)
target_include_directories(relume_sprite PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(relume_sprite PUBLIC relume_image glm::glm
                      PRIVATE relume_gpu_interface nlohmann_json::nlohmann_json yaml-cpp relume_warnings)
