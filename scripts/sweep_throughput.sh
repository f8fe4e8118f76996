#!/usr/bin/env bash
# Sweep throughput against the physics limit, every figure a ratio within one run (docs/PERFORMANCE.md,
# section Sweeps). Rounds interleave the measurements, so a drifting host speed hits them alike:
#   bare    CPU of bare mj_step for the same composed scene (trial_bench BM_BareStep), per step
#   sweep   a sweep of N target trials of T s (configs/target_<mode>.yaml, linger 0) with -j 1, pinned
#           to one CPU like the bare loop: CPU per trial (user + system of the sweep and its
#           workers) and its ratio to bare mj_step for the trials' steps (metrics.json "steps")
#   short   the same sweep of trials of 0.05 s: CPU per trial (start-up, composition, output)
#   scaling the sweep unpinned with -j 1 and -j 2: the wall-clock speed-up
# With --long M: one sweep of M trials of T s on -j 2 (after the rounds): trials per CPU-hour and the
# workers' resident memory over the sweep (run.json worker_rss_kb, first and last ten trials).
# The machine's load (uptime) is printed with every round: other work slows the wall-clock figures,
# the pinned CPU ratios less.
#
# Usage: scripts/sweep_throughput.sh [--program BIN] [--bench BIN] [--mode dc] [--trials 8]
#          [--seconds 5] [--rounds 3] [--cpu 0] [--long M] [--process-per-trial]
set -euo pipefail
cd "$(dirname "$0")/.."
program=build/release/src/apps/teleassist bench=build/release/tests/bench/trial_bench
mode=dc trials=8 sim_s=5 rounds=3 cpu=0 long=0 extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --program) program="$2"; shift 2 ;;
    --bench) bench="$2"; shift 2 ;;
    --mode) mode="$2"; shift 2 ;;
    --trials) trials="$2"; shift 2 ;;
    --seconds) sim_s="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --cpu) cpu="$2"; shift 2 ;;
    --long) long="$2"; shift 2 ;;
    --process-per-trial) extra+=(--process-per-trial); shift ;;
    *) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 64 ;;
  esac
done
for b in "$program" "$bench"; do
  [ -x "$b" ] || { echo "sweep_throughput: $b is not built (cmake --build --preset release --target teleassist trial_bench)" >&2; exit 66; }
done
command -v taskset >/dev/null || { echo "sweep_throughput: taskset (util-linux) is missing" >&2; exit 69; }
work="$(mktemp -d /tmp/teleassist-sweep-bench-XXXXXX)"
trap 'rm -rf "$work"' EXIT

# a sweep file of n trials (seeds 1..n) of s seconds
sweep_file() {  # name n s
  cat > "$work/$1.yaml" <<YAML
name: $1
base: $(pwd)/configs/target_${mode}.yaml
set: {time_limit_s: $3, linger_s: 0}
grid:
  seed: [$(seq -s, 1 "$2")]
YAML
  echo "$work/$1.yaml"
}
full="$(sweep_file throughput "$trials" "$sim_s")"
short="$(sweep_file short "$trials" 0.05)"

# runs a sweep into a fresh folder; prints "cpu_s wall_s"
run_sweep() {  # file jobs pin(yes/no)
  local out="$work/out" pin=()
  rm -rf "$out"
  [ "$3" = yes ] && pin=(taskset -c "$cpu")
  local start end times
  start="$(date +%s.%N)"
  times="$( { TIMEFORMAT='%U %S'; time "${pin[@]}" "$program" sweep "$1" --out "$out" -j "$2" --quiet "${extra[@]}" >/dev/null; } 2>&1 )"
  end="$(date +%s.%N)"
  steps="$(grep -h '"steps"' "$out"/*/metrics.json | tr -dc '0-9\n' | awk '{s += $1} END {print s}')"
  echo "$times" | awk -v w="$(echo "$end - $start" | bc -l)" -v s="$steps" '{printf "%.4f %.4f %d\n", $1 + $2, w, s}'
}

