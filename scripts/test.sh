#!/usr/bin/env bash
# Quick start, step 2: install what is missing, build, run the whole test suite.
#   scripts/test.sh             Release build in build/
#   scripts/test.sh --sanitize  AddressSanitizer + UndefinedBehaviorSanitizer build in build-asan/
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--sanitize" ]; then
  scripts/setup.sh build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDTRAJ_SANITIZE=ON -DDTRAJ_BUILD_BENCH=OFF
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  # HDF5 1.10.8's own lost blocks on damaged files (the .vog error-path tests); dtraj's frames stay checked
  export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0"
  ctest --test-dir build-asan --output-on-failure -j "$(nproc)"
else
  scripts/setup.sh build -DCMAKE_BUILD_TYPE=Release
  ctest --test-dir build --output-on-failure -j "$(nproc)"
fi
