file(GLOB DTRAJ_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# HDF5's C library reads Loci grids and solutions and writes the ensemble summary.
find_package(HDF5 REQUIRED COMPONENTS C)
add_library(dtraj_io ${DTRAJ_IO_SOURCES})
add_library(dtraj::io ALIAS dtraj_io)
target_link_libraries(dtraj_io PUBLIC dtraj::kernel dtraj::geometry dtraj::analysis dtraj::model PRIVATE nlohmann_json::nlohmann_json dtraj_warnings tomlplusplus::tomlplusplus HDF5::HDF5)
# the version recorded in output files
target_compile_definitions(dtraj_io PRIVATE DTRAJ_VERSION="${PROJECT_VERSION}")