# CPU seconds per bare mj_step (BM_BareStep: 6001 steps per iteration, median of 3)
bare_step() {
  taskset -c "$cpu" "$bench" --benchmark_filter='^BM_BareStep(/|$)' --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true --benchmark_min_time=0.5 --benchmark_color=false 2>/dev/null |
    awk '$1 ~ /_median$/ { scale = ($5 == "ms") ? 1e-3 : ($5 == "us") ? 1e-6 : ($5 == "s") ? 1 : 1e-9
                           printf "%.9g\n", $4 * scale / 6001 }'
}

printf 'mode %s, %d trials of %s s (and of 0.05 s), cpu %d, %d rounds%s\n' "$mode" "$trials" "$sim_s" \
  "$cpu" "$rounds" "${extra[*]:+, ${extra[*]}}"
for ((r = 1; r <= rounds; ++r)); do
  load="$(cut -d' ' -f1-3 /proc/loadavg)"
  bare="$(bare_step)"
  read -r cpu_full wall_full steps_full <<<"$(run_sweep "$full" 1 yes)"
  read -r cpu_short _ _ <<<"$(run_sweep "$short" 1 yes)"
  read -r _ wall1 _ <<<"$(run_sweep "$full" 1 no)"
  read -r _ wall2 _ <<<"$(run_sweep "$full" 2 no)"
  awk -v r="$r" -v n="$trials" -v bare="$bare" -v c="$cpu_full" -v s="$steps_full" -v cs="$cpu_short" \
      -v w1="$wall1" -v w2="$wall2" -v load="$load" 'BEGIN {
    per = c / n; limit = bare * s / n
    printf "round %d (load %s): bare mj_step %.2f us; sweep %.1f ms CPU per trial = %.3fx bare for its %d steps; 0.05 s trial %.1f ms CPU; -j1 %.2f s, -j2 %.2f s wall: %.2fx\n",
      r, load, 1e6 * bare, 1e3 * per, per / limit, s / n, 1e3 * cs / n, w1, w2, w1 / w2 }'
done

if [ "$long" -gt 0 ]; then
  file="$(sweep_file long "$long" "$sim_s")"
  load="$(cut -d' ' -f1-3 /proc/loadavg)"
  out="$work/out"
  rm -rf "$out"
  start="$(date +%s.%N)"
  times="$( { TIMEFORMAT='%U %S'; time "$program" sweep "$file" --out "$out" -j 2 --quiet "${extra[@]}" >/dev/null; } 2>&1 )"
  end="$(date +%s.%N)"
  # run.json of every trial: index, worker pid, its trial count, its RSS after the trial
  for f in "$out"/*/run.json; do
    tr -d ' \n' < "$f" | sed 's/.*"index":\([0-9]*\).*"worker_pid":\([0-9]*\),"worker_trial":\([0-9]*\),"worker_rss_kb":\([0-9]*\).*/\1 \2 \3 \4/'
    echo
  done | sort -n > "$work/rss.txt"
  echo "$times" | awk -v n="$long" -v w="$(echo "$end - $start" | bc -l)" -v load="$load" '{
    c = $1 + $2
    printf "long sweep (load %s before): %d trials of the sweep above on -j 2: %.1f s wall, %.1f s CPU, %.0f trials per CPU-hour, %.0f per hour\n",
      load, n, w, c, 3600 * n / c, 3600 * n / w }'
  awk '{ rss[$2, $3] = $4; if ($3 > last[$2]) last[$2] = $3; pid[$2] = 1 }
       END { for (p in pid) {
               first = 0; k1 = 0; fin = 0; k2 = 0; max = 0
               for (t = 1; t <= last[p]; ++t) {
                 if (!((p, t) in rss)) continue
                 v = rss[p, t]; if (v > max) max = v
                 if (t <= 10) { first += v; k1++ }
                 if (t > last[p] - 10) { fin += v; k2++ }
               }
               printf "worker %s: %d trials, RSS %.1f MB over its first 10, %.1f MB over its last 10, peak %.1f MB\n",
                 p, last[p], first / k1 / 1024, fin / k2 / 1024, max / 1024
               samples = "  RSS (kB) after trial"
               step = int(last[p] / 10); if (step < 1) step = 1
               for (t = 1; t <= last[p]; t += (t == 1 && step > 1 ? step - 1 : step))
                 if ((p, t) in rss) samples = samples sprintf(" %d: %d,", t, rss[p, t])
               print substr(samples, 1, length(samples) - 1) } }' "$work/rss.txt"
fi
