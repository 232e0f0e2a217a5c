# cmake -P script: builds tests/shaderc/nested (a copy, so touching files leaves the source tree
# alone) with relume_add_shader_library and an already built relume-shaderc, and checks
#   1. a clean build works, links, runs, and a second `ninja -n` has nothing to do;
#   2. touching an included header dirties exactly the shaders that include it (also indirectly);
#   3. a broken shader fails the build with `<path>/broken.frag:<line>: error:`, leaving no outputs.
# Inputs (-D): SHADERC, MODULE_DIR (repo cmake/), PROJECT_DIR, WORK_DIR, CXX_COMPILER, NINJA.
cmake_minimum_required(VERSION 3.25)

foreach(var SHADERC MODULE_DIR PROJECT_DIR WORK_DIR CXX_COMPILER NINJA)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "nested_project_test.cmake needs -D${var}=...")
  endif()
endforeach()

set(src "${WORK_DIR}/src")
set(build "${WORK_DIR}/build")
file(REMOVE_RECURSE "${WORK_DIR}")
file(COPY "${PROJECT_DIR}/" DESTINATION "${src}")

# Runs a command, stores combined output in `out`; fails the test unless the exit code is as expected.
function(run expect_success)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(expect_success AND NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${output}")
  elseif(NOT expect_success AND rc EQUAL 0)
    message(FATAL_ERROR "succeeded but should have failed: ${ARGN}\n${output}")
  endif()
  set(out "${output}" PARENT_SCOPE)
endfunction()

function(expect_contains text needle what)
  string(FIND "${text}" "${needle}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${what}: expected to find '${needle}' in:\n${text}")
  endif()
endfunction()

function(expect_not_contains text needle what)
  string(FIND "${text}" "${needle}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "${what}: did not expect '${needle}' in:\n${text}")
  endif()
endfunction()

# 1. configure, build, run; then nothing left to do
run(TRUE "${CMAKE_COMMAND}" -S "${src}" -B "${build}" -G Ninja
    "-DCMAKE_MAKE_PROGRAM=${NINJA}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
    "-DCMAKE_MODULE_PATH=${MODULE_DIR}" "-DRELUME_SHADERC_EXECUTABLE=${SHADERC}")
run(TRUE "${NINJA}" -C "${build}")
expect_contains("${out}" "Compiling shader a.frag" "first build")
run(TRUE "${build}/nested_app")
expect_contains("${out}" "3 shaders" "nested_app")
run(TRUE "${NINJA}" -C "${build}" -n)
expect_contains("${out}" "no work to do" "rebuild right after a build")

# 2. an include edit rebuilds its includers only
file(TOUCH "${src}/shaders/common/light.h")
run(TRUE "${NINJA}" -C "${build}" -n -d explain)
expect_contains("${out}" "Compiling shader a.frag" "after touching common/light.h")
expect_contains("${out}" "Compiling shader c.comp" "after touching common/light.h (via util.h)")
expect_not_contains("${out}" "Compiling shader b.vert" "after touching common/light.h")
run(TRUE "${NINJA}" -C "${build}")
run(TRUE "${NINJA}" -C "${build}" -n)
expect_contains("${out}" "no work to do" "rebuild after the include edit was built")

file(TOUCH "${src}/shaders/b.vert")
run(TRUE "${NINJA}" -C "${build}" -n)
expect_contains("${out}" "Compiling shader b.vert" "after touching b.vert")
expect_not_contains("${out}" "Compiling shader a.frag" "after touching b.vert")
expect_not_contains("${out}" "Compiling shader c.comp" "after touching b.vert")

# 3. a broken shader fails the build with a clickable location
run(TRUE "${CMAKE_COMMAND}" -S "${src}" -B "${build}" -DWITH_BROKEN=ON)
run(FALSE "${NINJA}" -C "${build}")
expect_contains("${out}" "${src}/shaders/broken.frag:6: error:" "build with broken.frag")
expect_contains("${out}" "missing_value" "build with broken.frag")
file(GLOB_RECURSE leftovers "${build}/generated/*broken_frag*")
if(leftovers)
  message(FATAL_ERROR "a failed shader left outputs behind: ${leftovers}")
endif()
message(STATUS "nested project: all checks passed")
