# Screwdriver-target task in mode vfc under a 0.5 s one-way delay.
# Run: teleassist trial configs/target_vfc.yaml
name: target_vfc
seed: 1
task: {kind: target}
operator:
  kind: scripted
  scripted:
    imprecision: {endpoint_scatter_m: 0.002, tremor_rms_m: 0.0005, speed_variation: 0.1}
uplink: {delay_s: 0.5}
downlink: {delay_s: 0.5}

time_limit_s: 40
assistance:
  mode: vfc
  models: [{task: target, model: ../models/tp_hsmm/target.json, phase_model: ../models/tp_hsmm/target_phase.json}]
