#!/usr/bin/env bash
# Sweep throughput on 1 and 2 workers: the same sweep (N trials of one mode, T s simulated each) run
# with -j 1 and -j 2 into fresh folders; prints trials per hour, per hour per core, and the speed-up.
# Usage: scripts/sweep_throughput.sh [teleassist-binary] [mode] [trials] [sim-seconds]
# The machine's load average is printed with the figures (a shared machine slows both runs); the CPU
# time per trial (user + system of the sweep and its workers) does not depend on the load as much.
set -euo pipefail
cd "$(dirname "$0")/.."
program="${1:-build/release/src/apps/teleassist}"
mode="${2:-dc}"
trials="${3:-8}"
sim_s="${4:-5}"
work="$(mktemp -d /tmp/teleassist-sweep-bench-XXXXXX)"
seeds="$(seq -s, 1 "$trials")"
cat > "$work/bench.yaml" <<YAML
name: throughput_${mode}
base: $(pwd)/configs/target_${mode}.yaml
set: {time_limit_s: ${sim_s}, linger_s: 0}
grid:
  seed: [${seeds}]
YAML
declare -A rate
for jobs in 1 2; do
  load="$(cut -d' ' -f1 /proc/loadavg)"
  start="$(date +%s.%N)"
  TIMEFORMAT='%U %S'
  cpu_times="$( { time "$program" sweep "$work/bench.yaml" --out "$work/j$jobs" -j "$jobs" --quiet >/dev/null; } 2>&1 )"
  end="$(date +%s.%N)"
  cpu="$(echo "$cpu_times" | awk '{print $1 + $2}')"
  wall="$(echo "$end - $start" | bc -l)"
  rate[$jobs]="$(echo "$trials * 3600 / $wall" | bc -l)"
  printf 'mode %s, %d trials of %s s, -j %d: %.1f s wall, %.0f trials/h, %.0f trials/h/core; %.2f CPU s per trial (%.0f trials per CPU-hour) (load %s before)\n' \
    "$mode" "$trials" "$sim_s" "$jobs" "$wall" "${rate[$jobs]}" "$(echo "${rate[$jobs]} / $jobs" | bc -l)" \
    "$(echo "$cpu / $trials" | bc -l)" "$(echo "3600 * $trials / $cpu" | bc -l)" "$load"
done
printf 'speed-up on 2 workers: %.2fx\n' "$(echo "${rate[2]} / ${rate[1]}" | bc -l)"
rm -rf "$work"
