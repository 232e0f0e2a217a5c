# A game with its own Vulkan instance, device, queue and image, into which Relume records the frame.
add_executable(relume-embedded embedded.cpp)
target_link_libraries(relume-embedded PRIVATE Relume::runtime Vulkan::Vulkan)
