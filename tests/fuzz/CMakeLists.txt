# libFuzzer harnesses (-DRELUME_FUZZ=ON, clang; with -DRELUME_SANITIZE=ON they run under ASan + UBSan).
# ctest runs each for RELUME_FUZZ_SECONDS from a corpus seeded by the shared models and seed assets and
# by what `relume demo` writes (scene, sprite descriptions, layers, self-contained glTF models); new
# inputs it finds stay in the build tree's corpus folders. docs/TESTING.md has the long-run command.
set(RELUME_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz test runs for under ctest")
# A fixed seed makes CI's short runs repeat the same mutations (a landing fails for its own change, not
# for what a lucky seed found in old code); 0 draws a new seed each run, for the long runs that explore.
set(RELUME_FUZZ_SEED 1 CACHE STRING "libFuzzer -seed for the ctest runs (0: random)")

set(fuzz_targets scene_json sprite_json paper_sprite_yaml paper_map png_layer gltf)
set(fuzz_libs_scene_json relume_scene)
set(fuzz_libs_sprite_json relume_sprite)
set(fuzz_libs_paper_sprite_yaml relume_sprite)
set(fuzz_libs_paper_map relume_scene)
set(fuzz_libs_png_layer relume_image)
set(fuzz_libs_gltf relume_model)

set(fuzz_dir ${CMAKE_CURRENT_BINARY_DIR})
file(MAKE_DIRECTORY ${fuzz_dir}/findings)  # crash-*, leak-*, timeout-*, oom-* inputs, by harness
add_test(NAME Fuzz.Seeds COMMAND ${CMAKE_COMMAND} -DRELUME=$<TARGET_FILE:relume> -DSHARED_DIR=${SHARED_DIR}
         -DOUT=${fuzz_dir} -P ${CMAKE_CURRENT_SOURCE_DIR}/seed_corpora.cmake)
set_tests_properties(Fuzz.Seeds PROPERTIES ENVIRONMENT "${RELUME_TEST_ENV}" FIXTURES_SETUP fuzz_seeds TIMEOUT 600
                     LABELS fuzz)

foreach(target IN LISTS fuzz_targets)
  add_executable(relume_fuzz_${target} fuzz_${target}.cpp)
  target_include_directories(relume_fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(relume_fuzz_${target} PRIVATE ${fuzz_libs_${target}} relume_public_headers relume_warnings)
  target_link_options(relume_fuzz_${target} PRIVATE -fsanitize=fuzzer)
  # -timeout: one input taking this long is a hang (reported as a finding); -rss_limit_mb likewise for
  # memory; -max_len keeps the models' larger seeds from slowing every mutation.
  add_test(NAME Fuzz.${target}
           COMMAND $<TARGET_FILE:relume_fuzz_${target}> -max_total_time=${RELUME_FUZZ_SECONDS} -seed=${RELUME_FUZZ_SEED} -timeout=20
                   -rss_limit_mb=3072 -max_len=1048576 -print_final_stats=1 -close_fd_mask=1
                   -artifact_prefix=${fuzz_dir}/findings/${target}- ${fuzz_dir}/corpus/${target})
  # Harnesses that decode PNGs take full stacks for leaks: the suppression names a frame of OpenImageIO's
  # that the fast unwinder, stopping in libstdc++ (built without frame pointers), does not reach. It
  # costs executions, so the others keep the fast one.
  set(unwind "")
  if(target STREQUAL "png_layer" OR target STREQUAL "gltf")
    set(unwind ":fast_unwind_on_malloc=0")
  endif()
  set_tests_properties(Fuzz.${target} PROPERTIES FIXTURES_REQUIRED fuzz_seeds LABELS fuzz TIMEOUT 0
                       ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/sanitize/lsan.supp;ASAN_OPTIONS=detect_leaks=1:halt_on_error=1${unwind}")
endforeach()
