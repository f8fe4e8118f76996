# Every assistance mode with two seeds (1.5 s simulated each): worker_cli_test runs them all on
# one worker and compares its files with those of one process per trial.
name: modes
base: base_target.yaml
grid:
  assistance.mode: [dc, sc, ac, vfc, blend]
  seed: [1, 2]
