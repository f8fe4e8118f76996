# Valve task beyond the demonstrations (issue 19): initial angles across 0-180 deg (a grid that
# avoids the eight trained ones, plus seeded random angles), the valve moved 5 cm, and the one-way
# delays 0, 0.5, 1 and 2 s, in every mode. The scripted operator with the example imprecision.
#   teleassist sweep configs/sweeps/generalize_valve.yaml -j 2
#   teleassist report results/sweeps/generalize_valve
name: generalize_valve
base: ../valve_dc.yaml
set:
  time_limit_s: 90
  assistance.models: [{task: valve, model: ../models/tp_hsmm/valve.json, phase_model: ../models/tp_hsmm/valve_phase.json}]
grid:
  task.valve_angle_deg: [10, 30, 55, 80, 100, 125, 145, 170]
  task.valve.position: [[0.59, -1.085, 0.26], [0.64, -1.085, 0.26], [0.59, -1.035, 0.26], [0.59, -1.085, 0.21]]
  uplink.delay_s+downlink.delay_s: [0, 0.5, 1, 2]
  assistance.mode: [dc, sc, ac, vfc]
