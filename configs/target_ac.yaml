# Screwdriver-target task in mode ac under a 0.5 s one-way delay.
# Run: teleassist trial configs/target_ac.yaml
name: target_ac
seed: 1
task: {kind: target}
operator:
  kind: scripted
  # a person of the accepting population (docs/OPERATOR.md): member 0 of 20; the insisting family
  # (family: insisting) corrects toward its own belief instead; without population: the scripted
  # operator of `teleassist trial --print-defaults`
  population: {seed: 1, size: 20, member: 0, family: accepting}
uplink: {delay_s: 0.5}
downlink: {delay_s: 0.5}

time_limit_s: 40
assistance:
  mode: ac
  models: [{task: target, model: ../models/tp_hsmm/target.json, phase_model: ../models/tp_hsmm/target_phase.json}]
