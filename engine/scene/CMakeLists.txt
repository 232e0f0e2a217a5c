# Scene input for the runtime (pure CPU): the paper's sprite.yaml and map, and the JSON scene format.
add_library(relume_scene seed_sprite.cpp seed_map.cpp scene.cpp)
target_include_directories(relume_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(relume_scene PUBLIC relume_engine glm::glm
                      PRIVATE yaml-cpp nlohmann_json::nlohmann_json relume_warnings)
