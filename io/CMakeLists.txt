# HDF5's C library reads Loci grids and solutions and writes the ensemble summary.
find_package(HDF5 REQUIRED COMPONENTS C)
# The CGNS mid-level library (Debian's libcgns-dev ships no CMake package)
# reads CGNS flow fields; linked by its full path, which the exported
# static library's link interface carries.
find_path(DTRAJ_CGNS_INCLUDE_DIR cgnslib.h REQUIRED)
find_library(DTRAJ_CGNS_LIBRARY cgns REQUIRED)
add_library(dtraj_io
  aero_db_io.cpp
  atomic_file.cpp
  case_bodies.cpp
  case_ensemble.cpp
  case_field.cpp
  case_motions.cpp
  case_physics.cpp
  case_reader.cpp
  cgns_file.cpp
  cgns_gas.cpp
  cgns_reader.cpp
  cgns_transfer.cpp
  cgns_unstructured.cpp
  column_table.cpp
  csv_table.cpp
  ensemble_writers.cpp
  event_writers.cpp
  facility_loader.cpp
  field_loader.cpp
  hdf5_util.cpp
  input_file.cpp
  loci_output.cpp
  loci_vog.cpp
  mesh_reader.cpp
  output_writers.cpp
  plot3d_ascii.cpp
  plot3d_detect.cpp
  plot3d_reader.cpp
  statistics_writers.cpp
  vtk_writers.cpp)
add_library(dtraj::io ALIAS dtraj_io)
# nlohmann_json is header-only and used by one source file: not part of the package's interface
target_link_libraries(dtraj_io PUBLIC dtraj::kernel dtraj::geometry dtraj::analysis dtraj::model
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> dtraj_warnings tomlplusplus::tomlplusplus HDF5::HDF5 ${DTRAJ_CGNS_LIBRARY})
target_include_directories(dtraj_io PRIVATE ${DTRAJ_CGNS_INCLUDE_DIR})
# the version recorded in output files
target_compile_definitions(dtraj_io PRIVATE DTRAJ_VERSION="${PROJECT_VERSION}")
# The sanitizer test build reads CGNS files in the caller's process
# (io/cgns_file.hpp ReadInChild): GCC 12's ASan allocator does not survive
# fork() from a process with other threads (a TBB worker inside it at the
# fork leaves its lock held in the child, which then hangs), and in-process
# ASan sees the reader's own code. The fuzz build keeps the child.
if(DTRAJ_SANITIZE)
  target_compile_definitions(dtraj_io PRIVATE DTRAJ_CGNS_IN_PROCESS=1)
endif()

# hdf5_util.hpp (HDF5's C API), cgns_file.hpp (CGNS's) and the case reader's case_parser.hpp and
# case_schema.hpp (toml++) are internal.
dtraj_install_headers(io
  aero_db_io.hpp
  atomic_file.hpp
  case_reader.hpp
  cgns_reader.hpp
  column_table.hpp
  csv_table.hpp
  dispersions.hpp
  ensemble_writers.hpp
  event_writers.hpp
  facility_loader.hpp
  field_loader.hpp
  input_error.hpp
  input_file.hpp
  loci_reader.hpp
  mesh_reader.hpp
  output_writers.hpp
  plot3d_detect.hpp
  plot3d_reader.hpp
  statistics_writers.hpp
  units.hpp
  vtk_writers.hpp)
