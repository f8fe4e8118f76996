# Screwdriver-target task in direct control under a 0.5 s one-way delay.
# Run: teleassist trial configs/target_dc.yaml
name: target_dc
seed: 1
task: {kind: target}
operator:
  kind: scripted
  scripted:
    imprecision: {endpoint_scatter_m: 0.002, tremor_rms_m: 0.0005, speed_variation: 0.1}
uplink: {delay_s: 0.5}
downlink: {delay_s: 0.5}
assistance: {mode: dc}
time_limit_s: 40
