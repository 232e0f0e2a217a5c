# The public API as a game sees it: the shared library and include/relume/ only.
add_executable(relume_api_tests api_test.cpp)
# relume_image and nlohmann only to read a sprite's own files for expected images.
target_link_libraries(relume_api_tests PRIVATE Relume::runtime relume_image nlohmann_json::nlohmann_json
                      GTest::gtest_main relume_warnings)
set(api_out ${CMAKE_CURRENT_BINARY_DIR}/out)
file(MAKE_DIRECTORY ${api_out})
target_compile_definitions(relume_api_tests PRIVATE RELUME_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
                           RELUME_API_TEST_CLI_MAP="${api_out}/cli-map.png"
                           RELUME_API_TEST_ANIMATED="${api_out}/box-animated" RELUME_CLI="$<TARGET_FILE:relume>")
relume_gpu_gtests(relume_api_tests PROPERTIES FIXTURES_REQUIRED api_inputs)
add_test(NAME Api.PrerenderAnimatedBox
         COMMAND relume prerender ${PROJECT_SOURCE_DIR}/../shared/models/BoxAnimated/glTF-Binary/BoxAnimated.glb
                 --out ${api_out}/box-animated --facings 2 --size 64x64 --animation all --fps 2 --force --quiet)
set_tests_properties(Api.PrerenderAnimatedBox PROPERTIES ENVIRONMENT "${RELUME_TEST_ENV}" FIXTURES_SETUP api_inputs)
# What LoadSceneDrawsWhatTheCliRenders compares against.
add_test(NAME Api.RenderMapWithCli
         COMMAND relume render ${PROJECT_SOURCE_DIR}/../shared/seed-assets/maps/testMap.yaml
                 --out ${api_out}/cli-map.png --width 320 --height 240 --force)
set_tests_properties(Api.RenderMapWithCli PROPERTIES ENVIRONMENT "${RELUME_TEST_ENV}" FIXTURES_SETUP api_inputs)

# `cmake --install` into a scratch prefix, then examples/ built against that prefix alone (find_package
# and pkg-config), then the examples run: the walker headless and in a window (Xvfb), the embedded
# example drawing into its own image on its own device.
set(install_work ${CMAKE_CURRENT_BINARY_DIR}/install-test)
# An instrumented library needs its sanitizers' runtimes in the program that loads it.
set(relume_sanitize_flags "")
if(RELUME_SANITIZE)
  set(relume_sanitize_flags "-fsanitize=${relume_sanitizers}")
endif()
add_test(NAME Examples.BuildAgainstInstalledPackage
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DEXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples
                 -DWORK_DIR=${install_work} -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DNINJA=${CMAKE_MAKE_PROGRAM}
                 "-DSANITIZE_FLAGS=${relume_sanitize_flags}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(Examples.BuildAgainstInstalledPackage PROPERTIES FIXTURES_SETUP installed_examples TIMEOUT 300)
set(seed ${PROJECT_SOURCE_DIR}/../shared/seed-assets)
set(examples_bin ${install_work}/examples-build)
add_test(NAME Examples.WalkerHeadless
         COMMAND ${examples_bin}/walker/relume-walker ${seed} --headless --frames 40 --width 640 --height 480
                 --out ${install_work}/walker.png)
add_test(NAME Examples.WalkerInAWindow
         COMMAND ${XVFB_RUN} -a -s "-screen 0 1024x768x24" ${examples_bin}/walker/relume-walker ${seed} --frames 20
                 --width 640 --height 480 --autopilot)
add_test(NAME Examples.EmbeddedDrawsIntoTheGamesImage
         COMMAND ${examples_bin}/embedded/relume-embedded ${seed} --out ${install_work}/embedded.png)
foreach(t Examples.WalkerHeadless Examples.WalkerInAWindow Examples.EmbeddedDrawsIntoTheGamesImage)
  set_tests_properties(${t} PROPERTIES ENVIRONMENT "${RELUME_TEST_ENV}" FIXTURES_REQUIRED installed_examples TIMEOUT 120)
endforeach()
set_tests_properties(Examples.WalkerHeadless PROPERTIES PASS_REGULAR_EXPRESSION "walked .* 0 validation messages")
set_tests_properties(Examples.EmbeddedDrawsIntoTheGamesImage PROPERTIES
                     PASS_REGULAR_EXPRESSION "identical to the owned-device image.*0 validation messages")
