# The Python package: the extension module _dtraj (thin pybind11 bindings,
# src/) and the pure-Python package dtraj/ that wraps it, assembled in
# build/python/dtraj/ so that PYTHONPATH=build/python imports it. Debian's
# interpreter and packages: /usr/bin/python3 with python3-pybind11,
# python3-numpy (and python3-pandas, python3-pytest for the tables and tests).
if(NOT DEFINED Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
set(dtraj_python_default OFF)
# a sanitized (or fuzz-instrumented) extension only loads into an interpreter started with the sanitizer runtime
if(pybind11_FOUND AND NOT DTRAJ_SANITIZE AND NOT DTRAJ_FUZZ)
  set(dtraj_python_default ON)
endif()
option(DTRAJ_BUILD_PYTHON "Build the Python package (needs pybind11)" ${dtraj_python_default})
if(NOT DTRAJ_BUILD_PYTHON)
  return()
endif()
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "DTRAJ_BUILD_PYTHON: pybind11 not found (Debian: pybind11-dev python3-pybind11)")
endif()

# a shared module links the engine's static libraries: they must be position independent
foreach(lib dtraj_kernel dtraj_geometry dtraj_analysis dtraj_io dtraj_aero dtraj_run)
  set_property(TARGET ${lib} PROPERTY POSITION_INDEPENDENT_CODE ON)
endforeach()

set(DTRAJ_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/dtraj)
# NO_EXTRAS: no link-time optimisation (the engine is in the static libraries) nor stripping
pybind11_add_module(_dtraj NO_EXTRAS src/module.cpp)
target_link_libraries(_dtraj PRIVATE dtraj::run dtraj::io dtraj_warnings)
target_include_directories(_dtraj PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_target_properties(_dtraj PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${DTRAJ_PYTHON_DIR})

# the pure-Python files beside the module, copied at build time
set(dtraj_python_sources __init__.py distributed.py scenario.py)
set(dtraj_python_copies)
foreach(f ${dtraj_python_sources})
  add_custom_command(OUTPUT ${DTRAJ_PYTHON_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/dtraj/${f} ${DTRAJ_PYTHON_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtraj/${f})
  list(APPEND dtraj_python_copies ${DTRAJ_PYTHON_DIR}/${f})
endforeach()
add_custom_target(dtraj_python ALL DEPENDS ${dtraj_python_copies} _dtraj)

if(DTRAJ_BUILD_TESTS AND TARGET dtraj_cli)
  # the pytest suite compares with the CLI's files for the same cases
  add_test(NAME python_tests
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_tests PROPERTIES LABELS python TIMEOUT 120
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;DTRAJ_CLI=$<TARGET_FILE:dtraj_cli>")
endif()
