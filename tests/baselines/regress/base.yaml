# Base trial of the regression baseline (tests/sweep RegressCli, `teleassist regress
# tests/baselines/regress`): the screwdriver-target task under a 0.25 s one-way delay, cut to 2.5 s of
# simulated time so each mode's approach is compared without the whole task's cost.
name: regress
seed: 1
task: {kind: target}
operator:
  kind: scripted
  scripted:
    imprecision: {endpoint_scatter_m: 0.002, tremor_rms_m: 0.0005, speed_variation: 0.1}
uplink: {delay_s: 0.25}
downlink: {delay_s: 0.25}
time_limit_s: 2.5
assistance:
  mode: dc
  models: [{task: target, model: ../../../models/tp_hsmm/target.json, phase_model: ../../../models/tp_hsmm/target_phase.json}]
