# The operator believes the valve is turned 30 degrees further than it is (the environmental
# difference of the paper's experiments), under a 1 s one-way delay, in direct control. A person of
# the accepting population (docs/OPERATOR.md) strokes to the handle where it believes it is, sees in
# the delayed view that the hand is not there, and corrects by what it sees; with family: insisting
# it grasps where it believes the handle is, misses, and learns only from failed grasps.
name: valve_misperceived
seed: 1
task: {kind: valve, valve_angle_deg: 90}
operator:
  kind: scripted
  scripted:
    perception: {valve_angle_deg: 30}
  population: {seed: 1, size: 20, member: 0, family: accepting}
uplink: {delay_s: 1.0}
downlink: {delay_s: 1.0}
time_limit_s: 90
