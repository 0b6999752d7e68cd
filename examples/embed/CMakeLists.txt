# examples/embed: a program that builds a dtraj ensemble in code and runs it,
# against an installed dtraj (cmake --install BUILD --prefix PREFIX):
#   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-embed && build-embed/embed
cmake_minimum_required(VERSION 3.22)
project(dtraj_embed LANGUAGES C CXX)  # C: dtraj's HDF5 dependency is found through a C probe

find_package(dtraj 0.1 REQUIRED)

add_executable(embed embed.cpp)
target_link_libraries(embed PRIVATE dtraj::dtraj)  # C++20, the include path and the libraries
