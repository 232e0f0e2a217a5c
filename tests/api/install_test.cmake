# cmake -P script: installs the build into a scratch prefix and builds examples/ against it alone.
#   1. the install holds the public headers, the shared library, the CMake package and the pkg-config
#      file, and nothing internal: no engine/ headers, no exported symbol outside the public API;
#   2. examples/ configures with find_package(Relume) from that prefix and builds;
#   3. a program compiled as C++17 with `pkg-config --cflags --libs relume` alone links and runs.
# Inputs (-D): BUILD_DIR, EXAMPLES_DIR, WORK_DIR, CXX_COMPILER, NINJA; SANITIZE_FLAGS (a sanitizer build:
# the -fsanitize flags the programs that load its library must be built with).
cmake_minimum_required(VERSION 3.25)
foreach(var BUILD_DIR EXAMPLES_DIR WORK_DIR CXX_COMPILER NINJA)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_test.cmake needs -D${var}=...")
  endif()
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${output}")
  endif()
  set(out "${output}" PARENT_SCOPE)
endfunction()

set(prefix "${WORK_DIR}/prefix")
file(REMOVE_RECURSE "${WORK_DIR}")
run("${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")

# 1. what was installed
foreach(f include/relume/relume.h include/relume/error.h include/relume/version.h bin/relume)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
file(GLOB_RECURSE config "${prefix}/*/RelumeConfig.cmake")
file(GLOB_RECURSE pc "${prefix}/*/relume.pc")
file(GLOB_RECURSE library "${prefix}/*/librelume.so")
if(NOT config OR NOT pc OR NOT library)
  message(FATAL_ERROR "missing from the install: config '${config}', pkg-config '${pc}', library '${library}'")
endif()
file(GLOB_RECURSE headers RELATIVE "${prefix}" "${prefix}/include/*")
list(SORT headers)
if(NOT headers STREQUAL "include/relume/error.h;include/relume/limits.h;include/relume/relume.h;include/relume/version.h")
  message(FATAL_ERROR "the install holds headers beyond the public API: ${headers}")
endif()
# Exported symbols: the API's (relume::, relume::Error's typeinfo and vtable) and the C++ library's
# template instantiations the API code uses; nothing of the internal layers or of their dependencies.
find_program(NM nm REQUIRED)
run("${NM}" -DC --defined-only "${library}")
string(REPLACE "\n" ";" symbols "${out}")
set(api 0)
foreach(line IN LISTS symbols)
  string(REGEX REPLACE "^[0-9a-f]+ [A-Za-z] " "" name "${line}")
  if(name MATCHES "relume::(runtime|gpu|scene|sprite|lighting|platform|image|atlas|overlay|view|cli)::"
     OR name MATCHES "(^|[^A-Za-z])(glfw|OpenImageIO|OIIO|YAML|nlohmann|tinygltf|glslang)")
    message(FATAL_ERROR "librelume.so exports an internal symbol: ${name}")
  endif()
  if(name MATCHES "^relume::")
    math(EXPR api "${api} + 1")
  endif()
endforeach()
if(api LESS 20)
  message(FATAL_ERROR "librelume.so exports only ${api} relume:: symbols: is the API missing?\n${out}")
endif()

# 2. examples/ from the install alone
run("${CMAKE_COMMAND}" -S "${EXAMPLES_DIR}" -B "${WORK_DIR}/examples-build" -G Ninja
    "-DCMAKE_MAKE_PROGRAM=${NINJA}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_PREFIX_PATH=${prefix}"
    -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS=${SANITIZE_FLAGS}")
run("${NINJA}" -C "${WORK_DIR}/examples-build")

# 3. pkg-config alone
get_filename_component(pc_dir "${pc}" DIRECTORY)
find_program(PKG_CONFIG pkg-config REQUIRED)
execute_process(COMMAND "${CMAKE_COMMAND}" -E env "PKG_CONFIG_PATH=${pc_dir}" "${PKG_CONFIG}" --cflags --libs relume
                RESULT_VARIABLE rc OUTPUT_VARIABLE flags ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkg-config --cflags --libs relume failed: ${err}")
endif()
separate_arguments(flags UNIX_COMMAND "${flags}")
file(WRITE "${WORK_DIR}/pc/main.cpp" [=[
#include <relume/relume.h>
#include <cstdio>
int main() {
  relume::Camera camera;  // a type from the header; the call below needs the library
  try {
    relume::write_png("", relume::Image{});
  } catch (const relume::Error& e) {
    std::printf("relume %s, api %d: %s\n", RELUME_VERSION_STRING, RELUME_API_VERSION, e.what());
    return camera.zoom == 1.0 && e.kind() == relume::ErrorKind::usage ? 0 : 1;
  }
  return 1;
}
]=])
# C++17: what the package promises (cxx_std_17), so a game on an older standard can include the header.
separate_arguments(sanitize UNIX_COMMAND "${SANITIZE_FLAGS}")
run("${CXX_COMPILER}" -std=c++17 -Wall -Wextra -Werror ${sanitize} "${WORK_DIR}/pc/main.cpp" -o "${WORK_DIR}/pc/main" ${flags})
get_filename_component(lib_dir "${library}" DIRECTORY)
run("${CMAKE_COMMAND}" -E env "LD_LIBRARY_PATH=${lib_dir}" "${WORK_DIR}/pc/main")
message(STATUS "pkg-config program: ${out}")
