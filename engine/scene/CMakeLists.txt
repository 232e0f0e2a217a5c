# Scene input for the runtime (pure CPU: no Vulkan): the paper's map loader, the JSON scene format, and
# its lights as engine/lighting types (scene_lights.h). Sprites are read through relume_sprite.
add_library(relume_scene paper_map.cpp scene.cpp scene_lights.cpp)
target_include_directories(relume_scene PUBLIC ${PROJECT_SOURCE_DIR})
# relume_lighting is PUBLIC: scene.h names lighting::Falloff and scene_lights.h returns lighting types.
target_link_libraries(relume_scene PUBLIC relume_sprite relume_lighting relume_image glm::glm
                      PRIVATE yaml-cpp nlohmann_json::nlohmann_json relume_warnings)
