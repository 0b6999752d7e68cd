file(GLOB DTRAJ_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(DTRAJ_BENCH_SOURCES)
  add_executable(dtraj_bench ${DTRAJ_BENCH_SOURCES})
  set_target_properties(dtraj_bench PROPERTIES OUTPUT_NAME dtraj-bench RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  # HDF5: the Loci plume is written with the test suite's fixture writer
  find_package(HDF5 REQUIRED COMPONENTS C)
  target_link_libraries(dtraj_bench PRIVATE dtraj::dtraj benchmark::benchmark dtraj_warnings HDF5::HDF5)
  target_include_directories(dtraj_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
endif()
