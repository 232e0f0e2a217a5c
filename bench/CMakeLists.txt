# Speed is measured here, never asserted in tests. Each program prints the device and driver it ran on.
find_package(benchmark REQUIRED)
add_executable(relume_bench_backend backend_bench.cpp)
target_link_libraries(relume_bench_backend PRIVATE relume_engine relume_test_support benchmark::benchmark relume_warnings)

add_executable(relume_bench_prerender prerender_bench.cpp)
target_link_libraries(relume_bench_prerender PRIVATE relume_prerender benchmark::benchmark relume_warnings)
target_compile_definitions(relume_bench_prerender PRIVATE RELUME_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

# The pre-renderer's peak memory against its view count, views kept vs rendered twice (issue 12).
add_executable(relume_bench_prerender_memory prerender_memory_bench.cpp)
target_compile_definitions(relume_bench_prerender_memory PRIVATE RELUME_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
                           RELUME_CLI="$<TARGET_FILE:relume>")
target_link_libraries(relume_bench_prerender_memory PRIVATE relume_warnings)
add_dependencies(relume_bench_prerender_memory relume)

# Per-object push constants vs. the instance buffer on the runtime's frame (docs/PERFORMANCE.md).
add_executable(relume_bench_runtime runtime_bench.cpp)
target_link_libraries(relume_bench_runtime PRIVATE relume_runtime relume_engine benchmark::benchmark relume_warnings)
target_compile_definitions(relume_bench_runtime PRIVATE RELUME_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

# The CPU side of a frame: per-tile light lists.
add_executable(relume_bench_lighting lighting_bench.cpp)
target_link_libraries(relume_bench_lighting PRIVATE relume_lighting benchmark::benchmark relume_warnings)
add_subdirectory(gl2)

# relume-bench (issue 10): every rendering path in one interleaved run, each speed beside its error against
# the whole-frame reference; results.json, results.md and chart.png.
option(RELUME_BENCH_GL2 "relume-bench includes the GL2 path (bench/gl2, EGL + libepoxy)" ON)
add_executable(relume-bench relume_bench.cpp bench_common.cpp accuracy.cpp chart.cpp)
target_include_directories(relume-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(relume-bench PRIVATE relume_runtime relume_engine relume_prerender CLI11::CLI11
                      nlohmann_json::nlohmann_json relume_warnings)
target_compile_definitions(relume-bench PRIVATE RELUME_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
                           RELUME_BENCH_GL2=$<BOOL:${RELUME_BENCH_GL2}>)
if(RELUME_BENCH_GL2)
  target_link_libraries(relume-bench PRIVATE relume_gl2)
endif()

# A smoke run so the program cannot rot: every path on one small configuration, 10 frames, into a
# scratch folder; the three files must exist and results.json must hold the expected keys. In the suite's
# environment (tests/CMakeLists.txt: lavapipe, validation on); labelled fast: it takes seconds.
if(RELUME_BUILD_TESTS)
  add_test(NAME Bench.QuickRunWritesResults
           COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:relume-bench> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke-results
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.cmake)
  set_tests_properties(Bench.QuickRunWritesResults PROPERTIES LABELS "bench;fast" TIMEOUT 300
                       ENVIRONMENT "${RELUME_TEST_ENV}")
  # The accuracy table's smoke run (issue 11): the benchmark scene only, 3 frames per row.
  add_test(NAME Bench.AccuracyQuickRunWritesTheTable
           COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:relume-bench> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/accuracy-smoke
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/accuracy_smoke_test.cmake)
  set_tests_properties(Bench.AccuracyQuickRunWritesTheTable PROPERTIES LABELS "bench" TIMEOUT 900
                       ENVIRONMENT "${RELUME_TEST_ENV}")
endif()
