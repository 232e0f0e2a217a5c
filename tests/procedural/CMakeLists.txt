# The demo's procedural glTF models: they load cleanly, have the documented shape and bytes that never
# change, and pre-render (on lavapipe, validation on) like the paper's own tiles.
add_executable(relume_procedural_tests procedural_test.cpp demo_character_test.cpp)
target_link_libraries(relume_procedural_tests PRIVATE relume_prerender relume_model nlohmann_json::nlohmann_json
                      GTest::gtest_main relume_warnings)
target_include_directories(relume_procedural_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# The seed sprites are read in place (never copied into the project).
target_compile_definitions(relume_procedural_tests PRIVATE RELUME_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
relume_gpu_gtests(relume_procedural_tests)
