#!/usr/bin/env bash
# Set-up, configure, build and run every test. Usage: scripts/test.sh [release|debug|asan|fuzz]
# `asan` then also builds preset fuzz (clang) and runs its tests: the corpus replays and every fuzz
# target for a few seconds (docs/FUZZING.md).
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
scripts/setup.sh
jobs="$(nproc 2>/dev/null || echo 2)"
run_preset() {
  cmake --preset "$1" >/dev/null
  cmake --build --preset "$1" -j "$jobs"
  ctest --preset "$1" -j "$jobs"
}
run_preset "$preset"
if [ "$preset" = asan ]; then
  run_preset fuzz
fi
