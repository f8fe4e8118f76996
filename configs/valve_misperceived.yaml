# The operator believes the valve is turned 30 degrees further than it is (the environmental
# difference of the paper's experiments), under a 1 s one-way delay, in direct control: the first
# reach misses the handle by 9 cm and the operator corrects from the delayed view.
name: valve_misperceived
seed: 1
task: {kind: valve, valve_angle_deg: 90}
operator:
  kind: scripted
  scripted:
    perception: {valve_angle_deg: 30}
uplink: {delay_s: 1.0}
downlink: {delay_s: 1.0}
time_limit_s: 90
