# Every result docs/RESULTS.md states, as a claim judged on its 95 % interval (docs/FORMATS.md,
# "Claims"): `teleassist reproduce --check` (quick plan) or `teleassist reproduce --full --check`
# runs the plan and the sweeps below, then every claim of that plan; a failed claim exits 3.
# A claim that fails after a change is a result that changed: correct docs/RESULTS.md with the
# measured number (claims.md lists them) and the claim with it, never the operator or a threshold.
sweeps:
  - {name: valve_delay_mode, file: sweeps/valve_delay_mode.yaml}
  - {name: valve_misperception, file: sweeps/valve_misperception.yaml}
  - {name: target_misperception, file: sweeps/target_misperception.yaml}
  - name: population_delay_dc
    file: sweeps/population_delay_dc.yaml
    replicate_keys: [operator.population.member, task.valve_angle_deg]
  - name: population_delay_dc_target
    file: sweeps/population_delay_dc_target.yaml
    replicate_keys: [operator.population.member, task.target.position]
  - name: population_misperception_valve
    file: sweeps/population_misperception_valve.yaml
    replicate_keys: [operator.population.member, operator.scripted.perception.valve_angle_deg]
  - name: population_misperception_target
    file: sweeps/population_misperception_target.yaml
    replicate_keys: [operator.population.member, operator.scripted.perception.target_position]
