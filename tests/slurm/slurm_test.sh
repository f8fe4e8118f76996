#!/usr/bin/env bash
# scripts/slurm/ against a real Slurm: starts a single-node cluster on this machine from the Debian
# packages (munged with a generated key; slurmctld and slurmd from a generated slurm.conf with the
# node's real CPU count and memory, every state, spool, pid and log file under a temporary folder,
# on free ports), waits until the node is idle, then
#   1. submits an 8-trial sweep as a 4-task array plus its merge job (scripts/slurm/submit.sh),
#      waits for both, and checks that the merged summary.csv equals the one of the same sweep run
#      locally without Slurm (`teleassist sweep` + `report`);
#   2. submits a 4-trial sweep whose trial 2 (shard 3) fails (its recording is missing): the task
#      fails with the sweep's exit 66 (its only failure a missing input), the merge job is cancelled (dependency never satisfied), the
#      report refuses naming that trial; with the recording back, the same submit command submits
#      only shard 3, which runs only that trial (the others are not written again), and the merge
#      job completes the report.
# It stops the daemons it started by their process ids and removes the folder (trap EXIT).
# Usage: slurm_test.sh PROGRAM (ctest passes the built teleassist). Exit 77 (ctest: skipped), saying
# why, without root or without the slurm-wlm and munge packages (scripts/setup.sh installs them).
set -euo pipefail

SKIP=77
skip() { echo "SKIP: $*"; exit $SKIP; }
fail() { echo "FAIL: $*" >&2; exit 1; }
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
program="${1:-${TELEASSIST:-$repo/build/release/src/apps/teleassist}}"
[ -x "$program" ] || fail "no program at $program"
program="$(realpath "$program")"

[ "$(id -u)" -eq 0 ] || skip "not root (a private slurmctld/slurmd runs jobs as root, SlurmUser=root)"
for tool in munged slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$tool" >/dev/null 2>&1 || PATH="$PATH:/usr/sbin" command -v "$tool" >/dev/null 2>&1 ||
    skip "$tool not installed (Debian packages slurm-wlm and munge: scripts/setup.sh)"
done
export PATH="$PATH:/usr/sbin"

