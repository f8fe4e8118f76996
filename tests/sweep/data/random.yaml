# Seeded random samples of the uplink jitter and the operator's speed, crossed with two modes.
name: random
base: base_target.yaml
grid:
  assistance.mode: [dc, sc]
random:
  samples: 3
  seed: 11
  uniform:
    uplink.jitter_s: [0, 0.05]
    operator.scripted.speed_m_s: [0.1, 0.2]
