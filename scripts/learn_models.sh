#!/usr/bin/env bash
# Regenerates the task models in models/tp_hsmm/ that the assistance configs use: demonstrations
# recorded in simulation by the scripted operator (teleassist demos), then teleassist learn on the
# training set (valve: demos 1-6 of the paper's 8 angles; target: 1-4 of 6), as the paper splits
# them. Run after a change to the operator, the robot or the controllers that changes the
# demonstrations; the models are small (tens of kB) and deterministic for a given build.
# Usage: scripts/learn_models.sh [path/to/teleassist]
set -euo pipefail
cd "$(dirname "$0")/.."
t="${1:-build/release/src/apps/teleassist}"
if [[ ! -x "$t" ]]; then
  echo "learn_models: $t not found; build first (cmake --preset release && cmake --build --preset release --target teleassist)" >&2
  exit 66
fi
# a fixed place (git-ignored), so the model files name the same data files on every run
work=results/model_demos
rm -rf "$work"
"$t" demos configs/demos_valve.yaml --out "$work/valve" --quiet
"$t" demos configs/demos_target.yaml --out "$work/target" --quiet
valve=("$work"/valve/demo_{1,2,3,4,5,6}.csv)
target=("$work"/target/demo_{1,2,3,4}.csv)
mkdir -p models/tp_hsmm
# More states than the paper's (valve 7, target 2): the simulated demonstrations start from the
# robot's rest pose, 0.9 m from the valve, so the approach takes states of its own; with K = 7 the
# valve turn keeps one or two states (the grasped hand, pulled straight at the open pose, stalls
# the hinge in autonomous control at 36° from open) and with K = 2 or 3 the target's last state
# averages the approach pose and the insertion (the tip stops 5.6 cm short). Measured in
# docs/PERFORMANCE.md's assistance section.
# The valve models have three task frames (configs/demos_valve.yaml): the handle at the initial
# and at the open angle (the paper's) and the handle as it turns with the valve (a moving frame).
valve_frames=(--frame-names handle_initial,handle,open)
"$t" learn --demos "${valve[@]}" --frames "$work/valve/frames.csv" "${valve_frames[@]}" \
  --states 14 --quiet --out models/tp_hsmm/valve.json
"$t" learn --demos "${valve[@]}" --frames "$work/valve/frames.csv" "${valve_frames[@]}" \
  --states 14 --phase --quiet --out models/tp_hsmm/valve_phase.json
# the paper's variant: its two static frames (the handle at the initial angle and at the open one)
paper_frames=("${valve_frames[@]}" --use-frames handle_initial,open)
"$t" learn --demos "${valve[@]}" --frames "$work/valve/frames.csv" "${paper_frames[@]}" \
  --states 14 --quiet --out models/tp_hsmm/valve_paper.json
"$t" learn --demos "${valve[@]}" --frames "$work/valve/frames.csv" "${paper_frames[@]}" \
  --states 14 --phase --quiet --out models/tp_hsmm/valve_paper_phase.json
"$t" learn --demos "${target[@]}" --frames "$work/target/frames.csv" --frame-names target \
  --states 4 --quiet --out models/tp_hsmm/target.json
"$t" learn --demos "${target[@]}" --frames "$work/target/frames.csv" --frame-names target \
  --states 4 --phase --quiet --out models/tp_hsmm/target_phase.json
echo "learn_models: wrote models/tp_hsmm/{valve,valve_phase,valve_paper,valve_paper_phase,target,target_phase}.json" >&2
