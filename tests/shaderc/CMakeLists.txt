# Tests for relume-shaderc and relume_add_shader_library (cmake/RelumeShaders.cmake).
#   shaderc.ShadercCli.*           run the built tool on data/ and check outputs and diagnostics
#   shaderc.GeneratedBlobs.*       link a library built by relume_add_shader_library from data/
#   shaderc.nested_cmake_project   configure + build nested/ in a temp dir with the built tool
find_package(GTest REQUIRED)
include(GoogleTest)
find_program(RELUME_SPIRV_VAL spirv-val REQUIRED)
find_program(RELUME_NINJA ninja REQUIRED)

relume_add_shader_library(relume_shaderc_test_shaders
  SOURCE_DIR data
  SHADERS good.frag vertex.vert compute.comp sub/bar.vert
  INCLUDE_DIRS data/include
  DEFINES WORKGROUP=64)

add_executable(relume_shaderc_tests shaderc_cli_test.cpp generated_blob_test.cpp)
target_link_libraries(relume_shaderc_tests PRIVATE relume_shaderc_test_shaders GTest::gtest_main)
if(TARGET relume_warnings)
  target_link_libraries(relume_shaderc_tests PRIVATE relume_warnings)
endif()
target_compile_definitions(relume_shaderc_tests PRIVATE
  RELUME_SHADERC_PATH="$<TARGET_FILE:relume_shaderc>"
  RELUME_SHADERC_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  RELUME_SPIRV_VAL="${RELUME_SPIRV_VAL}"
  RELUME_SHADERC_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_dependencies(relume_shaderc_tests relume_shaderc)  # the CLI tests run the tool
gtest_discover_tests(relume_shaderc_tests TEST_PREFIX "shaderc.")

cmake_path(SET relume_cmake_dir NORMALIZE "${CMAKE_CURRENT_SOURCE_DIR}/../../cmake")
add_test(NAME shaderc.nested_cmake_project
  COMMAND "${CMAKE_COMMAND}"
    "-DSHADERC=$<TARGET_FILE:relume_shaderc>"
    "-DMODULE_DIR=${relume_cmake_dir}"
    "-DPROJECT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/nested"
    "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/nested_project"
    "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DNINJA=${RELUME_NINJA}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/nested_project_test.cmake")
set_tests_properties(shaderc.nested_cmake_project PROPERTIES TIMEOUT 120)
