# Replays a real Baxter valve demonstration (data/baxter_valve, the authors' recordings, BSD-3) as
# the operator's hand path, through the master arm and a lossy, jittery link, where it was
# recorded: the valve at the recordings' placement (axis at y = -1.145 m, the stage's own; trials
# default to 6 cm nearer) and at demonstration 1's initial angle (its frames.csv frame 1 gives
# 178.87 degrees: experiments::ValveAngleToward). The recordings have no gripper column: the gripper
# closes where the hand comes to rest at the handle and opens where it leaves the open pose
# (`gripper: derive`, docs/FORMATS.md). Both arms start in the posture the path implies and the
# remote tracker's null-space posture follows it (`posture: path`): with the configured start
# posture the wrist twist w2 runs into its limit mid-turn (docs/ARCHITECTURE.md, "Valve
# placement"). The grasp tolerance is 3 cm: the recorded grasp points lie up to 2.2 cm from the
# stage's knob (radii 0.173-0.190 m against its 0.175 m), and the real gripper took all eight.
name: replay_real_demo
task:
  kind: valve
  valve_angle_deg: 178.87
  valve: {position: [0.59, -1.145, 0.26]}
  grasp_tolerance_m: 0.03
operator:
  kind: recorded
  recorded: {file: ../data/baxter_valve/demo_1.csv, start_s: 1.0, gripper: derive, posture: path}
uplink: {delay_s: 0.2, jitter_s: 0.02, loss: 0.05}
downlink: {delay_s: 0.2}
time_limit_s: 22
