#!/usr/bin/env bash
# Ranks x threads on this machine (README, "Distributed runs"): the pad demo
# flown by `dtraj run` (1 process x 2 threads) and by dtraj-mpi with 2 ranks
# x 1 thread and 2 ranks x 2 threads (oversubscribed), REPEAT times each in
# turn; prints the median wall time of each, its efficiency against 1 x 2
# (same cores, so 1.0 is no overhead; ranks unbound, --bind-to none, so that
# a rank's threads may use every core), the bytes per sample rank 0 gathers
# (a chunk's part file), the gather rate of the run (bytes over its time) and
# the rate at which the result set is written from the parts (rank 0, after
# the flights).
#   scripts/bench_distributed.sh [SAMPLES] [REPEAT]      (default 8000 3)
set -euo pipefail
cd "$(dirname "$0")/.."
samples="${1:-8000}" repeat="${2:-3}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
dtraj=build/dtraj dtraj_mpi=build/dtraj-mpi case=examples/pad/case.toml
[ -x "$dtraj_mpi" ] || { echo "bench_distributed: $dtraj_mpi missing (build with OpenMPI: scripts/setup.sh build)" >&2; exit 1; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT

calc() { awk "BEGIN { print $1 }"; }
seconds() { local t0 t1; t0=$(date +%s.%N); "$@" >/dev/null 2>&1; t1=$(date +%s.%N); calc "$t1 - $t0"; }
declare -A times
for r in $(seq 1 "$repeat"); do
  times[1x2]+="$(seconds "$dtraj" run "$case" --samples "$samples" --threads 2 --no-history --out "$work/a") "
  times[2x1]+="$(seconds mpirun -n 2 --bind-to none "$dtraj_mpi" run "$case" --samples "$samples" --threads 1 --no-history --out "$work/b") "
  times[2x2]+="$(seconds mpirun -n 2 --bind-to none "$dtraj_mpi" run "$case" --samples "$samples" --threads 2 --no-history --out "$work/c") "
done
median() { tr ' ' '\n' | grep . | sort -g | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2] + v[NR/2+1]) / 2}'; }
base=$(echo "${times[1x2]}" | median)
# the bytes a chunk of the ensemble is sent as: one shard's part files
"$dtraj" run "$case" --samples "$samples" --range 0:"$samples" --batch "$samples" --out "$work/shard" >/dev/null
bytes=$(cat "$work"/shard/part_*.bin | wc -c)
# what rank 0 does after the flights: the result set from the parts (as dtraj merge)
merge_s=$(seconds "$dtraj" merge "$work/merged" "$work/shard" --no-history)
printf "pad demo, %s samples, %s runs each (medians), %s cores\n" "$samples" "$repeat" "$(nproc)"
for k in 1x2 2x1 2x2; do
  t=$(echo "${times[$k]}" | median)
  printf "  %s (ranks x threads): %6.2f s  efficiency %.2f  (runs: %s)\n" "$k" "$t" "$(calc "$base / $t")" "${times[$k]}"
done
printf "  gathered: %d bytes per sample; %.1f MB/s over the 2 x 1 run\n" $((bytes / samples)) \
  "$(calc "$bytes / $(echo "${times[2x1]}" | median) / 1000000")"
printf "  result set from the parts (dtraj merge, case loading included): %.2f s, %.0f samples/s\n" "$merge_s" \
  "$(calc "$samples / $merge_s")"
