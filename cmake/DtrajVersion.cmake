# Generates dtraj/version.hpp (cmake/version.hpp.in) in the build tree: the
# project(VERSION) numbers, and `git describe --tags --always --dirty` of the
# source as it was when CMake configured it. A source without git (a tarball,
# a copy) or a failing git gives an empty DTRAJ_GIT_DESCRIBE: never an error.
set(DTRAJ_GIT_DESCRIBE "")
find_package(Git QUIET)
if(Git_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --tags --always --dirty
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
    RESULT_VARIABLE dtraj_git_rc OUTPUT_VARIABLE dtraj_git_out
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(dtraj_git_rc EQUAL 0)
    # only characters that are safe inside a C string literal
    string(REGEX REPLACE "[^A-Za-z0-9._+-]" "_" DTRAJ_GIT_DESCRIBE "${dtraj_git_out}")
  endif()
endif()
set(DTRAJ_GENERATED_INCLUDE_DIR "${PROJECT_BINARY_DIR}/generated")
# configure_file rewrites the header only when its text changes
configure_file("${CMAKE_CURRENT_LIST_DIR}/version.hpp.in" "${DTRAJ_GENERATED_INCLUDE_DIR}/dtraj/version.hpp" @ONLY)
# In the source tree, code that includes "dtraj/version.hpp" links dtraj_version
# (installed, the header is on dtraj::kernel's include path).
add_library(dtraj_version INTERFACE)
target_include_directories(dtraj_version INTERFACE $<BUILD_INTERFACE:${DTRAJ_GENERATED_INCLUDE_DIR}>)
