# Supersample resolve and layer encodings: pure CPU, no GPU, so no lavapipe environment is needed.
add_executable(relume_layers_tests layers_test.cpp)
target_link_libraries(relume_layers_tests PRIVATE relume_prerender GTest::gtest_main relume_warnings)
gtest_discover_tests(relume_layers_tests DISCOVERY_TIMEOUT 60)
