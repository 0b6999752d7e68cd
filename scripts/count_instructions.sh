#!/usr/bin/env bash
# Instructions and cycles per body-step, by stage (README, "Where a body-step
# goes"). The VM exposes no hardware counters (perf stat: "not supported"),
# so instructions are counted by callgrind, which does not run AVX-512 code:
# the count is of an AVX2 build (Highway's AVX2 target, 4 lanes;
# -march=x86-64-v3 plus AES and CLMUL, without which Highway 1.0 falls back
# to its SSSE3 target). Cycles are the same build's native time per unit
# times the core's clock, measured by a chain of dependent adds. Prints, per
# benchmark, instructions, nanoseconds and cycles per unit and their ratio
# (instructions per cycle), then tumbling_brick/batch's instructions by stage.
#   scripts/count_instructions.sh            (BUILD=build-avx2 by default)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${BUILD:-build-avx2}"
if ! command -v valgrind >/dev/null; then apt-get update && apt-get install -y valgrind; fi
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DDTRAJ_ARCH=x86-64-v3 \
  -DCMAKE_CXX_FLAGS="-maes -mpclmul -g" >/dev/null
cmake --build "$build" --target dtraj-bench >/dev/null
bench="$build/dtraj-bench"
target=$("$bench" --benchmark_filter='^table_lookup/batch$' --benchmark_min_time=0.000001 2>&1 | sed -n 's/^dtraj_simd_target: //p')
[ "$target" = "AVX2, 4 lanes" ] || { echo "count_instructions: $bench runs $target, not AVX2 (4 lanes)" >&2; exit 1; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
g++ -O2 -shared -fPIC scripts/count/hwy_timer_stub.cpp -Wl,--version-script=scripts/count/hwy_timer_stub.map -o "$work/stub.so"
gcc -O2 scripts/count/clock.c -o "$work/clock"

# name | callgrind toggle (the function that holds the counted work) | units per iteration | unit
cases=(
  "tumbling_brick/batch/real_time|*RunTile*|512000|body-step"
  "stage/derivative/batch|*StagePass*|2048|evaluation"
  "stage/ambient/batch|*StagePass*|2048|evaluation"
  "table_lookup_damping/batch|*LookupPoints*|4096|lookup"
  "table_lookup/batch|*LookupPoints*|4096|lookup"
  "field_lookup/plot3d/scalar/real_time|*::FieldLookup(*|262144|lookup"
  "field_lookup/plot3d/real_time|*::FieldLookup(*|262144|lookup"
  "field_lookup/loci/scalar/real_time|*::FieldLookup(*|262144|lookup"
  "field_lookup/loci/real_time|*::FieldLookup(*|262144|lookup"
)
# one iteration each (any iteration outlasts the minimum time), so the
# profile holds exactly `units` units
for c in "${cases[@]}"; do
  IFS='|' read -r name toggle units unit <<<"$c"
  tag=$(echo "$name" | tr '/:' '__')
  LD_PRELOAD="$work/stub.so" valgrind --tool=callgrind --dump-instr=yes --dump-line=no --collect-atstart=no --toggle-collect="$toggle" \
    --callgrind-out-file="$work/$tag.cg" "$bench" --benchmark_filter="^$name\$" --benchmark_min_time=0.000001 \
    >"$work/$tag.out" 2>"$work/$tag.err"
  grep -q "^$name .* 1 " "$work/$tag.out" || { echo "count_instructions: $name did not run one iteration" >&2; exit 1; }
done
ghz=$("$work/clock")
filter="^($(printf '%s\n' "${cases[@]}" | cut -d'|' -f1 | paste -sd'|'))\$"
"$bench" --benchmark_filter="$filter" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_format=json 2>/dev/null >"$work/native.json"
ghz2=$("$work/clock")
echo "AVX2 build, 4 lanes; clock ${ghz} / ${ghz2} GHz (before / after the timed runs)"
printf '%-38s %14s %10s %10s %6s\n' benchmark instructions ns cycles IPC
for c in "${cases[@]}"; do
  IFS='|' read -r name toggle units unit <<<"$c"
  tag=$(echo "$name" | tr '/:' '__')
  ir=$(sed -n 's/.*Collected : //p' "$work/$tag.err")
  # median real time of one iteration [ns]
  ns=$(/usr/bin/python3 -c 'import json, sys
b = next(b for b in json.load(open(sys.argv[1]))["benchmarks"] if b["name"] == sys.argv[2] + "_median")
print(b["real_time"] * {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}[b["time_unit"]])' "$work/native.json" "$name")
  awk -v name="$name" -v ir="$ir" -v u="$units" -v unit="$unit" -v ns="$ns" -v g="$ghz" 'BEGIN {
    i = ir / u; t = ns / u; cyc = t * g;
    printf "%-38s %10.0f per %-10s %6.1f %6.0f %6.2f\n", name, i, unit, t, cyc, i / cyc }'
done
echo "tumbling_brick/batch by stage, instructions per body-step (a stage: the first group one of whose functions the instruction is inlined from):"
/usr/bin/python3 scripts/count/stages.py "$work/tumbling_brick_batch_real_time.cg" "$bench" 512000 \
  "ambient air (US76, wind)=SampleAmbient" \
  "lookup: corner rows, blend=Transpose,TrilinearBlend,BlendNodeRows" \
  "lookup: interval location=Locate,GatherSmall" \
  "lookup: descriptor, corners=LookupAero" \
  "angles, Mach (AirAngles)=AirAngles" \
  "loads=AeroLoads" \
  "rest of the derivative=Derivative" \
  "RK4 sums, step bookkeeping=Sweep"
