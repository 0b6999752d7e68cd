#!/usr/bin/env bash
# Fuzzing (README.md, "Fuzzing"): installs clang and libFuzzer when missing,
# builds every target of fuzz/ with ASan + UBSan in build-fuzz/, and runs each
# for SECONDS (default 60), one after the other. Exits non-zero when any target
# has a finding: a crash, a sanitizer report, an exception other than
# InputError (std::bad_alloc included), an input slower than 10 s or a
# resident size over 2 GB. An allocation over 2000 MB fails (malloc returns
# null, operator new throws) as it would on a machine without the memory:
# HDF5 sizes some of its buffers from header fields of the damaged file and
# reports the failed allocation as an error, which the readers turn into an
# InputError; memory that really grows is still caught by the 2 GB limit on
# the resident size. DTRAJ_FUZZ_SEED=N fixes libFuzzer's seed (CI uses 1, so
# that a run is repeatable: the same inputs in the same order). The reproducer
# (crash-*, timeout-*, oom-*, leak-*) is left in build-fuzz/findings/<target>/.
#   scripts/fuzz.sh [SECONDS] [TARGET...]     e.g. scripts/fuzz.sh 600 fuzz_vog
# New inputs that reach new code go to build-fuzz/corpus/<target>/ (kept
# between runs); fuzz/corpus/<target>/ holds the committed seeds.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true

packages=(clang libclang-rt-14-dev)   # clang++ and its libFuzzer / sanitizer runtimes
scripts/install_packages.sh "${packages[@]}"

# the project's own packages (and its configure + build of the fuzz targets)
scripts/setup.sh build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DDTRAJ_FUZZ=ON -DDTRAJ_BUILD_TESTS=OFF -DDTRAJ_BUILD_APP=OFF -DDTRAJ_BUILD_BENCH=OFF -DDTRAJ_BUILD_PYTHON=OFF

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for src in fuzz/fuzz_*.cpp; do targets+=("$(basename "$src" .cpp)"); done
fi
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:allocator_may_return_null=1:max_allocation_size_mb=2000:suppressions=$PWD/fuzz/asan.supp" UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0"
seed=()
if [ -n "${DTRAJ_FUZZ_SEED:-}" ]; then seed=(-seed="$DTRAJ_FUZZ_SEED"); fi
failed=()
for t in "${targets[@]}"; do
  corpus="build-fuzz/corpus/$t" findings="build-fuzz/findings/$t"
  mkdir -p "$corpus" "$findings"
  echo "dtraj fuzz: $t for ${seconds} s" >&2
  if ! "build-fuzz/fuzz/$t" -max_total_time="$seconds" "${seed[@]}" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10 \
      -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" "fuzz/corpus/$t" >"build-fuzz/$t.log" 2>&1; then
    failed+=("$t")
    echo "dtraj fuzz: $t: FINDING (build-fuzz/$t.log, reproducer in $findings/)" >&2
    grep -v -E "^#[0-9]+[[:space:]]+(NEW|REDUCE|pulse)|NEW_FUNC" "build-fuzz/$t.log" | tail -n 40 >&2 || true
  else
    grep -E "^stat::number_of_executed_units" "build-fuzz/$t.log" | sed "s/^/dtraj fuzz: $t: /" >&2 || true
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "dtraj fuzz: findings in ${failed[*]}" >&2
  exit 1
fi
echo "dtraj fuzz: ${#targets[@]} targets ran ${seconds} s each without a finding" >&2
