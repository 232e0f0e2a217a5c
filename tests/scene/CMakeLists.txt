# Pure-CPU tests of the scene input: the paper's sprites and map read in place from ../shared (never
# copied), broken inputs written to temporary folders, and the JSON scene format.
find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(relume_scene_tests scene_test.cpp)
target_link_libraries(relume_scene_tests PRIVATE relume_scene GTest::gtest_main relume_warnings)
target_compile_definitions(relume_scene_tests PRIVATE RELUME_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
gtest_discover_tests(relume_scene_tests DISCOVERY_TIMEOUT 60)
