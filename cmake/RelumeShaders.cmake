# relume_add_shader_library(<target>
#     SOURCE_DIR <dir>                 # shaders are named relative to this (e.g. shaders/glsl)
#     SHADERS <relative paths...>      # foo.frag sub/bar.vert ...; stage from the extension
#     [INCLUDE_DIRS <dirs...>]         # searched for #include after the including file's folder
#     [DEFINES NAME=VALUE...])         # -D for every shader of the library
#
# Compiles each shader with relume-shaderc at build time into the build tree:
#   <gen>/relume_shaders/<id>.h / <id>.cpp   one ShaderBlob `relume::shaders::<id>` per shader,
#                                            <id> = string(MAKE_C_IDENTIFIER <relative path>)
#   <gen>/relume_shaders/all.h               includes every generated header
#   <gen>/relume_shaders_registry.cpp        defines relume::shaders::all_shaders()
#   <gen>/spv/<id>.spv                       the SPIR-V, for spirv-val / inspection
# where <gen> is ${CMAKE_CURRENT_BINARY_DIR}/generated/<target>, and makes <target> a STATIC
# library of them. Its PUBLIC include dirs are <gen> (#include "relume_shaders/foo_frag.h") and
# tools/shaderc (shader_blob.h); it links Vulkan::Headers. Target properties:
# RELUME_SHADER_SPV_FILES (the .spv paths) and RELUME_SHADER_GENERATED_DIR (<gen>).
# A depfile per shader makes an edited include rebuild exactly the shaders that include it.
#
# The compiler is the relume_shaderc target when this build has it; a project without it (e.g.
# the nested test project) sets RELUME_SHADERC_EXECUTABLE to an already built relume-shaderc.
include_guard(GLOBAL)

set(RELUME_SHADERC_EXECUTABLE "" CACHE FILEPATH
    "relume-shaderc to run when the relume_shaderc target is not part of this build")

if(NOT TARGET Vulkan::Headers)
  find_package(Vulkan REQUIRED)
endif()

function(relume_add_shader_library target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "SOURCE_DIR" "SHADERS;INCLUDE_DIRS;DEFINES")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "relume_add_shader_library(${target}): unknown arguments ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_SOURCE_DIR)
    message(FATAL_ERROR "relume_add_shader_library(${target}): SOURCE_DIR is required")
  endif()
  if(NOT arg_SHADERS)
    message(FATAL_ERROR "relume_add_shader_library(${target}): SHADERS is empty")
  endif()

  if(TARGET relume_shaderc)
    set(shaderc "$<TARGET_FILE:relume_shaderc>")
    set(shaderc_depends relume_shaderc)  # target-level and file-level dependency
  elseif(RELUME_SHADERC_EXECUTABLE)
    set(shaderc "${RELUME_SHADERC_EXECUTABLE}")
    set(shaderc_depends "${RELUME_SHADERC_EXECUTABLE}")
  else()
    message(FATAL_ERROR "relume_add_shader_library(${target}): no relume_shaderc target in this build; "
                        "set RELUME_SHADERC_EXECUTABLE to a built relume-shaderc")
  endif()

  cmake_path(ABSOLUTE_PATH arg_SOURCE_DIR BASE_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" NORMALIZE
             OUTPUT_VARIABLE source_dir)
  set(common_args --include-dir "${source_dir}")
  foreach(dir IN LISTS arg_INCLUDE_DIRS)
    cmake_path(ABSOLUTE_PATH dir BASE_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" NORMALIZE)
    list(APPEND common_args --include-dir "${dir}")
  endforeach()
  foreach(define IN LISTS arg_DEFINES)
    list(APPEND common_args "-D${define}")
  endforeach()

  set(gen_root "${CMAKE_CURRENT_BINARY_DIR}/generated/${target}")
  set(gen_dir "${gen_root}/relume_shaders")
  set(ids "")
  set(generated "")
  set(spv_files "")
  foreach(shader IN LISTS arg_SHADERS)
    set(input "${source_dir}/${shader}")
    if(NOT EXISTS "${input}")
      message(FATAL_ERROR "relume_add_shader_library(${target}): ${input} does not exist")
    endif()
    string(MAKE_C_IDENTIFIER "${shader}" id)  # relume-shaderc derives the same name from --name
    if(id IN_LIST ids)
      message(FATAL_ERROR "relume_add_shader_library(${target}): ${shader} maps to the C++ name ${id} "
                          "like an earlier shader; rename one")
    endif()
    list(APPEND ids "${id}")

    set(header "${gen_dir}/${id}.h")
    set(source "${gen_dir}/${id}.cpp")
    set(spv "${gen_root}/spv/${id}.spv")
    set(depfile "${gen_root}/deps/${id}.d")
    file(RELATIVE_PATH label "${CMAKE_SOURCE_DIR}" "${input}")
    # The .spv comes first: it is the depfile's target and always rewritten, while header and
    # source keep their timestamps when unchanged (so editing a shader's code recompiles only
    # its .cpp, and a comment-only edit recompiles nothing).
    add_custom_command(
      OUTPUT "${spv}" "${header}" "${source}"
      COMMAND "${shaderc}" --input "${input}" --name "${shader}" --source-label "${label}" ${common_args}
              --out-header "${header}" --out-source "${source}" --spv "${spv}" --depfile "${depfile}"
      DEPENDS "${input}" ${shaderc_depends}
      DEPFILE "${depfile}"
      COMMENT "Compiling shader ${shader}"
      VERBATIM)
    list(APPEND generated "${header}" "${source}")
    list(APPEND spv_files "${spv}")
  endforeach()

  # Registry and aggregate header only change when the shader list does (file(CONFIGURE) leaves
  # an identical file alone, so re-running CMake does not recompile them).
  set(includes "")
  set(pointers "")
  foreach(id IN LISTS ids)
    string(APPEND includes "#include \"relume_shaders/${id}.h\"\n")
    string(APPEND pointers "      &${id},\n")
  endforeach()
  set(banner "// generated by relume_add_shader_library(${target}); do not edit\n")
  file(CONFIGURE OUTPUT "${gen_dir}/all.h" CONTENT "${banner}#pragma once\n\n${includes}" @ONLY)
  file(CONFIGURE OUTPUT "${gen_root}/relume_shaders_registry.cpp" CONTENT
"${banner}#include \"relume_shaders/all.h\"

namespace relume::shaders {

std::span<const ShaderBlob* const> all_shaders() {
  static const ShaderBlob* const shaders[] = {
${pointers}  };
  return shaders;
}

}  // namespace relume::shaders
" @ONLY)

  cmake_path(SET blob_header_dir NORMALIZE "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/../tools/shaderc")
  add_library(${target} STATIC ${generated} "${gen_dir}/all.h" "${gen_root}/relume_shaders_registry.cpp")
  target_include_directories(${target} PUBLIC "${gen_root}" "${blob_header_dir}")
  target_link_libraries(${target} PUBLIC Vulkan::Headers)
  target_compile_features(${target} PUBLIC cxx_std_20)  # shader_blob.h uses std::span
  if(TARGET relume_warnings)
    target_link_libraries(${target} PRIVATE relume_warnings)  # generated code stays warning-clean
  endif()
  set_target_properties(${target} PROPERTIES
    RELUME_SHADER_SPV_FILES "${spv_files}"
    RELUME_SHADER_GENERATED_DIR "${gen_root}")
endfunction()
