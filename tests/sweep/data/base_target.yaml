# Base trial config of the sweep tests: the screwdriver-target task, cut short (1.5 s simulated).
name: sweep_test
seed: 1
task: {kind: target}
operator:
  kind: scripted
  scripted:
    imprecision: {endpoint_scatter_m: 0.002, tremor_rms_m: 0.0005, speed_variation: 0.1}
uplink: {delay_s: 0.25}
downlink: {delay_s: 0.25}
time_limit_s: 1.5
assistance:
  mode: dc
  models: [{task: target, model: ../../../models/tp_hsmm/target.json, phase_model: ../../../models/tp_hsmm/target_phase.json}]
