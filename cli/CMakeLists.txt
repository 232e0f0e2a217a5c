add_executable(relume main.cpp info.cpp demo.cpp prerender.cpp render.cpp view.cpp)
target_link_libraries(relume PRIVATE relume_engine relume_prerender relume_runtime CLI11::CLI11 glfw relume_warnings)
target_compile_definitions(relume PRIVATE RELUME_VERSION="${PROJECT_VERSION}")
