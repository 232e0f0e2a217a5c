# Relume's examples: games built only against an installed Relume (find_package(Relume)), the way a
# game's own build uses it. Configure with -DCMAKE_PREFIX_PATH=<where Relume is installed>.
cmake_minimum_required(VERSION 3.25)
project(relume_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Relume 0.1 REQUIRED)
add_subdirectory(walker)
add_subdirectory(embedded)
