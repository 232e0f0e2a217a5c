# Pure-CPU tests of the lighting reference and the tile binning: no GPU, no lavapipe environment.
add_executable(relume_lighting_tests lighting_test.cpp)
target_link_libraries(relume_lighting_tests PRIVATE relume_lighting GTest::gtest_main relume_warnings)
gtest_discover_tests(relume_lighting_tests DISCOVERY_TIMEOUT 60)
