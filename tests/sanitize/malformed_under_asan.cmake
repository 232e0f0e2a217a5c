# Builds the model loader's tests with AddressSanitizer + UBSan in a build tree of their own and runs
# the refusal tests there: every malformed file must be refused without a memory error.
# -DSOURCE_DIR=... -DBINARY_DIR=... -DCXX=...
set(build "${BINARY_DIR}/asan")
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${build}" -G Ninja
                        -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo
                        -DRELUME_SANITIZE=ON -DRELUME_BUILD_BENCH=OFF
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the sanitizer build failed:\n${out}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${build}" --target relume_model_tests
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building relume_model_tests with sanitizers failed:\n${out}")
endif()
set(ENV{ASAN_OPTIONS} "detect_leaks=1:abort_on_error=0:halt_on_error=1")
set(ENV{UBSAN_OPTIONS} "halt_on_error=1:print_stacktrace=1")
set(ENV{LSAN_OPTIONS} "suppressions=${SOURCE_DIR}/tests/model/lsan.supp")
execute_process(COMMAND "${build}/tests/model/relume_model_tests" "--gtest_filter=*Malformed*:*Confinement*:*Mutations*"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "refusal tests under AddressSanitizer/UBSan failed (${rc}):\n${out}")
endif()
string(REGEX MATCH "\\[  PASSED  \\] [0-9]+ tests" passed "${out}")
if(NOT passed)
  message(FATAL_ERROR "no test ran under the sanitizers:\n${out}")
endif()
message(STATUS "${passed} under AddressSanitizer + UBSan")
