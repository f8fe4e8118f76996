# Target task: the operator believes the target 5 cm off (along x, along y) under a 1 s one-way
# delay, in DC, SC and AC, 3 seeds each (member 0 of the accepting population, as target_ac.yaml).
#   teleassist sweep configs/sweeps/target_misperception.yaml && teleassist report results/sweeps/target_misperception
name: target_misperception
base: ../target_ac.yaml
set: {uplink.delay_s: 1, downlink.delay_s: 1}
grid:
  operator.scripted.perception.target_position: [[0.05, 0, 0], [0, 0.05, 0]]
  assistance.mode: [dc, sc, ac]
  seed: [1, 2, 3]
