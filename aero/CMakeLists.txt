# Aero database tools (issue 6): symmetry expansion of CFD data, forces to
# coefficients, modified Newtonian tables from meshes, database checks.
file(GLOB DTRAJ_AERO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dtraj_aero ${DTRAJ_AERO_SOURCES})
add_library(dtraj::aero ALIAS dtraj_aero)
target_link_libraries(dtraj_aero PUBLIC dtraj::kernel dtraj::geometry dtraj::io PRIVATE dtraj_warnings tomlplusplus::tomlplusplus)
