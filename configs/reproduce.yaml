# The plan of `teleassist reproduce` (docs/FORMATS.md): the paper's experiments (Sec. IV-B) in
# simulation. Paths are relative to this file. The quick default (scripts/run.sh) runs what the
# `quick:` section keeps; `teleassist reproduce --full` runs everything listed here.
modes: [dc, sc, ac, vfc]
tasks:
  - name: target
    demos: demos_target.yaml        # 6 target poses
    train: [1, 2, 3, 4]
    test: [5, 6]
    trial_configs: .                # target_<mode>.yaml: the operator and the mode's options
    # a variant: K, the frames it learns with (all recorded ones unless `frames` names some) and
    # how its trials fuse them (frame_weighting: relevance, the default, or the paper's product)
    models:
      - {name: paper, states: 2, frame_weighting: product}  # the paper's K and product
      - {name: testbed, states: 4}  # the committed models' K (scripts/learn_models.sh says why)
  - name: valve
    demos: demos_valve.yaml         # the paper's 8 initial valve angles
    train: [1, 2, 3, 4, 5, 6]
    test: [7, 8]
    trial_configs: .
    models:
      # the paper's K, its two static frames and its product
      - {name: paper, states: 7, frames: [handle_initial, open], frame_weighting: product}
      # the committed models: the moving handle frame too, relevance-weighted
      - {name: testbed, states: 14}
      # the same model with the paper's product (what the relevance weighting changes)
      - {name: testbed_product, states: 14, frame_weighting: product}
# Table I offline also on the paper's own recordings (data/baxter_valve, BSD-3: README and LICENSE
# there), split as the valve task above; and in simulation, each recording replayed from
# trial_config (the recordings' valve placement, the gripper derived from the path, the arms in
# the path's posture) at each test configuration's frame-1 angle
real_valve_data: {folder: ../data/baxter_valve, states: 7, trial_config: replay_real_demo.yaml}
table2:
  repeats: 5       # initial conditions per operator, task and mode (the paper's 5)
  delay_s: 1.0     # one-way, both links
  time_limit_s: 60
  # the operators (docs/OPERATOR.md): 20 people drawn from the published ranges, each family of them
  # in every mode from every initial condition; without `population`, the mode configs' operator
  population: {size: 20, seed: 1}
  families: [accepting, insisting]
video: {enabled: true, width: 480, height: 360}
quick:
  models: [testbed]
  table1_demonstrations: 2   # per test configuration: the first train and the first test demo
  table2_repeats: 2
  table2_population: 4       # operators of the population
