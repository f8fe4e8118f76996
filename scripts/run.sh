#!/usr/bin/env bash
# Set-up, release build, then the default job. Results go to results/.
#
# The default job (for now): compose the workcell (Baxter URDF + stage), run a short passive-hold
# trial with both arms gravity-compensated, and render a short video from the overview camera into
# results/hold/. Extra arguments are passed to `teleassist hold` (e.g. --seconds 5).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs="$(nproc 2>/dev/null || echo 2)"
cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs" --target teleassist
mkdir -p results
build/release/src/apps/teleassist scene compose --out results/workcell_composed.xml
build/release/src/apps/teleassist hold --out results/hold --seconds 3 --video "$@"
echo "run: results in results/hold/ (scene.xml, state.csv, metrics.json, hold.mp4)" >&2
