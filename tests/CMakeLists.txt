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

foreach(suite kernel geometry analysis model io aero oracle app)
  file(GLOB suite_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/*_test.cpp)
  if(suite_sources)
    dtraj_add_test(${suite}_tests SOURCES ${suite_sources} LABELS ${suite})
  endif()
endforeach()
if(TARGET app_tests AND TARGET dtraj_cli)
  add_dependencies(app_tests dtraj_cli)
  # the run's memory estimate is tested directly, beside its refusal through the CLI
  target_sources(app_tests PRIVATE ${PROJECT_SOURCE_DIR}/app/run_memory.cpp)
endif()
# io and app tests read HDF5 back and write Loci fixtures through the C API
find_package(HDF5 REQUIRED COMPONENTS C)
foreach(suite io_tests app_tests)
  if(TARGET ${suite})
    target_link_libraries(${suite} PRIVATE HDF5::HDF5)
  endif()
endforeach()
