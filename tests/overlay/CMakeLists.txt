# The text overlay drawn headless on lavapipe and compared pixel by pixel with a CPU rendering of the
# same font data; validation on, any message fails.
add_executable(relume_overlay_tests overlay_test.cpp)
target_include_directories(relume_overlay_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # gpu_fixture.h
target_link_libraries(relume_overlay_tests PRIVATE relume_engine GTest::gtest_main relume_warnings)
relume_gpu_gtests(relume_overlay_tests)
