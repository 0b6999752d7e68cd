add_executable(dtraj_bench
  bench_aero_table.cpp
  bench_stages.cpp
  bench_field.cpp
  bench_main.cpp
  bench_rebound.cpp
  bench_step.cpp)
set_target_properties(dtraj_bench PROPERTIES OUTPUT_NAME dtraj-bench RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# HDF5: the Loci plume is written with the test suite's fixture writer (the CGNS plume with
# tests/support/cgns_convert.hpp, through the CGNS library dtraj::io carries)
find_package(HDF5 REQUIRED COMPONENTS C)
target_link_libraries(dtraj_bench PRIVATE dtraj::dtraj benchmark::benchmark dtraj_warnings HDF5::HDF5)
target_include_directories(dtraj_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
