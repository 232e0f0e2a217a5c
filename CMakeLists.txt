cmake_minimum_required(VERSION 3.25)
project(relume VERSION 0.1.0 LANGUAGES CXX)

# Options: everything defaults to what a developer on Debian 12 wants.
option(RELUME_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(RELUME_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RELUME_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(RELUME_SANITIZE "Build with AddressSanitizer and UBSan (float-cast-overflow included; any report aborts)" OFF)
option(RELUME_FUZZ "Build the libFuzzer harnesses in tests/fuzz/ (needs clang)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every library ends up inside the shared runtime library (engine/api), so all code is position-independent.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Every dependency is a Debian 12 package (see README.md for the apt-get line).
find_package(Vulkan 1.3 REQUIRED)
find_package(glslang REQUIRED CONFIG)
find_package(glfw3 3.3 REQUIRED CONFIG)
find_package(glm REQUIRED CONFIG)
find_package(TinyGLTF REQUIRED CONFIG)
# Debian 12's OpenImageIOConfig.cmake names tools and Python modules that the -dev package does not
# install, so it fails unless openimageio-tools and python3-openimageio are present: use its .pc file.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO>=2.4)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(yaml-cpp 0.7 REQUIRED CONFIG)
find_package(Threads REQUIRED)

# Warnings apply to our own targets only (imported targets are unaffected). Vulkan structs are written
# `VkX info{VK_STRUCTURE_TYPE_X}` (the rest zero-initialised by the language), which
# -Wmissing-field-initializers would flag on every line.
add_library(relume_warnings INTERFACE)
target_compile_options(relume_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion -Wno-missing-field-initializers $<$<BOOL:${RELUME_WERROR}>:-Werror>)
# float-cast-overflow is named because GCC's -fsanitize=undefined leaves it out (a 1e30 s timeout once
# slipped through that way); no recovery, so a report fails the test that caused it.
set(relume_sanitizers address,undefined,float-cast-overflow)
if(RELUME_SANITIZE)
  target_compile_options(relume_warnings INTERFACE -fsanitize=${relume_sanitizers} -fno-sanitize-recover=all
                         -fno-omit-frame-pointer)
  target_link_options(relume_warnings INTERFACE -fsanitize=${relume_sanitizers})
endif()
if(RELUME_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RELUME_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage for the fuzzer in every library; the harnesses alone link libFuzzer's main.
  target_compile_options(relume_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(RelumeShaders)
include(GNUInstallDirs)

# The public headers (include/relume/, and version.h generated into the build tree), which every layer
# may include: relume/error.h is the one error type.
configure_file(cmake/version.h.in ${PROJECT_BINARY_DIR}/include/relume/version.h @ONLY)
add_library(relume_public_headers INTERFACE)
target_include_directories(relume_public_headers INTERFACE ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include)

add_subdirectory(tools/shaderc)
add_subdirectory(shaders)
add_subdirectory(engine)
add_subdirectory(prerender)
add_subdirectory(cli)

# `cmake --install`: the executable, and the runtime as a package a game links (docs/API.md).
install(TARGETS relume RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS relume_api EXPORT RelumeTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES include/relume/relume.h include/relume/error.h include/relume/limits.h ${PROJECT_BINARY_DIR}/include/relume/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/relume)
include(CMakePackageConfigHelpers)
set(relume_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/Relume)
install(EXPORT RelumeTargets NAMESPACE Relume:: DESTINATION ${relume_cmake_dir})
configure_package_config_file(cmake/RelumeConfig.cmake.in ${PROJECT_BINARY_DIR}/RelumeConfig.cmake
                              INSTALL_DESTINATION ${relume_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/RelumeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/RelumeConfig.cmake ${PROJECT_BINARY_DIR}/RelumeConfigVersion.cmake
        DESTINATION ${relume_cmake_dir})
file(RELATIVE_PATH RELUME_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(cmake/relume.pc.in ${PROJECT_BINARY_DIR}/relume.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/relume.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(RELUME_BUILD_TESTS OR RELUME_BUILD_BENCH)
  add_subdirectory(tests/support)
endif()
if(RELUME_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RELUME_BUILD_BENCH)
  add_subdirectory(bench)
endif()
