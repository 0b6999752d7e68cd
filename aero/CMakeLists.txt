# Aero database tools (issue 6): symmetry expansion of CFD data, forces to
# coefficients, modified Newtonian tables from meshes, database checks.
add_library(dtraj_aero
  check.cpp
  estimate.cpp
  expand_config.cpp
  forces_to_coefficients.cpp
  newtonian.cpp
  symmetry.cpp)
add_library(dtraj::aero ALIAS dtraj_aero)
target_link_libraries(dtraj_aero PUBLIC dtraj::kernel dtraj::geometry dtraj::io PRIVATE dtraj_warnings tomlplusplus::tomlplusplus)

dtraj_install_headers(aero
  angles.hpp
  check.hpp
  coefficient_rows.hpp
  estimate.hpp
  expand_config.hpp
  forces_to_coefficients.hpp
  newtonian.hpp
  symmetry.hpp)
