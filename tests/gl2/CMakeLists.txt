# The GL2 path on Mesa's llvmpipe through EGL surfaceless: every variant of the paper's renderer draws
# the paper's map, held against the double-precision reference frame and against each other.
# The library lives in bench/ (built with RELUME_BUILD_BENCH).
if(NOT RELUME_BUILD_BENCH)
  return()
endif()
add_executable(relume_gl2_tests gl2_test.cpp)
target_link_libraries(relume_gl2_tests PRIVATE relume_gl2 relume_runtime GTest::gtest_main relume_warnings)
target_compile_definitions(relume_gl2_tests PRIVATE RELUME_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
relume_gpu_gtests(relume_gl2_tests PROPERTIES LABELS gl2)
# Without EGL (no vendor library for glvnd) the suite fails with the Gl2Error's message: never a silent skip.
add_test(NAME Gl2.MissingEglFailsWithItsMessage
         COMMAND ${CMAKE_COMMAND} -E env __EGL_VENDOR_LIBRARY_FILENAMES=${CMAKE_CURRENT_BINARY_DIR}/no-such-vendor.json
                 $<TARGET_FILE:relume_gl2_tests> --gtest_filter=Gl2.ContextIsDesktopGlOnSurfacelessEgl)
set_tests_properties(Gl2.MissingEglFailsWithItsMessage PROPERTIES LABELS gl2
                     PASS_REGULAR_EXPRESSION "EGL: no EGL_MESA_platform_surfaceless.*FAILED.*Gl2.ContextIsDesktopGlOnSurfacelessEgl")
