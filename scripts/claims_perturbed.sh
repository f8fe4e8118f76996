#!/usr/bin/env bash
# Shows that the claims of configs/claims.yaml can fail (issue 20 item 5): runs the quick plan's
# check on perturbed inputs and lists which claims each perturbation fails. Every claim of the
# quick plan must fail under at least one of them; the script exits 1 otherwise.
#
#   off        every assisted mode's trial config switched to direct control (assistance.mode: dc),
#              and the real Baxter recordings' test pair (7, 8) replaced by copies of training
#              recordings 1 and 2
#   ac_is_sc   AC's trial configs run shared control instead
#   insisting  the claims' sweeps with the insisting family of operators (they correct toward
#              their own belief instead of accepting what they see)
#   dc_misperceives  direct control's operator believes the valve 30 deg and the target 5 cm off
#   sc_is_vfc  SC's trial configs run the virtual fixture instead
#   sc_fast_dc_slow  both of the above
#   assist_slowed    the claims' sweeps with the assistance's acceleration bound at 0.3 m/s²
#   BUILDS     perturbed builds, `BUILDS="name=/path/to/teleassist ..."`: the unperturbed configs
#              checked by another program (docs/RESULTS.md, "Claims", says which were used: e.g.
#              delay lines that ignore the configured delay, for the claims about delay)
#
# Usage: [BUILDS=...] scripts/claims_perturbed.sh [OUT]   (after building teleassist; OUT default
# /tmp/teleassist_claims_perturbed). Each run is a quick check (some 2-3 min on 2 cores).
set -uo pipefail
cd "$(dirname "$0")/.."
src="$(pwd)"
program="${TELEASSIST:-$src/build/release/src/apps/teleassist}"
out="${1:-/tmp/teleassist_claims_perturbed}"
jobs="${JOBS:-2}"
mkdir -p "$out"
# ONLY="name ...": run only these perturbations (the others' earlier results in OUT still count)
want() { [ -z "${ONLY:-}" ] || [[ " $ONLY " == *" $1 "* ]]; }

# a copy of configs/ whose relative paths (../models, ../data) still resolve
copy_configs() {
  local dir="$out/$1"
  rm -rf "$dir"
  mkdir -p "$dir"
  cp -r "$src/configs" "$dir/configs"
  ln -s "$src/models" "$dir/models"
  ln -s "$src/data" "$dir/data"
  echo "$dir/configs"
}

# runs the quick check of a perturbed copy; prints the ids of the claims that failed
check() {
  local name="$1" configs="$2"
  echo "claims_perturbed: $name: reproduce --check (quick) in $out/$name/run" >&2
  nice -n 10 "$program" reproduce "$configs/reproduce.yaml" --no-videos --check --quiet \
    -j "$jobs" --out "$out/$name/run" >"$out/$name/check.log" 2>&1
  local code=$?
  echo "claims_perturbed: $name: exit $code" >&2
  grep '^FAIL ' "$out/$name/check.log" | sed 's/^FAIL \([^:]*\):.*/\1/' | tee "$out/$name/failed"
}

# off: sc, ac, vfc as direct control; the real recordings are the run's own demonstrations
if want off; then
c="$(copy_configs off)"
for f in "$c"/{target,valve}_{sc,ac,vfc}.yaml; do
  sed -i 's/^  mode: \(sc\|ac\|vfc\)$/  mode: dc/' "$f"
done
# the real recordings' test pair (7, 8) replaced by copies of training recordings 1 and 2
real="$out/off/baxter_valve"
mkdir -p "$real"
cp "$src"/data/baxter_valve/demo_{1,2,3,4,5,6}.csv "$real/"
cp "$real/demo_1.csv" "$real/demo_7.csv"
cp "$real/demo_2.csv" "$real/demo_8.csv"
awk -F, 'NR == 1 || $1 <= 6 { print } NR > 1 && ($1 == 1 || $1 == 2) { r[++n] = $0 }
         END { for (i = 1; i <= n; ++i) { split(r[i], f, ","); f[1] += 6; line = f[1];
               for (k = 2; k <= 9; ++k) line = line "," f[k]; print line } }' \
  "$src/data/baxter_valve/frames.csv" > "$real/frames.csv"
sed -i "s|^real_valve_data: {folder: ../data/baxter_valve,|real_valve_data: {folder: $real,|" \
  "$c/reproduce.yaml"