tmp="$(mktemp -d /tmp/teleassist-slurm.XXXXXX)"
chmod 755 "$tmp"  # munged wants its socket folder reachable by all
pids=()
cleanup() {
  local rc=$?
  set +e
  if [ $rc -ne 0 ] && [ $rc -ne $SKIP ]; then
    for f in "$tmp"/*.log "$tmp"/*/slurm/*.log; do [ -f "$f" ] && { echo "--- $f" >&2; tail -n 15 "$f" >&2; }; done
  fi
  # newest first: slurmd, slurmctld, munged
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[$i]}" 2>/dev/null; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2>/dev/null && kill -9 "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  rm -rf "$tmp"
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
free_port() {
  local p
  for _ in $(seq 100); do
    p=$((20000 + RANDOM % 40000))
    port_free "$p" && port_free "$((p + 1))" && { echo "$p"; return; }
  done
  fail "no free port"
}

# --- munge: a generated key, our own socket
dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge.key"
munged --foreground --force --key-file="$tmp/munge.key" --socket="$tmp/munge.socket" \
  --pid-file="$tmp/munged.pid" --log-file="$tmp/munged.log" --seed-file="$tmp/munged.seed" >"$tmp/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$tmp/munge.socket" ] && break; sleep 0.1; done
[ -S "$tmp/munge.socket" ] || fail "munged did not create its socket"

# --- slurm.conf: this node, its real cores and memory
host="$(hostname -s)"
cpus="$(nproc)"
mem_mb="$(free -m | awk '/^Mem:/ {print $2}')"
mem_mb=$((mem_mb > 1024 ? mem_mb - 512 : mem_mb / 2))  # margin: slurmd refuses a node with less than stated
port="$(free_port)"
mkdir -p "$tmp/state" "$tmp/spool"
cat >"$tmp/slurm.conf" <<CONF
ClusterName=teleassist-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$tmp/munge.socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SwitchType=switch/none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
SchedulerType=sched/backfill
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"

slurmctld -D -i -f "$SLURM_CONF" >"$tmp/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$tmp/slurmd.out" 2>&1 &
pids+=($!)

echo "slurm_test: waiting for node $host ($cpus CPUs, ${mem_mb} MB) to be idle"
state=""
for _ in $(seq 600); do
  state="$(sinfo -h -N -n "$host" -o %T 2>/dev/null || true)"
  [ "$state" = idle ] && break
  sleep 0.1
done
[ "$state" = idle ] || fail "node $host not idle within 60 s (state '${state:-no answer}')"

# wait_jobs ID...: until no listed job is pending, running or completing (timeout 120 s)
wait_jobs() {
  local ids
  ids="$(tr ' ' ',' <<<"$*")"
  for _ in $(seq 1200); do
    [ -z "$(squeue -h -j "$ids" -o %i 2>/dev/null)" ] && return 0
    sleep 0.1
  done
  squeue -j "$ids" >&2
  fail "jobs $ids still queued after 120 s"
}
job_field() { scontrol show job "$1" 2>/dev/null | tr ' ' '\n' | sed -n "s/^$2=//p" | head -n 1; }

# --- 1. an 8-trial sweep: through Slurm (4 shards) and locally; the same summary
cat >"$tmp/eight.yaml" <<SWEEP
name: slurm_eight
base: $repo/tests/sweep/data/base_target.yaml
grid:
  seed: [1, 2, 3, 4, 5, 6, 7, 8]
SWEEP
start=$(date +%s.%N)
ids="$(TELEASSIST="$program" "$repo/scripts/slurm/submit.sh" "$tmp/eight.yaml" "$tmp/slurm_out" 4 2>"$tmp/submit1.log")" ||
  fail "submit.sh exited $?: $(cat "$tmp/submit1.log")"
read -r array_id merge_id <<<"$ids"
echo "slurm_test: array job $array_id, merge job $merge_id"
wait_jobs "$array_id" "$merge_id"
slurm_s=$(echo "$(date +%s.%N) - $start" | bc)
for i in 1 2 3 4; do
  [ "$(job_field "${array_id}_$i" JobState)" = COMPLETED ] ||
    fail "array task $i: $(job_field "${array_id}_$i" JobState) exit $(job_field "${array_id}_$i" ExitCode)"
  ls "$tmp/slurm_out/slurm/shard-$i.$array_id.log" >/dev/null || fail "no log of shard $i"
done
[ "$(job_field "$merge_id" JobState)" = COMPLETED ] || fail "merge job: $(job_field "$merge_id" JobState)"
[ -f "$tmp/slurm_out/summary.csv" ] || fail "the merge job wrote no summary.csv"

start=$(date +%s.%N)
"$program" sweep "$tmp/eight.yaml" --out "$tmp/local_out" --quiet -j "$cpus" >/dev/null
"$program" report "$tmp/local_out" >/dev/null
local_s=$(echo "$(date +%s.%N) - $start" | bc)
# summary.csv holds no wall times (those are in each trial's run.json), so it must match byte for byte
cmp "$tmp/slurm_out/summary.csv" "$tmp/local_out/summary.csv" ||
  fail "summary.csv through Slurm differs from the local one: $(diff "$tmp/slurm_out/summary.csv" "$tmp/local_out/summary.csv" | head)"
rows=$(($(wc -l <"$tmp/slurm_out/summary.csv") - 1))
[ "$rows" -eq 8 ] || fail "summary.csv has $rows rows, expected 8"
echo "slurm_test: 8 trials through Slurm (4 shards + merge) in ${slurm_s} s, locally (-j $cpus) in ${local_s} s; summary.csv identical"

# --- 2. a shard that fails, reported; a resubmission runs only it and completes the sweep
for i in 1 2 3 4; do
  printf 't,x,y,z,qw,qx,qy,qz\n0,0.687,-0.100,-0.035,-0.0994,0.2078,0.8928,0.3871\n1.5,0.70%d,-0.05,0.0,-0.0994,0.2078,0.8928,0.3871\n' "$i" >"$tmp/rec$i.csv"
done
cat >"$tmp/fail.yaml" <<SWEEP
name: slurm_fail
base: $repo/tests/sweep/data/base_target.yaml
set: {operator.kind: recorded}
grid:
  operator.recorded.file: [$tmp/rec1.csv, $tmp/rec2.csv, $tmp/rec3.csv, $tmp/rec4.csv]
SWEEP
mv "$tmp/rec3.csv" "$tmp/rec3.away"  # trial 2 (shard 3 of 4) exits 66 at run time: no such file
failing_id="$("$program" sweep "$tmp/fail.yaml" --dry-run 2>&1 | awk '$1 == 2 {print $2}')"
ids="$(TELEASSIST="$program" "$repo/scripts/slurm/submit.sh" "$tmp/fail.yaml" "$tmp/fail_out" 4 2>"$tmp/submit2.log")" ||
  fail "submit.sh exited $?: $(cat "$tmp/submit2.log")"
read -r array_id merge_id <<<"$ids"
wait_jobs "$array_id" "$merge_id"
for i in 1 2 4; do
  [ "$(job_field "${array_id}_$i" JobState)" = COMPLETED ] || fail "array task $i: $(job_field "${array_id}_$i" JobState)"
done
[ "$(job_field "${array_id}_3" JobState)" = FAILED ] || fail "array task 3: $(job_field "${array_id}_3" JobState), expected FAILED"
# the shard's only failure was a missing input: the sweep exits as its trial did (66)
[ "$(job_field "${array_id}_3" ExitCode)" = 66:0 ] || fail "array task 3 exit $(job_field "${array_id}_3" ExitCode), expected 66:0"
merge_state="$(job_field "$merge_id" JobState)"
[ "$merge_state" = CANCELLED ] || fail "merge job after a failed shard: '$merge_state', expected CANCELLED"
[ ! -e "$tmp/fail_out/summary.csv" ] || fail "a summary.csv was written despite the failed shard"
grep -q "$failing_id" "$tmp/fail_out/slurm/shard-3.$array_id.log" || fail "shard 3's log does not name trial $failing_id"
grep -q "no such file" "$tmp/fail_out/failed/$failing_id.log" || fail "failed/$failing_id.log does not say why"
set +e
report_err="$("$program" report "$tmp/fail_out" 2>&1 >/dev/null)"
report_rc=$?
set -e
[ $report_rc -eq 66 ] || fail "report over the incomplete sweep exited $report_rc, expected 66"
grep -q "$failing_id" <<<"$report_err" || fail "report does not name the missing trial $failing_id: $report_err"
echo "slurm_test: shard 3 failed (exit 66, trial $failing_id), merge job cancelled, report exits 66 naming it"

mv "$tmp/rec3.away" "$tmp/rec3.csv"
before="$(cd "$tmp/fail_out" && find . -path ./slurm -prune -o -path ./failed -prune -o -type f -path './*/run.json' -print | sort | xargs md5sum)"
ids="$(TELEASSIST="$program" "$repo/scripts/slurm/submit.sh" "$tmp/fail.yaml" "$tmp/fail_out" 4 2>"$tmp/submit3.log")" ||
  fail "resubmission exited $?: $(cat "$tmp/submit3.log")"
grep -q "1 of 4 trials to run: array job [0-9]*, shards 3 of 4" "$tmp/submit3.log" ||
  fail "the resubmission did not submit only shard 3: $(cat "$tmp/submit3.log")"
read -r array_id merge_id <<<"$ids"
wait_jobs "$array_id" "$merge_id"
[ "$(job_field "${array_id}_3" JobState)" = COMPLETED ] || fail "resubmitted task 3: $(job_field "${array_id}_3" JobState)"
[ "$(job_field "$merge_id" JobState)" = COMPLETED ] || fail "merge job after the resubmission: $(job_field "$merge_id" JobState)"
rows=$(($(wc -l <"$tmp/fail_out/summary.csv") - 1))
[ "$rows" -eq 4 ] || fail "summary.csv after the resubmission has $rows rows, expected 4"
[ -f "$tmp/fail_out/$failing_id/metrics.json" ] || fail "trial $failing_id not complete after the resubmission"
after="$(cd "$tmp/fail_out" && find . -path ./slurm -prune -o -path ./failed -prune -o -type f -path './*/run.json' -print | sort | xargs md5sum | grep -v "$failing_id")"
[ "$before" = "$after" ] || fail "the resubmission rewrote trials that were complete"
echo "slurm_test: resubmission ran only shard 3 (trial $failing_id), the merge job wrote the 4-trial report"
echo "PASS"
