# libFuzzer targets, one per reader (README.md, "Fuzzing"; run them with
# scripts/fuzz.sh). The libraries are already built with the coverage hooks
# and ASan + UBSan (DTRAJ_FUZZ in the top-level CMakeLists.txt); each target
# adds libFuzzer's main. make_seeds writes the generated seed corpora.
find_package(HDF5 REQUIRED COMPONENTS C)
set(DTRAJ_FUZZ_TARGETS fuzz_aero fuzz_case fuzz_cgns fuzz_loci_output fuzz_motions_csv fuzz_obj fuzz_plot3d_function
  fuzz_plot3d_grid fuzz_part fuzz_plot3d_meta fuzz_plot3d_q fuzz_releases_csv fuzz_stl fuzz_vog fuzz_wind_csv)
foreach(name ${DTRAJ_FUZZ_TARGETS})
  set(src ${name}.cpp)
  add_executable(${name} ${src})
  # fuzz/ and tests/support/ headers (the fixtures that write Plot3D and Loci files)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE dtraj::run dtraj_warnings HDF5::HDF5)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  list(APPEND DTRAJ_FUZZ_NAMES ${name})
endforeach()
add_executable(make_seeds make_seeds.cpp)
target_include_directories(make_seeds PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(make_seeds PRIVATE dtraj::io dtraj_warnings HDF5::HDF5)
add_custom_target(fuzz_all DEPENDS ${DTRAJ_FUZZ_NAMES} make_seeds)
