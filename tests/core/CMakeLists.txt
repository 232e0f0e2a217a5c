# engine/core: relume::Limits and every reader holding its input to them, UTF-8 checks: pure CPU.
find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(relume_limits_tests limits_test.cpp utf8_test.cpp numeric_inputs_test.cpp)
target_link_libraries(relume_limits_tests PRIVATE relume_core relume_runtime relume_model GTest::gtest_main relume_warnings)
target_compile_definitions(relume_limits_tests PRIVATE RELUME_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
target_include_directories(relume_limits_tests PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(relume_limits_tests DISCOVERY_TIMEOUT 60)
