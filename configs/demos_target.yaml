# Target-reaching demonstrations: 6 target poses on the table (4 train, 2 test).
# Run: teleassist demos configs/demos_target.yaml --out results/demos/target
sample_period_s: 0.1
trial:
  seed: 1
  time_limit_s: 30
configurations:
  - {kind: target, target: {position: [0.72, -0.62, -0.1]}}
  - {kind: target, target: {position: [0.80, -0.55, -0.1]}}
  - {kind: target, target: {position: [0.65, -0.70, -0.1]}}
  - {kind: target, target: {position: [0.75, -0.75, -0.1]}}
  - {kind: target, target: {position: [0.68, -0.58, -0.1]}}
  - {kind: target, target: {position: [0.78, -0.68, -0.1]}}
