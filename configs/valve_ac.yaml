# Valve task in mode ac: the scripted operator grasps the handle and turns the valve open
# under a 0.5 s one-way delay (1 s round trip). Run: teleassist trial configs/valve_ac.yaml
name: valve_ac
seed: 1
task: {kind: valve, valve_angle_deg: 90, open_angle_deg: 0}
operator:
  kind: scripted
  # a person of the accepting population (docs/OPERATOR.md): member 0 of 20; the insisting family
  # (family: insisting) corrects toward its own belief instead; without population: the scripted
  # operator of `teleassist trial --print-defaults`
  population: {seed: 1, size: 20, member: 0, family: accepting}
uplink: {delay_s: 0.5, send_rate_hz: 100}
downlink: {delay_s: 0.5, send_rate_hz: 100}
time_limit_s: 60
assistance:
  mode: ac
  models: [{task: valve, model: ../models/tp_hsmm/valve.json, phase_model: ../models/tp_hsmm/valve_phase.json}]
