# The glTF loader's tests (no GPU): the shared sample and malformed models, read in place from
# ../shared (never copied), and small models the tests write to temporary folders.
find_package(GTest REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
include(GoogleTest)
add_executable(relume_model_tests prerender_model_test.cpp)
target_link_libraries(relume_model_tests PRIVATE relume_model GTest::gtest_main nlohmann_json::nlohmann_json relume_warnings)
target_compile_definitions(relume_model_tests PRIVATE
  RELUME_MODELS_DIR="${PROJECT_SOURCE_DIR}/../shared/models"
  RELUME_TILE_MODELS_DIR="${PROJECT_SOURCE_DIR}/../shared/seed-assets/tile-models-gltf")
gtest_discover_tests(relume_model_tests DISCOVERY_TIMEOUT 60)
