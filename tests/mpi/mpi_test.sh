#!/usr/bin/env bash
# The ctest test mpi_equal (README, "Distributed runs"): dtraj-mpi with 2 and
# 3 ranks (oversubscribed on CI's 2 cores) writes the single-process run's
# output folder byte for byte; a job whose rank is killed leaves its finished
# chunks, and `dtraj run --resume` then writes the same folder again; a rank's
# error ends the job with its message.
#   tests/mpi/mpi_test.sh DTRAJ DTRAJ_MPI MPIEXEC SOURCE_DIR WORK_DIR
set -euo pipefail
dtraj="$1" dtraj_mpi="$2" mpiexec="$3" src="$4" work="$5"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # CI runs as root
export OMPI_MCA_rmaps_base_oversubscribe=1                           # more ranks than cores
case="$src/examples/pad/case.toml"
rm -rf "$work" && mkdir -p "$work"
fail() { echo "mpi_test: $*" >&2; exit 1; }
# byte for byte, but for the manifest: when, where and how long differ, the run's id may not
run_id() { grep -o '"run_id": "[0-9a-f]*"' "$1/manifest.json"; }
same() {
  diff -r --exclude=.dtraj.lock --exclude=manifest.json "$1" "$2" >/dev/null ||
    { diff -rq --exclude=.dtraj.lock --exclude=manifest.json "$1" "$2" >&2; fail "$2 differs from $1"; }
  [ -n "$(run_id "$1")" ] && [ "$(run_id "$1")" = "$(run_id "$2")" ] || fail "$2's run id differs from $1's"
}

"$dtraj" run "$case" --samples 1200 --threads 2 --out "$work/single" >/dev/null
for n in 2 3; do
  "$mpiexec" -n "$n" "$dtraj_mpi" run "$case" --samples 1200 --threads 1 --chunk 70 --out "$work/ranks$n" >"$work/ranks$n.log" 2>&1 \
    || { cat "$work/ranks$n.log" >&2; fail "mpiexec -n $n failed"; }
  grep -q "^ranks: $n$" "$work/ranks$n.log" || fail "the report does not say $n ranks"
  grep -q "finished: 1200 of 1200" "$work/ranks$n.log" || fail "not every sample finished with $n ranks"
  same "$work/single" "$work/ranks$n"
  [ ! -e "$work/ranks$n/checkpoint" ] || fail "a whole run left its checkpoint"
  echo "mpi_test: $n ranks: the single run's folder, byte for byte" >&2
done

# a rank killed mid-run: the job ends, its finished chunks stay, a resume finishes the run
"$mpiexec" -n 2 "$dtraj_mpi" run "$case" --samples 1200 --threads 1 --chunk 40 --out "$work/killed" >"$work/killed.log" 2>&1 &
job=$!
for _ in $(seq 1 2400); do
  parts=$(ls "$work/killed/checkpoint" 2>/dev/null | grep -c '^part_' || true)
  [ "$parts" -ge 4 ] && break
  sleep 0.05
done
[ "${parts:-0}" -ge 4 ] || fail "no parts appeared"
pkill -KILL -f "dtraj-mpi run $case" || true
if wait "$job"; then fail "the job survived its killed ranks"; fi
left=$(ls "$work/killed/checkpoint" | grep -c '^part_' || true)
[ "$left" -lt 30 ] || fail "the job finished before it was killed ($left parts)"
"$dtraj" run "$case" --resume "$work/killed" --threads 2 >/dev/null
same "$work/single" "$work/killed"
echo "mpi_test: killed after $left of 30 chunks, resumed: the single run's folder" >&2

# an error on a rank: its message, a failed job
if "$mpiexec" -n 2 "$dtraj_mpi" run "$case" --resume "$work/nothing" >"$work/error.log" 2>&1; then
  fail "a resume without a checkpoint succeeded"
fi
grep -q "dtraj-mpi: error: rank 0: .*no manifest here" "$work/error.log" || { cat "$work/error.log" >&2; fail "no clear message"; }
echo "mpi_test: a rank's error ends the job with its message" >&2
