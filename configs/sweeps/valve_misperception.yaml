# Valve task: the operator's perceived valve angle error x the assistance mode under a 1 s one-way
# delay, 3 seeds each (success rate and completion time against the offset).
#   teleassist sweep configs/sweeps/valve_misperception.yaml && teleassist report results/sweeps/valve_misperception
name: valve_misperception
base: ../valve_ac.yaml
set: {uplink.delay_s: 1, downlink.delay_s: 1}
grid:
  operator.scripted.perception.valve_angle_deg: [0, 15, 30]
  assistance.mode: [dc, sc, ac]
  seed: [1, 2, 3]
