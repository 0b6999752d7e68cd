include(doctest)

# One test binary per source folder; every doctest case becomes a ctest test.
# DTRAJ_TEST_DATA_DIR points at tests/data so a clone anywhere finds its fixtures.
function(dtraj_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/test_main.cpp)
  target_link_libraries(${name} PRIVATE dtraj::dtraj doctest::doctest Eigen3::Eigen dtraj_warnings ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    DTRAJ_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    DTRAJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(TARGET dtraj_cli)
    target_compile_definitions(${name} PRIVATE DTRAJ_CLI_PATH="$<TARGET_FILE:dtraj_cli>")
  endif()
  doctest_discover_tests(${name} ADD_LABELS 1 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

# The test files of each suite, listed (no glob): a new tests/<suite>/*_test.cpp
# must be added to its list here. A new suite is a list and its name in the loop.
set(DTRAJ_TESTS_KERNEL
  kernel/aero_loads_test.cpp
  kernel/aero_sphere_test.cpp
  kernel/aero_table_test.cpp
  kernel/atmosphere_test.cpp
  kernel/batch_engine_test.cpp
  kernel/dispatch_test.cpp
  kernel/earth_test.cpp
  kernel/environment_test.cpp
  kernel/euler_test.cpp
  kernel/lane_math_test.cpp
  kernel/motion_test.cpp
  kernel/random_test.cpp
  kernel/sampling_test.cpp
  kernel/stepper_test.cpp
  kernel/track_test.cpp
)
set(DTRAJ_TESTS_GEOMETRY
  geometry/box_tree_test.cpp
  geometry/cell_faces_test.cpp
  geometry/embree_scene_test.cpp
  geometry/facility_test.cpp
  geometry/moving_field_test.cpp
  geometry/moving_surface_test.cpp
  geometry/field_ensemble_test.cpp
  geometry/rebound_test.cpp
  geometry/structured_field_test.cpp
  geometry/surface_from_grid_test.cpp
  geometry/trilinear_test.cpp
  geometry/unstructured_field_test.cpp
)
set(DTRAJ_TESTS_ANALYSIS
  analysis/paired_test.cpp
  analysis/statistics_test.cpp
  analysis/sequential_test.cpp
  analysis/importance_test.cpp
  analysis/drivers_test.cpp
)
set(DTRAJ_TESTS_MODEL
  model/build_model_test.cpp
  model/embedding_snippet_test.cpp
  model/release_time_test.cpp
)
set(DTRAJ_TESTS_IO
  io/aero_db_io_test.cpp
  io/atomic_file_test.cpp
  io/cgns_field_test.cpp
  io/case_motions_test.cpp
  io/case_reader_test.cpp
  io/cgns_reader_test.cpp
  io/cgns_unstructured_test.cpp
  io/cgns_edges_test.cpp
  io/csv_table_test.cpp
  io/dispersions_test.cpp
  io/ensemble_writers_test.cpp
  io/event_writers_test.cpp
  io/field_loader_test.cpp
  io/fuzz_regressions_test.cpp
  io/loci_reader_test.cpp
  io/mesh_reader_test.cpp
  io/plot3d_reader_test.cpp
  io/statistics_writers_test.cpp
  io/vtk_writers_test.cpp
)
set(DTRAJ_TESTS_AERO
  aero/check_test.cpp
  aero/estimate_test.cpp
  aero/forces_to_coefficients_test.cpp
  aero/newtonian_test.cpp
  aero/symmetry_test.cpp
)
set(DTRAJ_TESTS_ORACLE
  oracle/convergence_test.cpp
  oracle/damping_oracle_test.cpp
  oracle/earth_oracle_test.cpp
  oracle/invariance_test.cpp
  oracle/rotation_test.cpp
  oracle/translation_test.cpp
)
set(DTRAJ_TESTS_RUN
  run/in_memory_run_test.cpp
  run/run_folder_test.cpp
  run/precision_test.cpp
  run/provenance_test.cpp
  run/importance_test.cpp
  run/run_scenario_test.cpp
  run/shadow_test.cpp
  run/shards_test.cpp
)
set(DTRAJ_TESTS_APP
  app/aero_estimate_cli_test.cpp
  app/aero_tools_cli_test.cpp
  app/cgns_cli_test.cpp
  app/checkcases_test.cpp
  app/cli_test.cpp
  app/distributed_cli_test.cpp
  app/docs_references_test.cpp
  app/ensemble_cli_test.cpp
  app/field_cli_test.cpp
  app/limits_cli_test.cpp
  app/drivers_cli_test.cpp
  app/output_lock_cli_test.cpp
  app/liftoff_demo_test.cpp
  app/pad_demo_test.cpp
  app/report_cli_test.cpp
  app/surfaces_cli_test.cpp
  app/units_cli_test.cpp
)
# Tests that instantiate the lane types themselves (support/native_lanes.hpp)
# do so for the build machine's own SIMD target.
set(DTRAJ_TESTS_NATIVE_LANES
  kernel/aero_table_test.cpp
  kernel/batch_engine_test.cpp
  kernel/earth_test.cpp
  geometry/rebound_test.cpp
  geometry/trilinear_test.cpp
)
list(TRANSFORM DTRAJ_TESTS_NATIVE_LANES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
get_target_property(DTRAJ_NATIVE_LANES_OPTIONS dtraj_native_lanes INTERFACE_COMPILE_OPTIONS)
get_target_property(DTRAJ_NATIVE_LANES_DEFS dtraj_native_lanes INTERFACE_COMPILE_DEFINITIONS)
if(DTRAJ_NATIVE_LANES_OPTIONS)
  set_source_files_properties(${DTRAJ_TESTS_NATIVE_LANES} PROPERTIES
    COMPILE_OPTIONS "${DTRAJ_NATIVE_LANES_OPTIONS}" COMPILE_DEFINITIONS "${DTRAJ_NATIVE_LANES_DEFS}")
endif()
foreach(suite kernel geometry analysis model io aero oracle run app)
  string(TOUPPER ${suite} SUITE)
  list(TRANSFORM DTRAJ_TESTS_${SUITE} PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  dtraj_add_test(${suite}_tests SOURCES ${DTRAJ_TESTS_${SUITE}} LABELS ${suite})
endforeach()
if(TARGET app_tests AND TARGET dtraj_cli)
  add_dependencies(app_tests dtraj_cli)
endif()
target_link_libraries(kernel_tests PRIVATE dtraj_version)  # dispatch_test: a one-machine build (kArch)

# Run-time SIMD dispatch (kernel/dispatch.hpp): no lane template of a target
# out of line outside that target's code, in the libraries' batch paths and
# the benchmarks'; and the check itself fails on an object that has one.
set(DTRAJ_DISPATCH_OBJECTS "$<TARGET_OBJECTS:dtraj_kernel>" "$<TARGET_OBJECTS:dtraj_geometry>")
if(TARGET dtraj_bench)
  list(APPEND DTRAJ_DISPATCH_OBJECTS "$<TARGET_OBJECTS:dtraj_bench>")
endif()
add_test(NAME dispatch_symbols COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
  "-DOBJECTS=$<JOIN:${DTRAJ_DISPATCH_OBJECTS},|>" -P ${CMAKE_CURRENT_SOURCE_DIR}/dispatch/check_symbols.cmake)
add_library(dtraj_dispatch_probe OBJECT dispatch/escape_probe.cpp)
target_link_libraries(dtraj_dispatch_probe PRIVATE hwy::hwy dtraj_fp)
target_include_directories(dtraj_dispatch_probe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME dispatch_symbols_probe COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
  "-DOBJECTS=$<JOIN:$<TARGET_OBJECTS:dtraj_dispatch_probe>,|>" -P ${CMAKE_CURRENT_SOURCE_DIR}/dispatch/check_symbols.cmake)
set_tests_properties(dispatch_symbols_probe PROPERTIES WILL_FAIL TRUE)
set_tests_properties(dispatch_symbols dispatch_symbols_probe PROPERTIES LABELS kernel)

# io, app and run tests read HDF5 back (and write Loci fixtures) through the C API
find_package(HDF5 REQUIRED COMPONENTS C)
foreach(suite io_tests app_tests run_tests)
  if(TARGET ${suite})
    target_link_libraries(${suite} PRIVATE HDF5::HDF5)
  endif()
endforeach()

# The installed package, used by a consumer project (tests/package): not in
# sanitizer builds, whose libraries would need the consumer to link the
# sanitizer runtimes too.
if(TARGET dtraj_cli AND NOT DTRAJ_SANITIZE AND NOT CMAKE_CONFIGURATION_TYPES)
  add_test(NAME package_consumer COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DCLI=$<TARGET_FILE:dtraj_cli>
    -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DC_COMPILER=${CMAKE_C_COMPILER}
    -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer.cmake)
  set_tests_properties(package_consumer PROPERTIES LABELS package TIMEOUT 300)
endif()

# dtraj-mpi with 2 and 3 ranks against the single-process run, a killed job
# resumed, a rank's error (tests/mpi/mpi_test.sh; needs DTRAJ_MPI)
if(TARGET dtraj_mpi AND TARGET dtraj_cli)
  add_test(NAME mpi_equal COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_test.sh
    $<TARGET_FILE:dtraj_cli> $<TARGET_FILE:dtraj_mpi> ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/mpi-run)
  set_tests_properties(mpi_equal PROPERTIES LABELS mpi TIMEOUT 300 RUN_SERIAL TRUE)
endif()
