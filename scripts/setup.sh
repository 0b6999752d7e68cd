#!/usr/bin/env bash
# Shared set-up of scripts/run.sh and scripts/test.sh: installs the Debian
# packages dtraj needs (only those missing), then configures and builds.
# Usage: scripts/setup.sh BUILD_DIR [extra cmake args...]
set -euo pipefail
cd "$(dirname "$0")/.."

# What each package is for: README.md, "Dependencies".
packages=(
  build-essential cmake ninja-build   # toolchain
  libeigen3-dev                       # small dense linear algebra at the edges (set-up, tests)
  libhwy-dev                          # Highway: portable SIMD for the batch engine
  libtbb-dev                          # oneTBB: ensembles over all cores
  libembree-dev                       # Embree 3: facility surfaces (crossing and wall-distance queries)
  libbenchmark-dev                    # Google Benchmark: the dtraj-bench harness
  libtomlplusplus-dev                 # TOML case files
  libcli11-dev                        # command-line parsing
  doctest-dev                         # unit tests
  libhdf5-dev                         # HDF5 C library: Loci grids/solutions, the ensemble summary
  libcgns-dev                         # CGNS mid-level library: CGNS flow fields and walls (HDF5 and ADF files)
  nlohmann-json3-dev                  # JSON: ParaView .p3d meta files of Plot3D time series
  libboost-dev                        # Boost.Math: exact binomial (Clopper-Pearson) intervals of precision-driven runs
  libssl-dev                          # OpenSSL's SHA-256: the hashes of a run's inputs in its manifest
  python3-matplotlib python3-numpy    # `dtraj report` plots; the launch-pad demo's generator; the Python package's arrays
  pybind11-dev python3-pybind11       # the Python package's bindings (python/src, CMake's pybind11 config)
  python3-pandas                      # the Python package's Table.to_pandas()
  python3-pytest                      # the Python package's tests (ctest python_tests)
  libopenmpi-dev openmpi-bin          # MPI: dtraj-mpi, an ensemble over several processes or nodes
  python3-dask python3-distributed    # the Dask recipe of distributed runs from Python (and its test)
)

scripts/install_packages.sh "${packages[@]}"

build_dir="$1"; shift
extra=()
[ "${CI:-}" = "true" ] && extra+=(-DDTRAJ_WARNINGS_AS_ERRORS=ON)
cmake -S . -B "$build_dir" -G Ninja "${extra[@]}" "$@" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
