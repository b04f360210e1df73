# A program of your own on the formation library: build it against an
# installed formation (cmake -DCMAKE_PREFIX_PATH=PREFIX) or, with
# add_subdirectory(path/to/formation), against its source tree.
cmake_minimum_required(VERSION 3.25)
project(keep_right LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(formation REQUIRED)

add_executable(keep_right keep_right.cpp)
target_link_libraries(keep_right PRIVATE formation::formation)
