find_package(GTest REQUIRED)
include(GoogleTest)
find_program(SPIRV_VAL spirv-val REQUIRED)
find_program(XVFB_RUN xvfb-run REQUIRED)

# Every test runs on lavapipe (pinned, so results do not depend on the machine's GPU) with the
# validation layers on; any validation message fails the test that caused it.
set(LAVAPIPE_ICD /usr/share/vulkan/icd.d/lvp_icd.x86_64.json)
set(RELUME_TEST_ENV
  VK_ICD_FILENAMES=${LAVAPIPE_ICD}
  VK_DRIVER_FILES=${LAVAPIPE_ICD}
  RELUME_VALIDATION=1)

add_executable(relume_tests
  unit_test.cpp
  render_test.cpp
  validation_test.cpp
  spirv_val_test.cpp
  sprite_meta_test.cpp)
target_link_libraries(relume_tests PRIVATE relume_engine relume_prerender relume_test_support GTest::gtest_main relume_warnings)
target_compile_definitions(relume_tests PRIVATE RELUME_SPIRV_VAL="${SPIRV_VAL}")
gtest_discover_tests(relume_tests PROPERTIES ENVIRONMENT "${RELUME_TEST_ENV}" DISCOVERY_TIMEOUT 60)

# The CLI's frame writer thread (no GPU).
add_executable(relume_frame_writer_tests frame_writer_test.cpp ${PROJECT_SOURCE_DIR}/cli/frame_writer.cpp)
target_include_directories(relume_frame_writer_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(relume_frame_writer_tests PRIVATE relume_image GTest::gtest_main Threads::Threads relume_warnings)
gtest_discover_tests(relume_frame_writer_tests DISCOVERY_TIMEOUT 60)

# The windowed path needs an X server: the whole binary runs under Xvfb.
add_executable(relume_window_tests window_test.cpp)
target_link_libraries(relume_window_tests PRIVATE relume_engine relume_test_support GTest::gtest_main relume_warnings)
add_test(NAME Window.PresentsResizesAndCaptures
         COMMAND ${XVFB_RUN} -a -s "-screen 0 1024x768x24" $<TARGET_FILE:relume_window_tests>)
set_tests_properties(Window.PresentsResizesAndCaptures PROPERTIES ENVIRONMENT "${RELUME_TEST_ENV}" TIMEOUT 120)

# The executable as a user runs it.
set(CLI_OUT ${CMAKE_CURRENT_BINARY_DIR}/cli-out)
add_test(NAME Cli.Version COMMAND relume --version)
set_tests_properties(Cli.Version PROPERTIES PASS_REGULAR_EXPRESSION "relume ${PROJECT_VERSION}")
add_test(NAME Cli.Help COMMAND relume --help)
set_tests_properties(Cli.Help PROPERTIES PASS_REGULAR_EXPRESSION "info.*demo")
add_test(NAME Cli.InfoNamesLlvmpipe COMMAND relume info)
set_tests_properties(Cli.InfoNamesLlvmpipe PROPERTIES ENVIRONMENT "${RELUME_TEST_ENV}"
                     PASS_REGULAR_EXPRESSION "chosen: \\[[0-9]+\\] llvmpipe.*driver: llvmpipe"
                     FAIL_REGULAR_EXPRESSION "validation (error|warning)")
# A requested but missing validation layer is an error, not a silent run without validation.
add_test(NAME Cli.MissingValidationLayerIsAnError
         COMMAND ${CMAKE_COMMAND} -E env VK_LAYER_PATH=${CMAKE_CURRENT_BINARY_DIR}/no-layers
                 VK_ICD_FILENAMES=${LAVAPIPE_ICD} $<TARGET_FILE:relume> --validation info)
set_tests_properties(Cli.MissingValidationLayerIsAnError PROPERTIES
                     PASS_REGULAR_EXPRESSION "relume info: GPU or driver error: .*VK_ERROR_LAYER_NOT_PRESENT")
# ... and exits 3, the GPU/driver class.
add_test(NAME Cli.MissingValidationLayerExitsWithGpuCode
         COMMAND ${CMAKE_COMMAND} -DEXPECT_RC=3 "-DEXPECT_STDERR=^relume info: GPU or driver error"
                 "-DCOMMAND=${CMAKE_COMMAND}|-E|env|VK_LAYER_PATH=${CMAKE_CURRENT_BINARY_DIR}/no-layers|VK_ICD_FILENAMES=${LAVAPIPE_ICD}|$<TARGET_FILE:relume>|--validation|info"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)

# Lower layers never include higher ones (engine/ never includes prerender/ or cli/; the pure-CPU
# libraries include no Vulkan, window or glTF code); the bad tree shows the check can fail.
add_test(NAME Layering.LowerLayersNeverIncludeHigherOnes
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/layering_test.cmake)
add_test(NAME Layering.ABrokenRuleIsReported
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layering/bad
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/layering_test.cmake)
set_tests_properties(Layering.ABrokenRuleIsReported PROPERTIES
                     PASS_REGULAR_EXPRESSION "engine/sprite/bad.h includes prerender/prerender.h.*engine/sprite/bad.h includes engine/gpu/context.h")

# What a user meets: data safety (nothing of theirs is replaced without --force), one exit code per class,
# messages that start "relume <command>:", --quiet against warnings (tests/cli_cases_test.cmake).
foreach(case prerender_keeps_user_folder prerender_force_replaces prerender_replaces_its_own_sprite
             prerender_refuses_dot_root_home_and_model_folder render_keeps_user_png demo_keeps_user_folder
             oversized_facing_is_bad_input write_failure_is_an_io_error usage_errors_name_the_command
             not_a_gltf_file_is_bad_input quiet_keeps_warnings gpu_timeout_ends_cleanly)
  add_test(NAME Cli.User.${case} COMMAND ${CMAKE_COMMAND} -DCASE=${case} -DRELUME=$<TARGET_FILE:relume>
           -DMODEL=${PROJECT_SOURCE_DIR}/../shared/models/Box/glTF-Binary/Box.glb
           -DSCENE=${PROJECT_SOURCE_DIR}/../shared/seed-assets/maps/testMap.yaml
           -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli-user/${case} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_cases_test.cmake)
  set_tests_properties(Cli.User.${case} PROPERTIES ENVIRONMENT "${RELUME_TEST_ENV}")
endforeach()
add_test(NAME Cli.DemoWritesPng COMMAND ${CMAKE_COMMAND}
         -DRELUME=$<TARGET_FILE:relume> -DOUT=${CLI_OUT}/demo.png
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_demo_test.cmake)
set_tests_properties(Cli.DemoWritesPng PROPERTIES ENVIRONMENT "${RELUME_TEST_ENV}")

add_subdirectory(shaderc)
add_subdirectory(atlas)
add_subdirectory(layers)
add_subdirectory(model)
add_subdirectory(lighting)
add_subdirectory(scene)
add_subdirectory(prerender)
add_subdirectory(runtime)
add_subdirectory(procedural)
add_subdirectory(overlay)
add_subdirectory(gl2)
add_subdirectory(api)

# `relume prerender` as a user runs it: exit codes 0 ok, 1 bad input, 2 usage.
set(SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared)
function(relume_cli_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "RC;STDERR;STDOUT;FILE;REMOVE" "COMMAND")
  set(defines -DEXPECT_RC=${arg_RC})
  foreach(key STDERR STDOUT FILE REMOVE)
    if(DEFINED arg_${key})
      list(APPEND defines "-DEXPECT_${key}=${arg_${key}}")
    endif()
  endforeach()
  if(DEFINED arg_REMOVE)
    list(APPEND defines "-DREMOVE=${arg_REMOVE}")
  endif()
  string(REPLACE ";" "|" command "${arg_COMMAND}")  # ctest would split a list; the script splits "|"
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${command}" ${defines}
           -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${RELUME_TEST_ENV}")
endfunction()

relume_cli_test(Cli.PrerenderHelpDocumentsEveryOption RC 0
  COMMAND $<TARGET_FILE:relume> prerender --help
  STDOUT "--up-axis.*--angle.*--facings.*--rotations.*--size.*--pixels-per-unit.*--fit.*--zoom.*--animation.*--fps.*--supersample.*--texture.*--layers.*--normal-encoding.*--offset-encoding.*--atlas.*--compat.*--quiet")
relume_cli_test(Cli.PrerenderWritesASprite RC 0
  COMMAND $<TARGET_FILE:relume> prerender ${SHARED_DIR}/models/Box/glTF-Binary/Box.glb --out ${CLI_OUT}/box --facings 4
  STDOUT "cli-out/box" FILE ${CLI_OUT}/box/sprite.json REMOVE ${CLI_OUT}/box)
relume_cli_test(Cli.PrerenderMalformedModelIsBadInput RC 1
  COMMAND $<TARGET_FILE:relume> prerender ${SHARED_DIR}/models/malformed/tinygltf/invalid-buffer-view-index.gltf --out ${CLI_OUT}/bad
  STDERR "invalid-buffer-view-index.gltf: accessors\\[0\\].bufferView: no such bufferView")
relume_cli_test(Cli.PrerenderBadSizeIsAUsageError RC 2
  COMMAND $<TARGET_FILE:relume> prerender ${SHARED_DIR}/models/Box/glTF-Binary/Box.glb --size 12 --out ${CLI_OUT}/bad
  STDERR "--size")
relume_cli_test(Cli.PrerenderUnknownAnimationIsAUsageError RC 2
  COMMAND $<TARGET_FILE:relume> prerender ${SHARED_DIR}/models/Box/glTF-Binary/Box.glb --animation Walk --out ${CLI_OUT}/bad
  STDERR "no animation 'Walk'")

relume_cli_test(Cli.PrerenderBadFpsIsAUsageError RC 2
  COMMAND $<TARGET_FILE:relume> prerender ${SHARED_DIR}/models/Box/glTF-Binary/Box.glb --fps Walk=fast --out ${CLI_OUT}/bad
  STDERR "--fps: expected N or NAME=N")
relume_cli_test(Cli.PrerenderFpsForAnAnimationNotRenderedIsAUsageError RC 2
  COMMAND $<TARGET_FILE:relume> prerender ${SHARED_DIR}/models/Fox.glb --animation Walk --fps Run=8 --out ${CLI_OUT}/bad
  STDERR "'Run' is not an animation given to --animation")

# `relume render` as a user runs it: the paper's map headless, bad scenes refused with file + field.
relume_cli_test(Cli.RenderPaperMapWritesFrames RC 0
  COMMAND $<TARGET_FILE:relume> --validation render ${SHARED_DIR}/seed-assets/maps/testMap.yaml --out ${CLI_OUT}/map.png --frames 2 --width 320 --height 240
  STDOUT "map-0000.png.*map-0001.png" FILE ${CLI_OUT}/map-0001.png REMOVE ${CLI_OUT}/map-0001.png)
file(WRITE ${CLI_OUT}/bad-scene.json "{\"format\": \"relume-scene\", \"version\": 1, \"sprites\": [{\"name\": \"t\", \"path\": \"no-such-folder\"}], \"objects\": []}")
relume_cli_test(Cli.RenderMissingSpriteIsBadInput RC 1
  COMMAND $<TARGET_FILE:relume> render ${CLI_OUT}/bad-scene.json --out ${CLI_OUT}/bad.png
  STDERR "bad-scene.json: sprites\\[0\\]: sprite \"t\": .*no-such-folder")
relume_cli_test(Cli.RenderMissingSceneIsBadInput RC 1
  COMMAND $<TARGET_FILE:relume> render ${CLI_OUT}/no-such-scene.json --out ${CLI_OUT}/bad.png
  STDERR "no-such-scene.json")

# Every malformed model refused under AddressSanitizer + UBSan (a separate build tree; minutes).
add_test(NAME Sanitizers.MalformedModelsRefusedUnderAsan
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${CMAKE_BINARY_DIR}
                 -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/sanitize/malformed_under_asan.cmake)
set_tests_properties(Sanitizers.MalformedModelsRefusedUnderAsan PROPERTIES TIMEOUT 1500)

# `relume view` under Xvfb: the screenshot of frame 5 must show the scene `relume render` draws at
# frame 0 (paused: the same lights, strict; moving: loose) with the overlay's text in the corner.
add_executable(relume_view_check view_check.cpp)
target_link_libraries(relume_view_check PRIVATE relume_engine relume_warnings)
foreach(mode paused moving)
  add_test(NAME View.ScreenshotShowsTheScene.${mode} COMMAND ${CMAKE_COMMAND}
           -DRELUME=$<TARGET_FILE:relume> -DCHECK=$<TARGET_FILE:relume_view_check> -DXVFB_RUN=${XVFB_RUN}
           -DSCENE=${SHARED_DIR}/seed-assets/maps/testMap.yaml -DOUT=${CLI_OUT}/view-${mode} -DMODE=${mode}
           -P ${CMAKE_CURRENT_SOURCE_DIR}/view_test.cmake)
  set_tests_properties(View.ScreenshotShowsTheScene.${mode} PROPERTIES ENVIRONMENT "${RELUME_TEST_ENV}" TIMEOUT 180)
endforeach()
relume_cli_test(View.MissingSceneIsBadInput RC 1
  COMMAND $<TARGET_FILE:relume> view ${CLI_OUT}/no-such-scene.json --frames 1
  STDERR "no-such-scene.json: \\(file\\): cannot be opened")
# Without a display the viewer says so and exits with kGpuError (3), after the scene parsed fine.
relume_cli_test(View.NoDisplayIsAGpuError RC 3
  COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
          $<TARGET_FILE:relume> view ${SHARED_DIR}/seed-assets/maps/testMap.yaml --frames 1
  STDERR "display")
relume_cli_test(View.ScreenshotWithoutFramesIsAUsageError RC 2
  COMMAND $<TARGET_FILE:relume> view ${SHARED_DIR}/seed-assets/maps/testMap.yaml --screenshot ${CLI_OUT}/x.png
  STDERR "--screenshot needs --frames")
