# Four short direct-control trials (1.5 s simulated each) for the runner, resume and report tests.
name: quick
base: base_target.yaml
grid:
  seed: [1, 2, 3, 4]
