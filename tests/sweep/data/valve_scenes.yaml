# Valve trials in two scenes (the initial valve angle is composed into the scene), each scene's
# operator grasping the handle by 9 s: worker_cli_test runs them on one worker (the grasp weld lives
# in mjModel, so a trial after a grasp must start from the pristine model) and compares its files
# with those of one process per trial.
name: valve_scenes
base: ../../../configs/valve_dc.yaml
set: {uplink.delay_s: 0, downlink.delay_s: 0, time_limit_s: 9, linger_s: 0}
grid:
  task.valve_angle_deg: [90, 75]
  seed: [1, 2]
