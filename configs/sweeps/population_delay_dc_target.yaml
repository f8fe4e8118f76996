# As population_delay_dc.yaml for the target task (two of its test positions).
#   teleassist sweep configs/sweeps/population_delay_dc_target.yaml -j 2
name: population_delay_dc_target
base: ../target_dc.yaml
set: {time_limit_s: 60}
grid:
  uplink.delay_s+downlink.delay_s: [0, 0.5, 1, 2]
  task.target.position: [[0.68, -0.58, -0.1], [0.78, -0.68, -0.1]]
  operator.population.member: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
