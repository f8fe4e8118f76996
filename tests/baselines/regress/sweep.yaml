# The regression baseline: two seeds per assistance mode (8 trials of 2.5 s simulated).
# `teleassist regress tests/baselines/regress` compares a rerun with metrics.csv and trajectories/;
# `--update` rewrites them (after an intended change of behaviour).
name: regress
base: base.yaml
grid:
  assistance.mode: [dc, sc, ac, vfc]
  seed: [1, 2]
