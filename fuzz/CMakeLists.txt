# libFuzzer targets, one per reader (README.md, "Fuzzing"; run them with
# scripts/fuzz.sh). The libraries are already built with the coverage hooks
# and ASan + UBSan (DTRAJ_FUZZ in the top-level CMakeLists.txt); each target
# adds libFuzzer's main. make_seeds writes the generated seed corpora.
find_package(HDF5 REQUIRED COMPONENTS C)
file(GLOB DTRAJ_FUZZ_TARGETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${DTRAJ_FUZZ_TARGETS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # fuzz/ and tests/support/ headers (the fixtures that write Plot3D and Loci files)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE dtraj::io dtraj_warnings HDF5::HDF5)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  list(APPEND DTRAJ_FUZZ_NAMES ${name})
endforeach()
add_executable(make_seeds make_seeds.cpp)
target_include_directories(make_seeds PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(make_seeds PRIVATE dtraj::io dtraj_warnings HDF5::HDF5)
add_custom_target(fuzz_all DEPENDS ${DTRAJ_FUZZ_NAMES} make_seeds)
