# Every result docs/RESULTS.md states, as a claim judged on its 95 % interval (docs/FORMATS.md,
# "Claims"): `teleassist reproduce --check` (quick plan) or `teleassist reproduce --full --check`
# runs the plan and the sweeps below, then every claim of that plan; a failed claim exits 3.
# A claim that fails after a change is a result that changed: correct docs/RESULTS.md with the
# measured number (claims.md lists them) and the claim with it, never the operator or a threshold.
sweeps:
  - {name: valve_delay_mode, file: sweeps/valve_delay_mode.yaml}
  - {name: valve_misperception, file: sweeps/valve_misperception.yaml}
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
  - id: table1.valve.ac_not_below_dc
    says: Table I, valve, simulation (testbed model) - AC's error not below DC's
    doc: RESULTS.md, Table I, "AC on the valve in simulation is not below DC"
    table: table1
    where: {protocol: simulation, task: valve, model: testbed, mode: ac, set: test}
    statistic: ratio_to_dc
    not_below: 1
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
  # ---- the real recordings in simulation (RESULTS.md, "The real Baxter recordings in simulation")
  - id: table1.real.simulation.sc_above_dc
    says: Table I in simulation on the real recordings - SC above DC
    doc: RESULTS.md, real recordings in simulation, "SC and AC are above DC here"
    table: table1
    where: {protocol: simulation_real, task: valve, model: paper, mode: sc, set: test}
    statistic: ratio_to_dc
    above: 1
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
