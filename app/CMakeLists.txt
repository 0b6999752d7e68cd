# The `dtraj` command-line program, built as build/dtraj.
add_executable(dtraj_cli main.cpp cmd_run.cpp run_console.cpp cmd_aero.cpp cmd_field.cpp cmd_report.cpp cmd_merge.cpp)
set_target_properties(dtraj_cli PROPERTIES
  OUTPUT_NAME dtraj
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(dtraj_cli PRIVATE dtraj::dtraj CLI11::CLI11 dtraj_warnings)
target_compile_definitions(dtraj_cli PRIVATE DTRAJ_VERSION="${PROJECT_VERSION}")
# the plotting script `dtraj report` runs (report/dtraj_report.py): the
# installed copy beside the installed program, else the source tree's
include(GNUInstallDirs)
file(RELATIVE_PATH dtraj_script_from_bin "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_DATADIR}/dtraj/dtraj_report.py")
target_compile_definitions(dtraj_cli PRIVATE DTRAJ_REPORT_SCRIPT="${PROJECT_SOURCE_DIR}/report/dtraj_report.py"
  DTRAJ_INSTALLED_REPORT_SCRIPT="${dtraj_script_from_bin}")
# `cmake --install` puts the program in bin/ and its report script in share/dtraj/
install(TARGETS dtraj_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/report/dtraj_report.py DESTINATION ${CMAKE_INSTALL_DATADIR}/dtraj)
