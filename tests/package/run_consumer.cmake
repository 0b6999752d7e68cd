# The ctest test package_consumer (cmake -P): install the build into
# BUILD_DIR/package-prefix, check the installed headers, configure
# tests/package against the prefix with plain flags, check that none of
# dtraj's own flags reached its compile commands, build it, and compare
# examples/embed's ensemble with the installed CLI's run of examples/embed/case.toml.
#   -DBUILD_DIR= -DSOURCE_DIR= -DCLI= -DGENERATOR= -DCXX_COMPILER= -DC_COMPILER= [-DLAUNCHER=]
cmake_minimum_required(VERSION 3.22)

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix "${BUILD_DIR}/package-prefix")
set(consumer "${BUILD_DIR}/package-consumer")
set(work "${BUILD_DIR}/package-run")

# 1. a fresh install (no stale file of an earlier one)
file(REMOVE_RECURSE "${prefix}" "${work}")
file(MAKE_DIRECTORY "${work}")
run("cmake --install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")

# 2. public headers: every quoted include is an installed header, and none
#    includes a dependency's header (the package must compile without them)
set(include_root "${prefix}/include/dtraj")
# the installed tree, listed to check it (not a source list)
file(GLOB_RECURSE headers RELATIVE "${include_root}" "${include_root}/*.hpp")
set(all_headers_tu "${work}/all_headers.cpp")
file(WRITE "${all_headers_tu}" "// every installed dtraj header (tests/package/run_consumer.cmake)\n")
foreach(h IN LISTS headers)
  file(APPEND "${all_headers_tu}" "#include \"dtraj/${h}\"\n")
  file(STRINGS "${include_root}/${h}" includes REGEX "^#include ")
  foreach(line IN LISTS includes)
    if(line MATCHES "^#include \"([^\"]+)\"")
      if(NOT EXISTS "${include_root}/${CMAKE_MATCH_1}")
        message(FATAL_ERROR "installed ${h} includes \"${CMAKE_MATCH_1}\", which is not installed")
      endif()
    elseif(line MATCHES "^#include <(hwy|hdf5|H5|embree|toml|nlohmann|tbb|oneapi|Eigen)")
      message(FATAL_ERROR "installed ${h} needs a dependency's header: ${line}")
    endif()
  endforeach()
endforeach()
list(LENGTH headers n_headers)

# 3. configure the consumer with plain flags (no build type: no -O, no -march)
set(launcher "")
if(LAUNCHER)
  set(launcher "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}")
endif()
run("configuring tests/package" "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/tests/package" -B "${consumer}" -G "${GENERATOR}"
  "-DCMAKE_PREFIX_PATH=${prefix}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_C_COMPILER=${C_COMPILER}"
  -DCMAKE_BUILD_TYPE= -DCMAKE_CXX_FLAGS= -DCMAKE_EXPORT_COMPILE_COMMANDS=ON ${launcher}
  "-DDTRAJ_ALL_HEADERS=${all_headers_tu}")

# 4. none of dtraj's private flags reaches a consumer
file(READ "${consumer}/compile_commands.json" commands)
foreach(flag -march -ffp-contract -fno-tree-slp-vectorize -fno-fast-math HWY_COMPILE_ONLY_STATIC -Werror -Wconversion)
  string(FIND "${commands}" "${flag}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "dtraj's flag ${flag} reached the consumer's compile commands:\n${commands}")
  endif()
endforeach()

# 5. build, run the CLI and embed on the same scenario, compare
run("building tests/package" "${CMAKE_COMMAND}" --build "${consumer}")
# the installed CLI (bin/dtraj), and its installed report script
set(installed_cli "${prefix}/bin/dtraj")
if(NOT EXISTS "${installed_cli}" OR NOT EXISTS "${prefix}/share/dtraj/dtraj_report.py")
  message(FATAL_ERROR "cmake --install did not install bin/dtraj and share/dtraj/dtraj_report.py")
endif()
run("dtraj run" "${installed_cli}" run "${SOURCE_DIR}/examples/embed/case.toml" --out "${work}/cli")
run("embed" "${consumer}/embed/embed" --csv "${work}/embed.csv")
message(STATUS "${run_output}")
run("compare_with_cli" "${consumer}/compare_with_cli" "${work}/embed.csv" "${work}/cli")
message(STATUS "${n_headers} installed headers checked; ${run_output}")
