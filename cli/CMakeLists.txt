add_executable(relume main.cpp common.cpp frame_writer.cpp output_guard.cpp progress.cpp info.cpp demo.cpp prerender.cpp render.cpp view.cpp)
target_link_libraries(relume PRIVATE relume_engine relume_prerender relume_runtime CLI11::CLI11 glfw nlohmann_json::nlohmann_json relume_warnings)
target_compile_definitions(relume PRIVATE RELUME_VERSION="${PROJECT_VERSION}")
