# The installable package: the libraries of DTRAJ_LIBRARIES, the aggregate
# dtraj::dtraj, the public headers (each folder lists its own with
# dtraj_install_headers), dtraj/version.hpp and the CMake package files.
#
#   cmake --install build --prefix PREFIX
#   PREFIX/include/dtraj/{kernel,geometry,...}/*.hpp, PREFIX/include/dtraj/version.hpp
#   PREFIX/lib/libdtraj_*.a
#   PREFIX/lib/cmake/dtraj/dtrajConfig.cmake, dtrajConfigVersion.cmake, dtrajTargets*.cmake
#
# A consumer: find_package(dtraj) and target_link_libraries(app PRIVATE dtraj::dtraj);
# tests/package is one, built against an installed tree by the ctest test package_consumer.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(DTRAJ_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/dtraj")

add_library(dtraj INTERFACE)
target_link_libraries(dtraj INTERFACE ${DTRAJ_LIBRARIES})
add_library(dtraj::dtraj ALIAS dtraj)

foreach(lib IN LISTS DTRAJ_LIBRARIES)
  # dtraj_kernel -> dtraj::kernel, as the in-tree aliases spell it
  string(REGEX REPLACE "^dtraj_" "" export_name "${lib}")
  # PIC: a consumer may link the static libraries into a shared object (a Python module)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${export_name})
  # ... without giving up inlining across its own global functions (-fPIC alone
  # lets a shared library's symbols be interposed, so GCC would not inline them)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${lib} PRIVATE $<BUILD_INTERFACE:-fno-semantic-interposition>)
  endif()
endforeach()

install(TARGETS ${DTRAJ_LIBRARIES} dtraj dtraj_fp dtraj_warnings
  EXPORT dtrajTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT dtrajTargets NAMESPACE dtraj:: DESTINATION ${DTRAJ_INSTALL_CMAKEDIR})
install(FILES "${DTRAJ_GENERATED_INCLUDE_DIR}/dtraj/version.hpp" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dtraj)

configure_package_config_file("${CMAKE_CURRENT_LIST_DIR}/dtrajConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/dtrajConfig.cmake" INSTALL_DESTINATION ${DTRAJ_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the API
write_basic_package_version_file("${PROJECT_BINARY_DIR}/dtrajConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/dtrajConfig.cmake" "${PROJECT_BINARY_DIR}/dtrajConfigVersion.cmake"
  DESTINATION ${DTRAJ_INSTALL_CMAKEDIR})
