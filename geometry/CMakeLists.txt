file(GLOB DTRAJ_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dtraj_geometry ${DTRAJ_GEOMETRY_SOURCES})
add_library(dtraj::geometry ALIAS dtraj_geometry)
target_link_libraries(dtraj_geometry PUBLIC dtraj::kernel PRIVATE dtraj_warnings TBB::tbb)
