file(GLOB DTRAJ_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dtraj_analysis ${DTRAJ_ANALYSIS_SOURCES})
add_library(dtraj::analysis ALIAS dtraj_analysis)
target_link_libraries(dtraj_analysis PUBLIC dtraj::kernel PRIVATE dtraj_warnings)
