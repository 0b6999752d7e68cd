# The `dtraj` command-line program, built as build/dtraj.
add_executable(dtraj_cli main.cpp cmd_run.cpp run_console.cpp cmd_aero.cpp cmd_field.cpp cmd_report.cpp)
set_target_properties(dtraj_cli PROPERTIES
  OUTPUT_NAME dtraj
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(dtraj_cli PRIVATE dtraj::dtraj CLI11::CLI11 dtraj_warnings)
target_compile_definitions(dtraj_cli PRIVATE DTRAJ_VERSION="${PROJECT_VERSION}")
# the plotting script `dtraj report` runs (report/dtraj_report.py)
target_compile_definitions(dtraj_cli PRIVATE DTRAJ_REPORT_SCRIPT="${PROJECT_SOURCE_DIR}/report/dtraj_report.py")
