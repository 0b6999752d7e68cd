# A consumer of the installed dtraj package, configured and built by the ctest
# test package_consumer (run_consumer.cmake) with plain compiler flags:
# examples/embed's program, every installed header in one translation unit,
# and a comparison of embed's outcomes with the CLI's on the same case.
cmake_minimum_required(VERSION 3.22)
project(dtraj_package_consumer LANGUAGES C CXX)

# the example, exactly as a user builds it (its own find_package(dtraj))
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../../examples/embed embed)

# the installed headers compile with only the package's usage requirements
# (imported targets are local to the directory that finds them)
find_package(dtraj 0.1 REQUIRED)
if(DTRAJ_ALL_HEADERS)
  add_library(all_headers OBJECT ${DTRAJ_ALL_HEADERS})
  target_link_libraries(all_headers PRIVATE dtraj::dtraj)
endif()

# plain C++, no dtraj: compares CSV text (both sides write shortest round-trip numbers)
add_executable(compare_with_cli compare_with_cli.cpp)
target_compile_features(compare_with_cli PRIVATE cxx_std_17)
