# The GL2 path (gl2_renderer.h): the paper's OpenGL 2 renderer, for relume-bench. Headless through EGL
# (surfaceless Mesa), GL entry points through libepoxy.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
add_library(relume_gl2 STATIC gl2_renderer.cpp)
target_include_directories(relume_gl2 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(relume_gl2 PUBLIC relume_runtime PRIVATE PkgConfig::EPOXY PkgConfig::EGL relume_warnings)
