# Direct control's completion time against the one-way delay for 10 operators of the accepting
# population (docs/OPERATOR.md: it grows linearly with the delay, as move and wait predicts), the
# valve from two of the paper's initial angles.
#   teleassist sweep configs/sweeps/population_delay_dc.yaml -j 2
#   teleassist report results/sweeps/population_delay_dc
name: population_delay_dc
base: ../valve_dc.yaml
set: {time_limit_s: 90}
grid:
  uplink.delay_s+downlink.delay_s: [0, 0.5, 1, 2]
  task.valve_angle_deg: [67.5, 180]
  operator.population.member: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
