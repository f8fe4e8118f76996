# Issue 20's misperception check over a population: the target believed 3.5 or 7 cm off along each
# axis, in both directions, under a 1 s one-way delay, in DC, SC and AC, for 10 operators of each
# behaviour family (docs/OPERATOR.md).
#   teleassist sweep configs/sweeps/population_misperception_target.yaml -j 2
#   teleassist report results/sweeps/population_misperception_target
name: population_misperception_target
base: ../target_ac.yaml
set: {uplink.delay_s: 1, downlink.delay_s: 1}
grid:
  operator.scripted.perception.target_position:
    - [0.07, 0, 0]
    - [-0.07, 0, 0]
    - [0, 0.07, 0]
    - [0, -0.07, 0]
    - [0, 0, 0.07]
    - [0, 0, -0.07]
    - [0.035, 0, 0]
    - [-0.035, 0, 0]
    - [0, 0.035, 0]
    - [0, -0.035, 0]
    - [0, 0, 0.035]
    - [0, 0, -0.035]
  assistance.mode: [dc, sc, ac]
  operator.population.family: [accepting, insisting]
  operator.population.member: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
