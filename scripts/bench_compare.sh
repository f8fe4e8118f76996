#!/usr/bin/env bash
# Two builds of one Google Benchmark program compared in the same run: the benchmarks matching FILTER
# run from OLD and NEW in turn (old, new, old, new, ...), pinned to one CPU, ROUNDS times; each run
# gives the median CPU time of 3 repetitions. Prints every round's medians and the ratio new / old,
# then the range of the ratios.
#
# Why this way (docs/PERFORMANCE.md): the host's speed drifts (1.4x within an hour was seen) and the
# two vCPUs are not equally fast (1.3x), so absolute times from different runs, or from an unpinned
# run, do not compare; a ratio within one interleaved, pinned run does.
#
# Usage: scripts/bench_compare.sh FILTER OLD_BINARY NEW_BINARY [ROUNDS=3] [CPU=0]
#   e.g. scripts/bench_compare.sh 'BM_EmValve' /tmp/old/hsmm_bench build/release/tests/bench/hsmm_bench
# Build the old one from a worktree: git worktree add /tmp/old <commit>, then configure and build
# its benchmark target there.
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 64
fi
filter="$1" old="$2" new="$3" rounds="${4:-3}" cpu="${5:-0}"
for b in "$old" "$new"; do
  [ -x "$b" ] || { echo "bench_compare: $b: not an executable" >&2; exit 66; }
done
command -v taskset >/dev/null || { echo "bench_compare: taskset (util-linux) is missing" >&2; exit 69; }

# median CPU time (ns) of each benchmark matching the filter: "name time" (from the console format:
# the CSV one aborts when benchmarks report different counters)
medians() {
  taskset -c "$cpu" "$1" --benchmark_filter="$filter" --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true --benchmark_min_time=0.2 --benchmark_color=false \
    2>/dev/null | awk '
      $1 ~ /_median$/ {
        name = $1; sub(/_median$/, "", name)
        scale = ($5 == "ms") ? 1e6 : ($5 == "us") ? 1e3 : ($5 == "s") ? 1e9 : 1
        printf "%s %.1f\n", name, $4 * scale
      }'
}

results="$(mktemp)"
trap 'rm -f "$results"' EXIT
echo "load $(cut -d' ' -f1-3 /proc/loadavg), cpu $cpu, $rounds rounds" >&2
for ((r = 1; r <= rounds; ++r)); do
  medians "$old" | sed "s/^/$r old /" >> "$results"
  medians "$new" | sed "s/^/$r new /" >> "$results"
  echo "round $r of $rounds done" >&2
done
[ -s "$results" ] || { echo "bench_compare: no benchmark matches '$filter'" >&2; exit 65; }

awk '
  { t[$1, $2, $3] = $4; names[$3] = 1; if ($1 > rounds) rounds = $1 }
  END {
    printf "%-44s %5s %14s %14s %8s\n", "benchmark", "round", "old (ns)", "new (ns)", "new/old"
    for (n in names) {
      lo = 1e300; hi = 0
      for (r = 1; r <= rounds; ++r) {
        o = t[r, "old", n]; w = t[r, "new", n]
        if (o == "" || w == "") continue
        q = w / o; if (q < lo) lo = q; if (q > hi) hi = q
        printf "%-44s %5d %14.1f %14.1f %8.3f\n", n, r, o, w, q
      }
      if (hi > 0) printf "%-44s %5s %14s %14s %8s\n", n, "all", "", "", sprintf("%.3f-%.3f", lo, hi)
    }
  }' "$results"
