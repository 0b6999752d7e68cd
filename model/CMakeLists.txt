# The model layer: a Scenario filled in code (or by io/case_reader), validated
# and resolved by BuildModel into the built model; no file I/O.
add_library(dtraj_model
  aero_check.cpp
  body.cpp
  build_model.cpp
  inertia.cpp
  sample_source.cpp)
add_library(dtraj::model ALIAS dtraj_model)
target_link_libraries(dtraj_model PUBLIC dtraj::kernel dtraj::geometry dtraj::analysis PRIVATE dtraj_warnings)

dtraj_install_headers(model
  aero_check.hpp
  body.hpp
  checks.hpp
  dispersion_spec.hpp
  inertia.hpp
  model.hpp
  sample_source.hpp
  scenario.hpp
  surface_spec.hpp)
