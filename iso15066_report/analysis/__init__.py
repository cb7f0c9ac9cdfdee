"""From trials to verdicts: impact metrics, force-speed regression and tolerance bounds,
compliance rules, plausibility, the test planner and tuner, and the campaign runner
(:mod:`.pipeline`, whose ``analyze`` is ``iso15066_report.analyze``). The rules
(:mod:`.compliance`) never import the runner; only the runner and the tuner read log files.

Modules, in the order the data flows (every module of the folder is named here;
``tests/test_module_maps.py`` keeps it so):

- one impact and one trial: :mod:`.metrics` (segmentation, peaks, gamma Eq. 26),
  :mod:`.observer_metrics`, :mod:`.free_motion`, :mod:`.observer_evaluation` and
  :mod:`.observer_sources` (the observers re-run and scored, where each gain comes from),
  :mod:`.force_filter` and :mod:`.trial_force` (the force the verdict judges),
  :mod:`.contact_speed` (the speed really driven), :mod:`.limit_checks` (a value against its
  limit, decision rules), :mod:`.uncertainty` (the guard band stated),
  :mod:`.contact_checks` (a trial's contacts against their limits),
  :mod:`.recording_coverage` (the recording covers the contact and what follows),
  :mod:`.model_ratio` and :mod:`.plausibility` (is the measurement plausible) with
  :mod:`.plausibility_verdicts` (what a finding does to the verdicts),
  :mod:`.trial_analysis` (one trial, pure), :mod:`.trial_files` (read or reject one file),
  :mod:`.trial_pool` (every file, in this process or workers), :mod:`.photos`,
  :mod:`.pressure_figures` (a pressure map's peaks, mean, area and force);
- one region: :mod:`.regression` with :mod:`.fit_diagnostics`, :mod:`.tolerance`,
  :mod:`.limit_crossing`, :mod:`.speed_basis`, :mod:`.tested_cap`, :mod:`.permissible` and
  :mod:`.region_speed` (fits, bands, tolerance bounds, caps, the permissible speed),
  :mod:`.provisional` (speeds on incomplete data), :mod:`.operating` (the verdict about the
  operating speed), :mod:`.validation` (a contact point at its operating speed only),
  :mod:`.head_contact`, :mod:`.lab_rules` (energy-model correction, repetitions, pressure
  coverage), :mod:`.duplicate_evidence`, :mod:`.compliance` (the region rules);
- the campaign: :mod:`.completeness` (what a PASS must have seen), :mod:`.overall` (maximum
  permissible speed, blockers, overall verdict), :mod:`.aggregate` (outcomes -> the
  ``Analysis``), :mod:`.actuator_design` (the design record), :mod:`.pipeline` (the runner);
- what comes next: :mod:`.plan` with :mod:`.plan_design`, :mod:`.plan_confirmation`,
  :mod:`.plan_capped`, :mod:`.plan_missing` and :mod:`.plan_validation` (the next tests) and
  :mod:`.plan_command` (their twin command); :mod:`.tune` with :mod:`.tune_search`,
  :mod:`.tune_scoring` and :mod:`.tune_decision` (observer gains against the measured force);
  :mod:`.calibrate` with :mod:`.calibrate_fit` and :mod:`.calibrate_impact` (the twin fitted
  to a campaign).

May import: standard, actuator, observers, record, logs, twin (the planner names
the twin's ``simulate`` command); never the report, fleet or CLI.
"""
