# Scene input for the runtime (pure CPU): the paper's sprite.yaml and map loaders, the JSON scene format,
# and its lights as engine/lighting types (scene_lights.h).
add_library(relume_scene seed_sprite.cpp seed_map.cpp scene.cpp scene_lights.cpp)
target_include_directories(relume_scene PUBLIC ${PROJECT_SOURCE_DIR})
# relume_lighting is PUBLIC: scene.h names lighting::Falloff and scene_lights.h returns lighting types.
target_link_libraries(relume_scene PUBLIC relume_engine relume_lighting glm::glm
                      PRIVATE yaml-cpp nlohmann_json::nlohmann_json relume_warnings)