check off "$c" >/dev/null
fi

# ac_is_sc: AC's configs run shared control
if want ac_is_sc; then
c="$(copy_configs ac_is_sc)"
sed -i 's/^  mode: ac$/  mode: sc/' "$c/target_ac.yaml" "$c/valve_ac.yaml"
check ac_is_sc "$c" >/dev/null
fi

# insisting: the claims' sweeps with the insisting family
if want insisting; then
c="$(copy_configs insisting)"
for f in "$c"/sweeps/*.yaml; do
  if grep -q '^set: {' "$f"; then
    sed -i 's/^set: {/set: {operator.population.family: insisting, /' "$f"
  else
    sed -i 's/^grid:$/set: {operator.population.family: insisting}\ngrid:/' "$f"
  fi
done
check insisting "$c" >/dev/null
fi

# dc_misperceives: direct control's operator believes the valve 30 deg and the target 5 cm (x) off
if want dc_misperceives; then
c="$(copy_configs dc_misperceives)"
sed -i 's/^  population: \(.*\)$/  population: \1\n  scripted: {perception: {valve_angle_deg: 30}}/' "$c/valve_dc.yaml"
sed -i 's/^  population: \(.*\)$/  population: \1\n  scripted: {perception: {target_position: [0.05, 0, 0]}}/' "$c/target_dc.yaml"
check dc_misperceives "$c" >/dev/null
fi

# sc_is_vfc: SC's configs run the virtual fixture
if want sc_is_vfc; then
c="$(copy_configs sc_is_vfc)"
sed -i 's/^  mode: sc$/  mode: vfc/' "$c/target_sc.yaml" "$c/valve_sc.yaml"
check sc_is_vfc "$c" >/dev/null
fi

# sc_fast_dc_slow: both of the above (SC run as the fixture, DC's operator misperceiving)
if want sc_fast_dc_slow; then
c="$(copy_configs sc_fast_dc_slow)"
sed -i 's/^  population: \(.*\)$/  population: \1\n  scripted: {perception: {valve_angle_deg: 30}}/' "$c/valve_dc.yaml"
sed -i 's/^  population: \(.*\)$/  population: \1\n  scripted: {perception: {target_position: [0.05, 0, 0]}}/' "$c/target_dc.yaml"
sed -i 's/^  mode: sc$/  mode: vfc/' "$c/target_sc.yaml" "$c/valve_sc.yaml"
check sc_fast_dc_slow "$c" >/dev/null
fi

# assist_slowed: the claims' sweeps with the assistance's acceleration bound at 0.3 m/s² (SC and
# VFC slowed, AC failing; direct control passes the operator's pose and is unchanged)
if want assist_slowed; then
c="$(copy_configs assist_slowed)"
for f in "$c"/sweeps/*.yaml; do
  if grep -q '^set: {' "$f"; then
    sed -i 's/^set: {/set: {assistance.max_acceleration.linear_m_s2: 0.3, /' "$f"
  else
    sed -i 's/^grid:$/set: {assistance.max_acceleration.linear_m_s2: 0.3}\ngrid:/' "$f"
  fi
done
check assist_slowed "$c" >/dev/null
fi

# builds perturbed by hand (BUILDS="name=/path/to/teleassist ..."): the unperturbed configs run
# by another program, e.g. one whose delay lines ignore the configured delay
for b in ${BUILDS:-}; do
  name="${b%%=*}"
  want "$name" || continue
  c="$(copy_configs "$name")"
  program="${b#*=}" check "$name" "$c" >/dev/null
done

# every quick claim must have failed somewhere
all="$(grep -h '^  - id: ' "$src/configs/claims.yaml" | sed 's/^  - id: //')"
status=0
printf '\n%-55s %s\n' "claim" "failed under"
for id in $all; do
  under=""
  for f in "$out"/*/failed; do
    p="$(basename "$(dirname "$f")")"
    if grep -qx "$id" "$f"; then under="$under $p"; fi
  done
  if [ -z "$under" ]; then
    if ! grep -qh "^$id,skip," "$out"/*/run/claims.csv 2>/dev/null; then
      under=" (none: NOT SHOWN TO FAIL)"
      status=1
    else
      under=" (not a claim of the quick plan)"
    fi
  fi
  printf '%-55s%s\n' "$id" "$under"
done
exit $status
