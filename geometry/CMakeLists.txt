add_library(dtraj_geometry
  box_tree.cpp
  cell_faces.cpp
  embree_scene.cpp
  facility.cpp
  gas_snapshots.cpp
  layered_field.cpp
  moving_field.cpp
  poly_mesh.cpp
  rebound.cpp
  rigid_fit.cpp
  structured_field.cpp
  surface_from_grid.cpp
  unstructured_field.cpp)
add_library(dtraj::geometry ALIAS dtraj_geometry)
# Embree 3: the facility scene (geometry/embree_scene.cpp)
target_link_libraries(dtraj_geometry PUBLIC dtraj::kernel PRIVATE dtraj_warnings TBB::tbb embree)

# structured_field.hpp (its lane-group lookup is on Highway vectors) is internal.
dtraj_install_headers(geometry
  box_tree.hpp
  cell_faces.hpp
  embree_scene.hpp
  facility.hpp
  gas_nodes.hpp
  gas_snapshots.hpp
  layered_field.hpp
  moving_field.hpp
  poly_mesh.hpp
  rebound.hpp
  rigid_fit.hpp
  structured_grid.hpp
  surface_from_grid.hpp
  triangle_mesh.hpp
  trilinear.hpp
  unstructured_field.hpp)
