cmake_minimum_required(VERSION 3.22)
project(dtraj VERSION 0.1.0 LANGUAGES C CXX)  # C: HDF5 detection compiles a C probe

# Release by default: the engine is only interesting when it is fast.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DTRAJ_BUILD_TESTS "Build the doctest suites" ${PROJECT_IS_TOP_LEVEL})
option(DTRAJ_BUILD_APP "Build the dtraj command-line program" ${PROJECT_IS_TOP_LEVEL})
option(DTRAJ_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (CI)" OFF)
option(DTRAJ_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(DTRAJ_BUILD_BENCH "Build the benchmark harness dtraj-bench" ${PROJECT_IS_TOP_LEVEL})
option(DTRAJ_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; everything under ASan + UBSan)" OFF)
# The package is built for the portable x86-64 baseline, and its SIMD batch
# paths once more for each target of DTRAJ_SIMD_TARGETS, chosen at run time
# (kernel/dispatch.hpp). DTRAJ_ARCH (a -march value such as "native")
# instead builds everything for one instruction set, the batch paths for
# that one target only (Highway's static dispatch): a binary for one machine.
set(DTRAJ_ARCH "" CACHE STRING "Build for one instruction set only (-march value; empty: portable, dispatched at run time)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(hwy REQUIRED)
find_package(TBB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of a run's inputs (run/provenance.cpp)
if(DTRAJ_BUILD_APP)
  find_package(CLI11 REQUIRED)
endif()
if(DTRAJ_BUILD_TESTS)
  find_package(doctest REQUIRED)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)  # test-only, not a dependency of the package
endif()

# --- flag targets ---------------------------------------------------------
# They apply to dtraj's own sources (libraries, CLI, tests, benchmarks) only:
# every option is a $<BUILD_INTERFACE:...>, so the installed package exports
# them as empty targets (dtraj::internal_warnings, dtraj::internal_fp) and no
# -march, -ffp-contract or Highway setting reaches a consumer's compile line
# (tests/package checks the consumer's compile commands). A library may link
# them PUBLIC or PRIVATE alike.
add_library(dtraj_warnings INTERFACE)
target_compile_options(dtraj_warnings INTERFACE $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion>)
if(DTRAJ_WARNINGS_AS_ERRORS)
  target_compile_options(dtraj_warnings INTERFACE $<BUILD_INTERFACE:-Werror>)
endif()

# Floating-point policy: no silent contraction of a*b+c into FMA, so that the
# scalar oracle and every lane instantiation round identically; kernels write
# MulAdd where a fused operation is intended.
add_library(dtraj_fp INTERFACE)
target_compile_options(dtraj_fp INTERFACE $<BUILD_INTERFACE:-ffp-contract=off -fno-fast-math>)
# GCC 12's SLP vectorizer turns a*b-c / a*b+c pairs into vfmaddsub even with
# -ffp-contract=off, so the scalar path would round differently from the
# lanes; scalar code is not worth that.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(dtraj_fp INTERFACE $<BUILD_INTERFACE:-fno-tree-slp-vectorize>)
endif()
if(DTRAJ_ARCH)
  # one instruction set: only the target the compiler flags select (static
  # dispatch; Highway 1.0's dynamic-target list does not know every
  # -march=native of GCC 12)
  target_compile_options(dtraj_fp INTERFACE $<BUILD_INTERFACE:-march=${DTRAJ_ARCH}>)
  target_compile_definitions(dtraj_fp INTERFACE $<BUILD_INTERFACE:HWY_COMPILE_ONLY_STATIC=1>)
else()
  # the targets the batch paths are compiled for, besides the baseline
  # (Highway's SCALAR, one lane): AVX2 (Haswell and later, Zen) and AVX-512
  # (AVX3: Skylake-SP and later, Zen 4). SSSE3 and SSE4 are left out: two
  # lanes gain little over the baseline and cost a compilation each.
  target_compile_definitions(dtraj_fp INTERFACE $<BUILD_INTERFACE:HWY_DISABLED_TARGETS=HWY_SSSE3|HWY_SSE4>)
endif()
# Tests and benchmarks that instantiate the lane types themselves (not
# through the dispatched library) do so for the build machine's own target.
add_library(dtraj_native_lanes INTERFACE)
if(NOT DTRAJ_ARCH)
  target_compile_options(dtraj_native_lanes INTERFACE -march=native)
  target_compile_definitions(dtraj_native_lanes INTERFACE HWY_COMPILE_ONLY_STATIC=1)
endif()
set_target_properties(dtraj_warnings PROPERTIES EXPORT_NAME internal_warnings)
set_target_properties(dtraj_fp PROPERTIES EXPORT_NAME internal_fp)

# dtraj/version.hpp: the project version, and `git describe` when the source
# is a git checkout at configure time (empty otherwise).
include(cmake/DtrajVersion.cmake)
include(cmake/DtrajHeaders.cmake)

if(DTRAJ_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
# The fuzz build (scripts/fuzz.sh): every library with libFuzzer's coverage
# hooks and ASan + UBSan; the fuzz/ executables add libFuzzer's main.
if(DTRAJ_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DTRAJ_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

# --- the engine -------------------------------------------------------------
add_subdirectory(kernel)
add_subdirectory(geometry)
add_subdirectory(analysis)
add_subdirectory(model)
add_subdirectory(io)
add_subdirectory(aero)
add_subdirectory(run)

# The libraries of the package: adding one is its add_subdirectory above and
# its name here (cmake/DtrajInstall.cmake installs, exports and aggregates them).
set(DTRAJ_LIBRARIES dtraj_kernel dtraj_geometry dtraj_analysis dtraj_model dtraj_io dtraj_aero dtraj_run)
include(cmake/DtrajInstall.cmake)

if(DTRAJ_BUILD_APP)
  add_subdirectory(app)
  add_subdirectory(mpi)  # dtraj-mpi (DTRAJ_MPI, on when MPI is found)
endif()
if(DTRAJ_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(DTRAJ_FUZZ)
  add_subdirectory(fuzz)
endif()
if(DTRAJ_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(python)  # the Python package (DTRAJ_BUILD_PYTHON)
