# A minimal project using relume_add_shader_library with an already built relume-shaderc, the
# way nested_project_test.cmake drives it (see there for what it checks).
cmake_minimum_required(VERSION 3.25)
project(relume_shaderc_nested LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

include(RelumeShaders)  # found through -DCMAKE_MODULE_PATH=<repo>/cmake

option(WITH_BROKEN "Add a shader that does not compile" OFF)
set(shaders a.frag b.vert c.comp)
if(WITH_BROKEN)
  list(APPEND shaders broken.frag)
endif()
relume_add_shader_library(nested_shaders SOURCE_DIR shaders SHADERS ${shaders})

add_executable(nested_app main.cpp)
target_link_libraries(nested_app PRIVATE nested_shaders)
