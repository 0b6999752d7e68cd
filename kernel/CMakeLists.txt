add_library(dtraj_kernel
  aero_sphere.cpp
  aero_table.cpp
  build_info.cpp
  batch_engine.cpp
  earth.cpp
  ensemble.cpp
  frames.cpp
  motion.cpp
  random.cpp
  sampling.cpp
  trajectory.cpp)
add_library(dtraj::kernel ALIAS dtraj_kernel)
# In the source tree "kernel/x.hpp" from the project root; installed, both
# "dtraj/kernel/x.hpp" and "kernel/x.hpp" (cmake/DtrajHeaders.cmake).
target_include_directories(dtraj_kernel PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/dtraj>)
# Highway and the fp policy reach dtraj's own sources (and the internal header
# kernel/simd_lanes-inl.hpp in its tests and benchmarks), never an installed consumer.
target_link_libraries(dtraj_kernel
  PUBLIC dtraj_fp $<BUILD_INTERFACE:hwy::hwy>
  PRIVATE hwy::hwy TBB::tbb dtraj_warnings)
target_compile_features(dtraj_kernel PUBLIC cxx_std_20)

# simd_lanes-inl.hpp (Highway) and dispatch.hpp are internal.
dtraj_install_headers(kernel
  aero_database.hpp
  aero_loads.hpp
  aero_sphere.hpp
  build_info.hpp
  aero_table.hpp
  atmosphere_us76.hpp
  atmosphere_us76_table.hpp
  body_state.hpp
  body_system.hpp
  config.hpp
  earth.hpp
  ensemble.hpp
  environment.hpp
  euler.hpp
  flow_field.hpp
  integrators.hpp
  interp.hpp
  lane_math.hpp
  lane_status.hpp
  lanes.hpp
  motion.hpp
  quat.hpp
  random.hpp
  rigid_body.hpp
  sampling.hpp
  stepper.hpp
  surface_scene.hpp
  track.hpp
  trajectory.hpp
  vec3.hpp
  wind_power_law.hpp)
