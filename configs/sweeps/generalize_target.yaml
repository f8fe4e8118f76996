# Target task beyond the demonstrations (issue 19): target positions 5 and 7 cm outside the hull of
# the four training positions (x in [0.65, 0.80], y in [-0.75, -0.55], z = -0.1), in every mode,
# at the one-way delays 0 and 1 s.
#   teleassist sweep configs/sweeps/generalize_target.yaml -j 2
name: generalize_target
base: ../target_dc.yaml
set:
  time_limit_s: 40
  assistance.models: [{task: target, model: ../models/tp_hsmm/target.json, phase_model: ../models/tp_hsmm/target_phase.json}]
grid:
  task.target.position: [[0.58, -0.65, -0.1], [0.87, -0.65, -0.1], [0.72, -0.48, -0.1], [0.72, -0.82, -0.1], [0.60, -0.50, -0.1], [0.85, -0.80, -0.1], [0.72, -0.65, -0.05], [0.72, -0.65, -0.17]]
  uplink.delay_s+downlink.delay_s: [0, 1]
  assistance.mode: [dc, sc, ac, vfc]
