# Four direct-control trials of 8 s simulated (about 0.5 s of wall time each): long enough to
# interrupt one mid-trial in the interruption and SIGKILL tests.
name: slow
base: base_target.yaml
set: {time_limit_s: 8}
grid:
  seed: [1, 2, 3, 4]
