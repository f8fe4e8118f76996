# A fixed sweep whose expansion order and IDs sweep_test checks (golden values).
name: golden
base: base_target.yaml
set: {linger_s: 0}
grid:
  uplink.delay_s+downlink.delay_s: [0.25, 0.5]
  assistance.mode: [dc, sc, ac]
  seed: [1, 2]
