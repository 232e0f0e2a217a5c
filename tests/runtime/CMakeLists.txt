# The runtime on lavapipe with validation on: GPU lighting against the double-precision CPU reference,
# occlusion from reconstructed depth, sprite pages, object paths, the paper's sprites and map.
add_executable(relume_runtime_tests runtime_test.cpp synthetic_sprites.cpp)
target_link_libraries(relume_runtime_tests PRIVATE relume_runtime GTest::gtest_main relume_warnings)
target_compile_definitions(relume_runtime_tests PRIVATE RELUME_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
target_include_directories(relume_runtime_tests PRIVATE ${PROJECT_SOURCE_DIR})
relume_gpu_gtests(relume_runtime_tests)

# The whole-frame reference (engine/runtime/reference_frame.h) against the renderer on the paper's map.
add_executable(relume_reference_frame_tests reference_frame_test.cpp synthetic_sprites.cpp)
target_link_libraries(relume_reference_frame_tests PRIVATE relume_runtime GTest::gtest_main relume_warnings)
target_compile_definitions(relume_reference_frame_tests PRIVATE RELUME_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
target_include_directories(relume_reference_frame_tests PRIVATE ${PROJECT_SOURCE_DIR})
relume_gpu_gtests(relume_reference_frame_tests)
