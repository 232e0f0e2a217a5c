# relume-shaderc: GLSL -> SPIR-V -> C++ (header + source with the words and reflection), through
# the glslang library. cmake/RelumeShaders.cmake drives it at build time.
find_package(glslang CONFIG REQUIRED)  # no-op when the top level already found it
find_package(Threads REQUIRED)         # glslang::OSDependent links Threads::Threads
if(NOT TARGET Vulkan::Headers)
  find_package(Vulkan REQUIRED)
endif()

add_executable(relume_shaderc main.cpp compile.cpp reflect.cpp)
set_target_properties(relume_shaderc PROPERTIES OUTPUT_NAME relume-shaderc)
target_compile_features(relume_shaderc PRIVATE cxx_std_20)
# glslang::SPIRV pulls in the static SPIRV-Tools libraries, which also provide the validator
# compile.cpp runs (spirv-tools/libspirv.hpp).
target_link_libraries(relume_shaderc PRIVATE
  glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits Vulkan::Headers)
if(TARGET relume_warnings)
  target_link_libraries(relume_shaderc PRIVATE relume_warnings)
endif()
# Debian builds glslang without RTTI, so UBSan's vptr check (part of -fsanitize=undefined, which
# RELUME_SANITIZE adds) cannot link against glslang's classes. Source-level options come last on
# the command line, after relume_warnings' -fsanitize.
set_source_files_properties(compile.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
