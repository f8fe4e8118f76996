#!/usr/bin/env bash
# Hands a teleassist sweep to Slurm: a job array with one task per shard (sweep_array.sbatch) and a
# merge job, run when every task has succeeded (--dependency=afterok), that writes the report.
#   scripts/slurm/submit.sh SWEEP.yaml OUT-DIR N-SHARDS [sbatch options...]
#   e.g. scripts/slurm/submit.sh configs/sweeps/valve_delay_mode.yaml /scratch/$USER/vdm 8 \
#          --partition=short --time=01:00:00 --account=mylab --cpus-per-task=4
# OUT-DIR must be on a file system every node sees. The program: $TELEASSIST, else
# build/release/src/apps/teleassist of this checkout (build it first: cmake --build --preset release --target teleassist).
# The sbatch options go to both jobs (the merge job without --cpus-per-task). Only the shards that
# still have incomplete trials are submitted, so running the same command again after failures (a
# failed trial, a node lost, a time limit) reruns just those trials (--resume) and then merges.
# Prints the two job ids on stdout's last line ("ARRAY_ID MERGE_ID") and how to follow them.
set -euo pipefail

usage() { echo "usage: $0 SWEEP.yaml OUT-DIR N-SHARDS [sbatch options...]" >&2; exit 64; }
[ $# -ge 3 ] || usage
sweep=$1 out=$2 shards=$3
shift 3
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: N-SHARDS must be a positive integer, got '$shards'" >&2; exit 64; }
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

command -v sbatch >/dev/null 2>&1 || { echo "submit.sh: sbatch not found: run this on a Slurm login node" >&2; exit 69; }
program="${TELEASSIST:-$here/../../build/release/src/apps/teleassist}"
[ -x "$program" ] || { echo "submit.sh: no program at $program: build it (cmake --build --preset release --target teleassist) or set TELEASSIST" >&2; exit 69; }
[ -f "$sweep" ] || { echo "submit.sh: no sweep file $sweep" >&2; exit 66; }
# absolute paths: the jobs start in another working directory, possibly on another node
program="$(realpath "$program")"
sweep="$(realpath "$sweep")"
out="$(realpath -m "$out")"
mkdir -p "$out/slurm"  # Slurm does not create the log folder

# the shards that still have a trial without outputs.json, which a trial writes last (shard of
# trial i: i mod N + 1; the shard's --resume also reruns damaged ones)
# (the listing goes to stderr)
listing="$("$program" sweep "$sweep" --dry-run 2>&1)" || { echo "submit.sh: $program sweep $sweep --dry-run failed: $listing" >&2; exit 65; }
todo="$(awk -v n="$shards" -v out="$out" '
  $1 ~ /^[0-9]+$/ && length($2) == 16 && $2 ~ /^[0-9a-f]+$/ {
    total++
    if (system("test -f \"" out "/" $2 "/outputs.json\"") != 0) { left++; need[$1 % n + 1] = 1 }
  }
  END {
    s = ""; for (i = 1; i <= n; i++) if (i in need) s = s (s == "" ? "" : ",") i
    printf "%d %d %s\n", total, left, s
  }' <<<"$listing")"
read -r total left tasks <<<"$todo"
[ "$total" -gt 0 ] || { echo "submit.sh: $sweep lists no trials" >&2; exit 65; }

# the merge job runs on one core: the options without --cpus-per-task / -c
merge_opts=()
skip=0
for o in "$@"; do
  if [ $skip -eq 1 ]; then skip=0; continue; fi
  case "$o" in
    -c | --cpus-per-task) skip=1 ;;
    -c* | --cpus-per-task=*) ;;
    *) merge_opts+=("$o") ;;
  esac
done

dependency=()
if [ "$left" -eq 0 ]; then
  echo "submit.sh: all $total trials of $sweep are complete in $out; submitting only the merge job" >&2
  array_id=-
else
  array_id="$(sbatch --parsable --array="$tasks" --output="$out/slurm/shard-%a.%A.log" "$@" \
    "$here/sweep_array.sbatch" "$program" "$sweep" "$out" "$shards")"
  array_id="${array_id%%;*}"
  dependency=(--dependency="afterok:$array_id" --kill-on-invalid-dep=yes)
  echo "submit.sh: $left of $total trials to run: array job $array_id, shards $tasks of $shards" >&2
fi
merge_id="$(sbatch --parsable --job-name=teleassist-report --ntasks=1 --cpus-per-task=1 \
  --output="$out/slurm/merge.%j.log" "${dependency[@]}" "${merge_opts[@]}" \
  --wrap="exec $(printf '%q' "$program") report $(printf '%q' "$out")")"
merge_id="${merge_id%%;*}"

cat >&2 <<MSG
submit.sh: merge job $merge_id (teleassist report $out) runs when every shard has succeeded
  follow:  squeue -j $([ "$array_id" = - ] && echo "$merge_id" || echo "$array_id,$merge_id")
           tail -f $out/slurm/shard-*.log      # each shard's progress line: done, failed, ETA
  failed trials: $out/failed/ID.log; the merge job is then cancelled (dependency never satisfied):
  rerun this same command, it submits only the shards with incomplete trials
  result:  $out/summary.csv, summary.md, plots/ (log: $out/slurm/merge.$merge_id.log)
MSG
echo "$array_id $merge_id"
