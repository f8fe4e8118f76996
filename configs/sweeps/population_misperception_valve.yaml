# Issue 20's misperception check over a population: the valve at 90 degrees, believed turned by
# -45 ... +45 degrees, under a 1 s one-way delay, in DC, SC (as configs/valve_sc.yaml: the valve
# rule off, as in every config) and AC, for 10 operators of each behaviour family (docs/OPERATOR.md).
#   teleassist sweep configs/sweeps/population_misperception_valve.yaml -j 2
#   teleassist report results/sweeps/population_misperception_valve
name: population_misperception_valve
base: ../valve_ac.yaml
set: {uplink.delay_s: 1, downlink.delay_s: 1}
grid:
  operator.scripted.perception.valve_angle_deg: [-45, -30, -15, 15, 30, 45]
  assistance.mode: [dc, sc, ac]
  operator.population.family: [accepting, insisting]
  operator.population.member: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
