# Valve demonstrations like the paper's: 8 initial valve angles (the first 6 for training, the last 2
# for testing); the scripted operator opens the valve from all 8 (tests/experiments/trial_test.cpp).
# Run: teleassist demos configs/demos_valve.yaml --out results/demos/valve
sample_period_s: 0.1
# the task frames recorded: the handle at the initial angle and at the open angle (the paper's two
# static frames, frames.csv) and the handle as it turns with the valve (a moving frame: a pose per
# sample, frames_moving.csv); learn with --frame-names handle_initial,handle,open
frames: [handle_initial, handle, open]
trial:
  seed: 1
  time_limit_s: 50
  operator:
    scripted:
      imprecision: {endpoint_scatter_m: 0.002, tremor_rms_m: 0.0005, speed_variation: 0.1}
configurations:
  - {kind: valve, valve_angle_deg: 180}
  - {kind: valve, valve_angle_deg: 135}
  - {kind: valve, valve_angle_deg: 90}
  - {kind: valve, valve_angle_deg: 45}
  - {kind: valve, valve_angle_deg: 157.5}
  - {kind: valve, valve_angle_deg: 112.5}
  - {kind: valve, valve_angle_deg: 67.5}
  - {kind: valve, valve_angle_deg: 22.5}
