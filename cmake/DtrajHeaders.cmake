# dtraj_install_headers(FOLDER HEADER...): installs a folder's public headers
# as PREFIX/include/dtraj/FOLDER/HEADER. Consumers include them as
# "dtraj/FOLDER/HEADER"; the headers include one another as "FOLDER/HEADER"
# (as dtraj's own sources do), which the package resolves by putting both
# PREFIX/include and PREFIX/include/dtraj on the include path (dtraj::kernel's
# INSTALL_INTERFACE). Headers that need Highway, HDF5 or Embree are internal
# and not listed: a public header includes public headers and the standard
# library only (tests/package/check_installed.cmake checks it).
include(GNUInstallDirs)
function(dtraj_install_headers folder)
  install(FILES ${ARGN} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dtraj/${folder})
endfunction()