claims:
  # ---- Table I (RESULTS.md, "Table I") ----------------------------------------------------------
  - id: table1.valve.sc_below_dc
    says: Table I, valve, simulation (testbed model) - SC's error below DC's
    doc: RESULTS.md, Table I, Holds
    table: table1
    where: {protocol: simulation, task: valve, model: testbed, mode: sc, set: test}
    statistic: ratio_to_dc
    below: 1
  - id: table1.target.sc_below_dc
    says: Table I, target, simulation (testbed model) - SC's error below DC's
    doc: RESULTS.md, Table I, Holds
    table: table1
    where: {protocol: simulation, task: target, model: testbed, mode: sc, set: test}
    statistic: ratio_to_dc
    below: 1
  - id: table1.target.ac_below_dc
    says: Table I, target, simulation (testbed model) - AC's error below DC's
    doc: RESULTS.md, Table I, Holds
    table: table1
    where: {protocol: simulation, task: target, model: testbed, mode: ac, set: test}
    statistic: ratio_to_dc
    below: 1
  # RESULTS.md's Table I said "AC on the valve in simulation is not below DC" (1.07); the full
  # protocol now measures 0.60 [0.41, 0.97] (RESULTS.md, "Claims", superseded statements)
  - id: table1.valve.ac_below_dc
    says: Table I, valve, simulation (testbed model, 16 pairs) - AC's error below DC's
    doc: RESULTS.md, Claims, superseded statements (Table I said not below)
    table: table1
    where: {protocol: simulation, task: valve, model: testbed, mode: ac, set: test}
    statistic: ratio_to_dc
    below: 1
    plans: [full]
  - id: table1.valve.vfc_below_dc
    says: Table I, valve, simulation (testbed model) - VFC's error below DC's, unlike the paper's 1.6
    doc: RESULTS.md, Table I, "VFC below DC"
    table: table1
    where: {protocol: simulation, task: valve, model: testbed, mode: vfc, set: test}
    statistic: ratio_to_dc
    below: 1
  - id: table1.target.vfc_below_dc
    says: Table I, target, simulation (testbed model) - VFC's error below DC's
    doc: RESULTS.md, Table I, "VFC below DC"
    table: table1
    where: {protocol: simulation, task: target, model: testbed, mode: vfc, set: test}
    statistic: ratio_to_dc
    below: 1
  - id: table1.valve.vfc_phase_runs_back
    says: Table I, valve, simulation - VFC's phase runs backwards, as the paper reports
    doc: RESULTS.md, Table I, "The phase running backwards"
    table: table1
    where: {protocol: simulation, task: valve, model: testbed, mode: vfc, set: test}
    statistic: vf_phase_back_mean
    above: 0
  - id: table1.real.offline.sc_above_dc
    says: Table I offline on the real Baxter recordings (K = 7, product) - SC above DC
    doc: RESULTS.md, Table I, "Real Baxter recordings, offline"
    table: table1
    where: {protocol: offline_real, task: valve, model: paper, mode: sc, set: test}
    statistic: ratio_to_dc
    above: 1
  - id: table1.real.offline.ac_above_dc
    says: Table I offline on the real Baxter recordings (K = 7, product) - AC above DC
    doc: RESULTS.md, Table I, "Real Baxter recordings, offline"
    table: table1
    where: {protocol: offline_real, task: valve, model: paper, mode: ac, set: test}
    statistic: ratio_to_dc
    above: 1
  - id: table1.real.offline.vfc_above_dc
    says: Table I offline on the real Baxter recordings (K = 7, product) - VFC above DC
    doc: RESULTS.md, Table I, "Real Baxter recordings, offline"
    table: table1
    where: {protocol: offline_real, task: valve, model: paper, mode: vfc, set: test}
    statistic: ratio_to_dc
    above: 1
  - id: table1.real.offline.base_frame.sc_above_dc
    says: Table I offline on the real recordings with the robot's base as a third frame (relevance) - SC still above DC
    doc: RESULTS.md, Beyond the demonstrations, "Where the real recordings' error is"
    table: table1
    where: {protocol: offline_real, task: valve, model: base_relevance, mode: sc, set: test}
    statistic: ratio_to_dc
    above: 1
  - id: table1.real.offline.base_frame.ac_above_dc
    says: Table I offline on the real recordings with the robot's base as a third frame (relevance) - AC still above DC
    doc: RESULTS.md, Beyond the demonstrations, "Where the real recordings' error is"
    table: table1
    where: {protocol: offline_real, task: valve, model: base_relevance, mode: ac, set: test}
    statistic: ratio_to_dc
    above: 1
  # ---- the real recordings in simulation (RESULTS.md, "The real Baxter recordings in simulation")
  - id: table1.real.simulation.sc_above_dc
    says: Table I in simulation on the real recordings (16 pairs) - SC above DC
    doc: RESULTS.md, real recordings in simulation, "SC and AC are above DC here"
    table: table1
    where: {protocol: simulation_real, task: valve, model: paper, mode: sc, set: test}
    statistic: ratio_to_dc
    above: 1
    plans: [full]
  - id: table1.real.simulation.ac_above_dc
    says: Table I in simulation on the real recordings - AC above DC
    doc: RESULTS.md, real recordings in simulation, "SC and AC are above DC here"
    table: table1
    where: {protocol: simulation_real, task: valve, model: paper, mode: ac, set: test}
    statistic: ratio_to_dc
    above: 1
  - id: table1.real.simulation.vfc_below_dc
    says: Table I in simulation on the real recordings - VFC below DC (follows DC)
    doc: RESULTS.md, real recordings in simulation, table
    table: table1
    where: {protocol: simulation_real, task: valve, model: paper, mode: vfc, set: test}
    statistic: ratio_to_dc
    below: 1
  # ---- Table II over a population (RESULTS.md, "Table II") ------------------------------------
  - id: table2.valve.accepting.ac_faster
    says: Table II, valve, accepting operators - AC faster than DC
    doc: RESULTS.md, Table II
    table: table2
    where: {task: valve, family: accepting, model: testbed, mode: ac}
    statistic: ratio_to_dc
    below: 1
  - id: table2.valve.insisting.ac_faster
    says: Table II, valve, insisting operators - AC faster than DC
    doc: RESULTS.md, Table II
    table: table2
    where: {task: valve, family: insisting, model: testbed, mode: ac}
    statistic: ratio_to_dc
    below: 1
  - id: table2.valve.accepting.sc_not_faster
    says: Table II, valve, accepting operators - SC not faster than DC
    doc: RESULTS.md, Table II
    table: table2
    where: {task: valve, family: accepting, model: testbed, mode: sc}
    statistic: ratio_to_dc
    not_below: 1
  - id: table2.valve.accepting.sc_slower
    says: Table II, valve, accepting operators - SC slower than DC (its turn follows the model)
    doc: RESULTS.md, Table II
    table: table2
    where: {task: valve, family: accepting, model: testbed, mode: sc}
    statistic: ratio_to_dc
    above: 1
    plans: [full]
  - id: table2.valve.insisting.sc_slower
    says: Table II, valve, insisting operators - SC slower than DC
    doc: RESULTS.md, Table II
    table: table2
    where: {task: valve, family: insisting, model: testbed, mode: sc}
    statistic: ratio_to_dc
    above: 1
  - id: table2.valve.accepting.vfc_not_faster
    says: Table II, valve, accepting operators - VFC not faster than DC
    doc: RESULTS.md, Table II
    table: table2
    where: {task: valve, family: accepting, model: testbed, mode: vfc}
    statistic: ratio_to_dc
    not_below: 1
  - id: table2.valve.insisting.vfc_faster
    says: Table II, valve, insisting operators - VFC faster than DC
    doc: RESULTS.md, Table II
    table: table2
    where: {task: valve, family: insisting, model: testbed, mode: vfc}
    statistic: ratio_to_dc
    below: 1
    plans: [full]
  - id: table2.target.accepting.sc_not_faster
    says: Table II, target, accepting operators - SC not faster than DC
    doc: RESULTS.md, Table II
    table: table2
    where: {task: target, family: accepting, model: testbed, mode: sc}
    statistic: ratio_to_dc
    not_below: 1
  - id: table2.target.insisting.sc_slower
    says: Table II, target, insisting operators - SC slower than DC
    doc: RESULTS.md, Table II
    table: table2
    where: {task: target, family: insisting, model: testbed, mode: sc}
    statistic: ratio_to_dc
    above: 1
  - id: table2.target.accepting.ac_not_faster
    says: Table II, target, accepting operators - AC not faster than DC
    doc: RESULTS.md, Table II
    table: table2
    where: {task: target, family: accepting, model: testbed, mode: ac}
    statistic: ratio_to_dc
    not_below: 1
  - id: table2.target.ac_fails_sometimes
    says: Table II, target - AC fails from some initial conditions (success below 95 %)
    doc: RESULTS.md, Table II
    table: table2
    where: {task: target, family: accepting, model: testbed, mode: ac}
    statistic: success_rate
    below: 0.95
  - id: table2.target.insisting.ac_faster
    says: Table II, target, insisting operators - AC faster than DC
    doc: RESULTS.md, Table II
    table: table2
    where: {task: target, family: insisting, model: testbed, mode: ac}
    statistic: ratio_to_dc
    below: 1
    plans: [full]
  - id: table2.target.accepting.vfc_faster
    says: Table II, target, accepting operators - VFC faster than DC
    doc: RESULTS.md, Table II
    table: table2
    where: {task: target, family: accepting, model: testbed, mode: vfc}
    statistic: ratio_to_dc
    below: 1
    plans: [full]
  - id: table2.target.insisting.vfc_faster
    says: Table II, target, insisting operators - VFC faster than DC
    doc: RESULTS.md, Table II
    table: table2
    where: {task: target, family: insisting, model: testbed, mode: vfc}
    statistic: ratio_to_dc
    below: 1
    plans: [full]
  - id: table2.valve.paper_model.sc_fails
    says: Table II, valve, the paper's K = 7 with its two frames and the product - SC fails (success below 10 %)
    doc: RESULTS.md, Table II
    table: table2
    where: {task: valve, family: accepting, model: paper, mode: sc}
    statistic: success_rate
    below: 0.1
    plans: [full]
  - id: table2.valve.paper_model.ac_fails
    says: Table II, valve, the paper's K = 7 with its two frames and the product - AC fails (success below 10 %)
    doc: RESULTS.md, Table II
    table: table2
    where: {task: valve, family: accepting, model: paper, mode: ac}
    statistic: success_rate
    below: 0.1
    plans: [full]
  - id: table2.target.paper_model.ac_fails
    says: Table II, target, the paper's K = 2 - AC fails (success below 10 %)
    doc: RESULTS.md, Table II
    table: table2
    where: {task: target, family: accepting, model: paper, mode: ac}
    statistic: success_rate
    below: 0.1
    plans: [full]
  - id: table2.target.paper_model.sc_slower
    says: Table II, target, the paper's K = 2 - SC slower than DC
    doc: RESULTS.md, Table II
    table: table2
    where: {task: target, family: accepting, model: paper, mode: sc}
    statistic: ratio_to_dc
    above: 1
    plans: [full]
  # ---- delay (RESULTS.md, "Delay and misperception"; sweeps/valve_delay_mode.yaml) -----------
  - id: delay.ac_lead_grows.0.25_to_0.5
    says: valve, member 0 - AC's ratio to DC lower at 0.5 s than at 0.25 s (its lead grows with the delay)
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_delay_mode
    where: {uplink.delay_s: 0.5, assistance.mode: ac}
    statistic: time_ratio_to_dc
    below_row: {where: {uplink.delay_s: 0.25, assistance.mode: ac}}
  - id: delay.dc_grows.0.25_to_0.5
    says: valve, member 0 - DC slower at 0.5 s than at 0.25 s
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_delay_mode
    where: {uplink.delay_s: 0.5, assistance.mode: dc}
    statistic: time_mean_s
    above_row: {where: {uplink.delay_s: 0.25, assistance.mode: dc}}
  - id: delay.ac_lead_grows.0.5_to_1
    says: valve, member 0 - AC's ratio to DC lower at 1 s than at 0.5 s (its lead grows with the delay)
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_delay_mode
    where: {uplink.delay_s: 1, assistance.mode: ac}
    statistic: time_ratio_to_dc
    below_row: {where: {uplink.delay_s: 0.5, assistance.mode: ac}}
  - id: delay.dc_grows.0.5_to_1
    says: valve, member 0 - DC slower at 1 s than at 0.5 s
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_delay_mode
    where: {uplink.delay_s: 1, assistance.mode: dc}
    statistic: time_mean_s
    above_row: {where: {uplink.delay_s: 0.5, assistance.mode: dc}}
  - id: delay.ac_lead_grows.1_to_2
    says: valve, member 0 - AC's ratio to DC lower at 2 s than at 1 s (its lead grows with the delay)
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_delay_mode
    where: {uplink.delay_s: 2, assistance.mode: ac}
    statistic: time_ratio_to_dc
    below_row: {where: {uplink.delay_s: 1, assistance.mode: ac}}
  - id: delay.dc_grows.1_to_2
    says: valve, member 0 - DC slower at 2 s than at 1 s
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_delay_mode
    where: {uplink.delay_s: 2, assistance.mode: dc}
    statistic: time_mean_s
    above_row: {where: {uplink.delay_s: 1, assistance.mode: dc}}
  - id: delay.ac_slower_at_0.25
    says: valve, member 0 - AC slower than DC at 0.25 s
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_delay_mode
    where: {uplink.delay_s: 0.25, assistance.mode: ac}
    statistic: time_ratio_to_dc
    above: 1
  - id: delay.ac_slower_at_0.5
    says: valve, member 0 - AC slower than DC at 0.5 s
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_delay_mode
    where: {uplink.delay_s: 0.5, assistance.mode: ac}
    statistic: time_ratio_to_dc
    above: 1
  - id: delay.ac_faster_at_1
    says: valve, member 0 - AC faster than DC at 1 s
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_delay_mode
    where: {uplink.delay_s: 1, assistance.mode: ac}
    statistic: time_ratio_to_dc
    below: 1
  - id: delay.ac_faster_at_2
    says: valve, member 0 - AC faster than DC at 2 s
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_delay_mode
    where: {uplink.delay_s: 2, assistance.mode: ac}
    statistic: time_ratio_to_dc
    below: 1
  - id: delay.sc_follows_dc_at_0.25
    says: valve, member 0 - SC as fast as DC at 0.25 s
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_delay_mode
    where: {uplink.delay_s: 0.25, assistance.mode: sc}
    statistic: time_ratio_to_dc
    contains: 1
  - id: delay.sc_follows_dc_at_0.5
    says: valve, member 0 - SC as fast as DC at 0.5 s
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_delay_mode
    where: {uplink.delay_s: 0.5, assistance.mode: sc}
    statistic: time_ratio_to_dc
    contains: 1
  - id: delay.sc_follows_dc_at_1
    says: valve, member 0 - SC as fast as DC at 1 s
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_delay_mode
    where: {uplink.delay_s: 1, assistance.mode: sc}
    statistic: time_ratio_to_dc
    contains: 1
  - id: delay.sc_follows_dc_at_2
    says: valve, member 0 - SC as fast as DC at 2 s
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_delay_mode
    where: {uplink.delay_s: 2, assistance.mode: sc}
    statistic: time_ratio_to_dc
    contains: 1
  # ---- direct control against the delay over the population (RESULTS.md, "Delay and misperception")
  - id: population_delay.valve.dc_grows.0_to_0.5
    says: valve, 10 accepting operators - DC slower at 0.5 s than at 0 s (move and wait)
    doc: RESULTS.md, Delay and misperception
    table: sweep:population_delay_dc
    where: {uplink.delay_s: 0.5}
    statistic: time_mean_s
    above_row: {where: {uplink.delay_s: 0}}
  - id: population_delay.valve.dc_grows.0.5_to_1
    says: valve, 10 accepting operators - DC slower at 1 s than at 0.5 s (move and wait)
    doc: RESULTS.md, Delay and misperception
    table: sweep:population_delay_dc
    where: {uplink.delay_s: 1}
    statistic: time_mean_s
    above_row: {where: {uplink.delay_s: 0.5}}
  - id: population_delay.valve.dc_grows.1_to_2
    says: valve, 10 accepting operators - DC slower at 2 s than at 1 s (move and wait)
    doc: RESULTS.md, Delay and misperception
    table: sweep:population_delay_dc
    where: {uplink.delay_s: 2}
    statistic: time_mean_s
    above_row: {where: {uplink.delay_s: 1}}
  - id: population_delay.target.dc_grows.0_to_0.5
    says: target, 10 accepting operators - DC slower at 0.5 s than at 0 s (move and wait)
    doc: RESULTS.md, Delay and misperception
    table: sweep:population_delay_dc_target
    where: {uplink.delay_s: 0.5}
    statistic: time_mean_s
    above_row: {where: {uplink.delay_s: 0}}
  - id: population_delay.target.dc_grows.0.5_to_1
    says: target, 10 accepting operators - DC slower at 1 s than at 0.5 s (move and wait)
    doc: RESULTS.md, Delay and misperception
    table: sweep:population_delay_dc_target
    where: {uplink.delay_s: 1}
    statistic: time_mean_s
    above_row: {where: {uplink.delay_s: 0.5}}
  - id: population_delay.target.dc_grows.1_to_2
    says: target, 10 accepting operators - DC slower at 2 s than at 1 s (move and wait)
    doc: RESULTS.md, Delay and misperception
    table: sweep:population_delay_dc_target
    where: {uplink.delay_s: 2}
    statistic: time_mean_s
    above_row: {where: {uplink.delay_s: 1}}
  # ---- misperception (RESULTS.md, "Delay and misperception") ----------------------------------
  - id: misperception.valve.sc_faster_at_15
    says: valve believed 15 deg off, member 0 - SC faster than DC
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_misperception
    where: {operator.scripted.perception.valve_angle_deg: 15, assistance.mode: sc}
    statistic: time_ratio_to_dc
    below: 1
  - id: misperception.valve.ac_faster_at_15
    says: valve believed 15 deg off, member 0 - AC faster than DC
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_misperception
    where: {operator.scripted.perception.valve_angle_deg: 15, assistance.mode: ac}
    statistic: time_ratio_to_dc
    below: 1
  - id: misperception.valve.sc_faster_at_30
    says: valve believed 30 deg off, member 0 - SC faster than DC
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_misperception
    where: {operator.scripted.perception.valve_angle_deg: 30, assistance.mode: sc}
    statistic: time_ratio_to_dc
    below: 1
  - id: misperception.valve.ac_faster_at_30
    says: valve believed 30 deg off, member 0 - AC faster than DC
    doc: RESULTS.md, Delay and misperception
    table: sweep:valve_misperception
    where: {operator.scripted.perception.valve_angle_deg: 30, assistance.mode: ac}
    statistic: time_ratio_to_dc
    below: 1
  - id: misperception.target.sc_faster_x
    says: target believed 5 cm off along x, member 0 - SC faster than DC
    doc: RESULTS.md, Delay and misperception
    table: sweep:target_misperception
    where: {operator.scripted.perception.target_position: '[0.05, 0, 0]', assistance.mode: sc}
    statistic: time_ratio_to_dc
    below: 1
  - id: misperception.target.sc_not_faster_y
    says: target believed 5 cm off along y, member 0 - SC not shown faster than DC
    doc: RESULTS.md, Delay and misperception
    table: sweep:target_misperception
    where: {operator.scripted.perception.target_position: '[0, 0.05, 0]', assistance.mode: sc}
    statistic: time_ratio_to_dc
    not_below: 1
  - id: misperception.target.ac_faster_x
    says: target believed 5 cm off along x, member 0 - AC faster than DC
    doc: RESULTS.md, Delay and misperception
    table: sweep:target_misperception
    where: {operator.scripted.perception.target_position: '[0.05, 0, 0]', assistance.mode: ac}
    statistic: time_ratio_to_dc
    below: 1
  - id: misperception.target.ac_faster_y
    says: target believed 5 cm off along y, member 0 - AC faster than DC
    doc: RESULTS.md, Delay and misperception
    table: sweep:target_misperception
    where: {operator.scripted.perception.target_position: '[0, 0.05, 0]', assistance.mode: ac}
    statistic: time_ratio_to_dc
    below: 1
  # ---- misperception over the population (RESULTS.md, "Misperception over the population") ----
  - id: population_misperception.target.accepting.sc_succeeds
    says: target believed 3.5 or 7 cm off, accepting operators - SC succeeds in more than 95 %
    doc: RESULTS.md, Misperception over the population
    table: sweep:population_misperception_target
    where: {assistance.mode: sc, operator.population.family: accepting}
    statistic: success_rate
    above: 0.95
    plans: [full]
  - id: population_misperception.target.accepting.ac_succeeds
    says: target believed 3.5 or 7 cm off, accepting operators - AC succeeds in more than 95 %
    doc: RESULTS.md, Misperception over the population
    table: sweep:population_misperception_target
    where: {assistance.mode: ac, operator.population.family: accepting}
    statistic: success_rate
    above: 0.95
    plans: [full]
  - id: population_misperception.valve.accepting.ac_succeeds
    says: valve believed 15-45 deg off, accepting operators - AC succeeds in more than 90 % (60 of 60 is consistent with 95 %)
    doc: RESULTS.md, Misperception over the population
    table: sweep:population_misperception_valve
    where: {assistance.mode: ac, operator.population.family: accepting}
    statistic: success_rate
    above: 0.9
    plans: [full]
  - id: population_misperception.valve.accepting.sc_below_95
    says: valve believed 15-45 deg off, accepting operators - SC does not reach 95 % (it fails at -45 deg)
    doc: RESULTS.md, Misperception over the population
    table: sweep:population_misperception_valve
    where: {assistance.mode: sc, operator.population.family: accepting}
    statistic: success_rate
    below: 0.95
    plans: [full]
  - id: population_misperception.valve.accepting.sc_faster
    says: valve misperceived, accepting operators - SC faster than DC
    doc: RESULTS.md, Misperception over the population
    table: sweep:population_misperception_valve
    where: {assistance.mode: sc, operator.population.family: accepting}
    statistic: time_ratio_to_dc
    below: 1
    plans: [full]
  - id: population_misperception.target.accepting.sc_faster
    says: target misperceived, accepting operators - SC faster than DC
    doc: RESULTS.md, Misperception over the population
    table: sweep:population_misperception_target
    where: {assistance.mode: sc, operator.population.family: accepting}
    statistic: time_ratio_to_dc
    below: 1
    plans: [full]
  - id: population_misperception.valve.insisting.sc_fails
    says: valve misperceived, insisting operators - SC fails (success below 10 %)
    doc: RESULTS.md, Misperception over the population
    table: sweep:population_misperception_valve
    where: {assistance.mode: sc, operator.population.family: insisting}
    statistic: success_rate
    below: 0.1
    plans: [full]
  - id: population_misperception.valve.insisting.dc_below_95
    says: valve misperceived, insisting operators - DC does not reach 95 %
    doc: RESULTS.md, Misperception over the population
    table: sweep:population_misperception_valve
    where: {assistance.mode: dc, operator.population.family: insisting}
    statistic: success_rate
    below: 0.95
    plans: [full]
  - id: population_misperception.target.insisting.dc_below_95
    says: target misperceived, insisting operators - DC does not reach 95 %
    doc: RESULTS.md, Misperception over the population
    table: sweep:population_misperception_target
    where: {assistance.mode: dc, operator.population.family: insisting}
    statistic: success_rate
    below: 0.95
    plans: [full]
  - id: population_misperception.target.insisting.sc_succeeds
    says: target misperceived, insisting operators - SC succeeds in more than 95 %
    doc: RESULTS.md, Misperception over the population
    table: sweep:population_misperception_target
    where: {assistance.mode: sc, operator.population.family: insisting}
    statistic: success_rate
    above: 0.95
    plans: [full]
  - id: population_misperception.valve.insisting.ac_succeeds
    says: valve misperceived, insisting operators - AC succeeds (above 90 %)
    doc: RESULTS.md, Misperception over the population
    table: sweep:population_misperception_valve
    where: {assistance.mode: ac, operator.population.family: insisting}
    statistic: success_rate
    above: 0.9
    plans: [full]
  - id: population_misperception.target.insisting.ac_succeeds
    says: target misperceived, insisting operators - AC succeeds (above 90 %)
    doc: RESULTS.md, Misperception over the population
    table: sweep:population_misperception_target
    where: {assistance.mode: ac, operator.population.family: insisting}
    statistic: success_rate
    above: 0.9
    plans: [full]
