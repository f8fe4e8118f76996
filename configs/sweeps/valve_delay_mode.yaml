# Valve task: the one-way delay (both links) x the assistance mode x the operator's seed, 36 trials.
#   teleassist sweep configs/sweeps/valve_delay_mode.yaml --dry-run     # the trials and their IDs
#   teleassist sweep configs/sweeps/valve_delay_mode.yaml               # results/sweeps/valve_delay_mode
#   teleassist report results/sweeps/valve_delay_mode                   # summary.csv, summary.md, plots/
name: valve_delay_mode
base: ../valve_ac.yaml
grid:
  uplink.delay_s+downlink.delay_s: [0.25, 0.5, 1, 2]
  assistance.mode: [dc, sc, ac]
  seed: [1, 2, 3]
