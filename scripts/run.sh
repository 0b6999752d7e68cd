#!/usr/bin/env bash
# Quick start, step 1: install what is missing, build, and run the launch-pad
# demo (examples/pad): 20,000 trajectories, their statistics, the report's
# plots and the ParaView files.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build -DCMAKE_BUILD_TYPE=Release
out=build/pad-out
build/dtraj run examples/pad/case.toml --out "$out"
build/dtraj report "$out"
echo
echo "dtraj: the launch-pad demo's results are in $out/:"
echo "  tables      $out/summary.csv, $out/events.csv, $out/statistics/ (probabilities, envelopes, impact densities)"
echo "  report      $out/report/report.html (open it in a browser)"
echo "  ParaView    $out/paraview/ (open scene.vtp, impacts.vtp, trajectories.vtp and bodies.pvd)"
