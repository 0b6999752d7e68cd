#!/bin/sh
# Runs the ten NASA/TM-2015-218675 atmospheric check cases of examples/checkcases/ with the
# dtraj given as $1 (default build/dtraj); each writes out/<case>/ next to its case file.
# Stops at the first case that fails.
set -e
here=$(cd "$(dirname "$0")/.." && pwd)
dtraj=${1:-"$here/build/dtraj"}
for case in "$here"/examples/checkcases/[0-9][0-9]_*.toml; do
  echo "== $(basename "$case")"
  "$dtraj" run "$case"
done
