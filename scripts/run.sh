#!/usr/bin/env bash
# Set-up, release build, then the default job: the paper's experiments in simulation, quick plan
# (teleassist reproduce, configs/reproduce.yaml): demonstrations by the scripted operator, learning,
# Tables I and II through the full simulation, tables beside the paper's figures, plots and one
# video per task and mode, into results/reproduce/ (README.md there says what ran and what came
# out). A few minutes on 2 cores; an interrupted run resumes. Extra arguments are passed to
# `teleassist reproduce` (e.g. --full for the whole protocol, -j 1, --no-videos).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs="$(nproc 2>/dev/null || echo 2)"
cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs" --target teleassist
mkdir -p results
build/release/src/apps/teleassist reproduce --out results/reproduce "$@"
echo "run: results in results/reproduce/ (README.md, table1.md, table2.md, plots/, videos/)" >&2
