#!/usr/bin/env bash
# Fuzzes the readers of user files with libFuzzer under ASan + UBSan (docs/FUZZING.md).
#
#   scripts/fuzz.sh --list                      # the targets
#   scripts/fuzz.sh <target> [seconds]          # fuzz one target (default 600 s)
#   scripts/fuzz.sh <target> --runs 1000000     # ... for a number of executions instead
#   scripts/fuzz.sh --smoke [seconds]           # every target for a few seconds (default 10)
#   scripts/fuzz.sh --keep-going <target> [s]   # go on past findings (libFuzzer -fork=1), collect them
#   scripts/fuzz.sh --merge <target>            # minimise the working corpus into tests/fuzz/corpus/
#
# Without --build it configures and builds preset `fuzz` (clang, build/fuzz) first; `--build DIR`
# uses the fuzzers already built there (ctest's fuzz.<target> tests). The working corpus grows in
# DIR/fuzz-work/<target>/corpus (seeded from the project's files and tests/fuzz/corpus/<target>);
# a crash, leak, timeout or out-of-memory input lands in DIR/fuzz-work/<target>/artifacts/ and the
# exit status is non-zero. Keep each one, after its fix, in tests/fuzz/regressions/<target>/.
# On a shared machine run long campaigns one at a time under `nice -n 10`.
set -euo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
targets=(trial_config sweep recording demonstration frames model urdf stage)

usage() { sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 64; }

build=""
runs=""
keep_going=0
mode=run
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --list) printf '%s\n' "${targets[@]}"; exit 0 ;;
    --smoke) mode=smoke; shift ;;
    --keep-going) keep_going=1; shift ;;
    --merge) mode=merge; shift ;;
    -h|--help) usage ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; usage ;;
    *) args+=("$1"); shift ;;
  esac
done

if [ -z "$build" ]; then
  command -v clang++ >/dev/null 2>&1 || { echo "fuzz.sh: needs clang (scripts/setup.sh installs it)" >&2; exit 69; }
  cd "$src"
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz -j "$(nproc 2>/dev/null || echo 2)"
  build="$src/build/fuzz"
fi
build="$(cd "$build" && pwd)"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$src/tests/testing/lsan.supp:print_suppressions=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"

known() { local t; for t in "${targets[@]}"; do [ "$t" = "$1" ] && return 0; done; return 1; }

# prepare the working folders of one target: seeds and committed corpus copied in
prepare() {
  local t="$1" work="$build/fuzz-work/$1"
  mkdir -p "$work/corpus" "$work/artifacts"
  while IFS= read -r seed; do
    [ -n "$seed" ] && cp -n "$seed" "$work/corpus/seed-$(basename "$(dirname "$seed")")-$(basename "$seed")"
  done < "$build/tests/fuzz/$t.seeds"
  if [ -d "$src/tests/fuzz/corpus/$t" ]; then cp -n "$src/tests/fuzz/corpus/$t"/* "$work/corpus/" 2>/dev/null || true; fi
}

# fuzz one target: $1 name, $2 seconds (0: until --runs or a finding)
fuzz_one() {
  local t="$1" seconds="$2" work="$build/fuzz-work/$1"
  known "$t" || { echo "fuzz.sh: unknown target '$t' (--list)" >&2; exit 64; }
  local exe="$build/tests/fuzz/fuzz_$t"
  [ -x "$exe" ] || { echo "fuzz.sh: $exe not built" >&2; exit 66; }
  prepare "$t"
  local flags=(-timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -reload=0
               "-artifact_prefix=$work/artifacts/")
  [ "$seconds" != 0 ] && flags+=("-max_total_time=$seconds")
  [ -n "$runs" ] && flags+=("-runs=$runs")
  [ "$keep_going" = 1 ] && flags+=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  [ -f "$src/tests/fuzz/dict/$t.dict" ] && flags+=("-dict=$src/tests/fuzz/dict/$t.dict")
  echo "fuzz.sh: $t for ${seconds}s${runs:+ / $runs runs}, corpus $work/corpus, log $work/fuzz.log" >&2
  local rc=0
  (cd "$work" && "$exe" "${flags[@]}" "$work/corpus") >"$work/fuzz.log" 2>&1 || rc=$?
  # the final stats: executions, coverage (cov: edges, ft: features), corpus size
  grep -E '^#[0-9]+.*(DONE|cov:)' "$work/fuzz.log" | tail -1 >&2 || true
  grep -E '^stat::(number_of_executed_units|peak_rss_mb)' "$work/fuzz.log" >&2 || true
  if [ "$rc" -ne 0 ]; then
    echo "fuzz.sh: $t: FINDING (exit $rc); see $work/fuzz.log and $work/artifacts/" >&2
    grep -E 'ERROR|contract broken|SUMMARY|Test unit written' "$work/fuzz.log" | head -5 >&2 || true
  fi
  return "$rc"
}

case "$mode" in
  smoke)
    seconds="${args[0]:-10}"
    failed=0
    for t in "${targets[@]}"; do fuzz_one "$t" "$seconds" || failed=1; done
    exit "$failed" ;;
  merge)
    # keeps the inputs of the working corpus that reach features the seeds and the committed
    # corpus do not (libFuzzer -merge=1 keeps the first folder and adds to it)
    [ ${#args[@]} -eq 1 ] || usage
    t="${args[0]}"; known "$t" || usage
    prepare "$t"
    out="$src/tests/fuzz/corpus/$t"
    tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
    cp "$build/fuzz-work/$t/corpus"/seed-* "$tmp/"
    if [ -d "$out" ]; then cp "$out"/* "$tmp/" 2>/dev/null || true; fi
    "$build/tests/fuzz/fuzz_$t" -merge=1 -rss_limit_mb=2048 -timeout=10 "$tmp" "$build/fuzz-work/$t/corpus" \
      > "$build/fuzz-work/$t/merge.log" 2>&1
    mkdir -p "$out"
    find "$tmp" -maxdepth 1 -type f ! -name 'seed-*' -exec cp -n {} "$out/" \;
    echo "fuzz.sh: $out holds $(ls "$out" | wc -l) inputs" >&2 ;;
  run)
    [ ${#args[@]} -ge 1 ] || usage
    default_seconds=600
    [ -n "$runs" ] && default_seconds=0
    fuzz_one "${args[0]}" "${args[1]:-$default_seconds}" ;;
esac
