# dtraj-mpi: an ensemble flown by the ranks of an MPI job (README,
# "Distributed runs"), built when MPI is found (Debian's OpenMPI:
# libopenmpi-dev, openmpi-bin) unless DTRAJ_MPI=OFF. Sanitized and fuzz
# builds leave it out: OpenMPI's own allocations read as leaks there.
find_package(MPI COMPONENTS CXX QUIET)
set(dtraj_mpi_default OFF)
if(MPI_CXX_FOUND AND DTRAJ_BUILD_APP AND NOT DTRAJ_SANITIZE AND NOT DTRAJ_FUZZ)
  set(dtraj_mpi_default ON)
endif()
option(DTRAJ_MPI "Build dtraj-mpi (needs MPI)" ${dtraj_mpi_default})
if(NOT DTRAJ_MPI)
  return()
endif()
if(NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "DTRAJ_MPI: MPI not found (Debian: libopenmpi-dev openmpi-bin)")
endif()

# run_console.cpp: the CLI's progress line, Ctrl-C flag and report printing
add_executable(dtraj_mpi main.cpp mpi_ensemble.cpp ${PROJECT_SOURCE_DIR}/app/run_console.cpp)
set_target_properties(dtraj_mpi PROPERTIES OUTPUT_NAME dtraj-mpi RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(dtraj_mpi PRIVATE dtraj::dtraj MPI::MPI_CXX CLI11::CLI11 dtraj_warnings)
install(TARGETS dtraj_mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
