# A character walks the paper's map with the keyboard, carrying a light; Relume owns the device and window.
add_executable(relume-walker walker.cpp)
target_link_libraries(relume-walker PRIVATE Relume::runtime)
