#!/usr/bin/env bash
# Set-up, release build, then the default job. Results go to results/.
#
# The default job (for now): one teleoperation trial, configs/valve_dc.yaml: the scripted operator
# opens the valve in direct control under a 0.5 s one-way delay, with a video from the overview
# camera, into results/valve_dc/. Extra arguments are passed to `teleassist trial` (e.g. --seed 3).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs="$(nproc 2>/dev/null || echo 2)"
cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs" --target teleassist
mkdir -p results
build/release/src/apps/teleassist trial configs/valve_dc.yaml --out results/valve_dc --video "$@"
echo "run: results in results/valve_dc/ (trajectory.csv, events.csv, metrics.json, video.mp4, ...)" >&2
