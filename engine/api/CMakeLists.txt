# The public API a game links: include/relume/*.h over engine/runtime, as one shared library whose only
# exported symbols are the API's (the internal static libraries stay hidden inside it). Installed with a
# CMake package (Relume::runtime) and a pkg-config file; the SPIR-V it needs is compiled into it.
add_library(relume_api SHARED runtime_api.cpp)
add_library(Relume::runtime ALIAS relume_api)
set_target_properties(relume_api PROPERTIES
  OUTPUT_NAME relume
  EXPORT_NAME runtime
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(relume_api PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(relume_api PUBLIC cxx_std_17)
target_link_libraries(relume_api PUBLIC Vulkan::Headers PRIVATE relume_runtime relume_engine glfw relume_warnings)
target_link_options(relume_api PRIVATE "LINKER:--exclude-libs,ALL")
# Every symbol resolved at link time; except in sanitizer and fuzzing builds, whose runtimes clang
# links into the executable only.
if(NOT RELUME_SANITIZE AND NOT RELUME_FUZZ)
  target_link_options(relume_api PRIVATE "LINKER:--no-undefined")
endif()
