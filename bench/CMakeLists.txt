# Speed is measured here, never asserted in tests. Each program prints the device and driver it ran on.
find_package(benchmark REQUIRED)
add_executable(relume_bench_backend backend_bench.cpp)
target_link_libraries(relume_bench_backend PRIVATE relume_engine relume_test_support benchmark::benchmark relume_warnings)

add_executable(relume_bench_prerender prerender_bench.cpp)
target_link_libraries(relume_bench_prerender PRIVATE relume_prerender benchmark::benchmark relume_warnings)
target_compile_definitions(relume_bench_prerender PRIVATE RELUME_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

# Per-object push constants vs. the instance buffer on the runtime's frame (docs/PERFORMANCE.md).
add_executable(relume_bench_runtime runtime_bench.cpp)
target_link_libraries(relume_bench_runtime PRIVATE relume_runtime relume_engine benchmark::benchmark relume_warnings)
target_compile_definitions(relume_bench_runtime PRIVATE RELUME_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

# The CPU side of a frame: per-tile light lists.
add_executable(relume_bench_lighting lighting_bench.cpp)
target_link_libraries(relume_bench_lighting PRIVATE relume_lighting benchmark::benchmark relume_warnings)
add_subdirectory(gl2)
