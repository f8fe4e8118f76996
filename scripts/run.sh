#!/usr/bin/env bash
# Set-up, release build, then the default job. Results go to results/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs="$(nproc 2>/dev/null || echo 2)"
cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs" --target teleassist
mkdir -p results
build/release/src/apps/teleassist version
