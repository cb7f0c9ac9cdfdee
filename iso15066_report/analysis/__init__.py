"""From trials to verdicts: impact metrics, force-speed regression and tolerance bounds,
compliance rules, plausibility, the test planner and tuner, and the campaign runner
(:mod:`.pipeline`, whose ``analyze`` is ``iso15066_report.analyze``). The rules
(:mod:`.compliance`) never import the runner; only the runner and the tuner read log files.

Modules, in the order the data flows:

- one impact and one trial: :mod:`.metrics` (segmentation, peaks, gamma Eq. 26),
  :mod:`.observer_metrics`, :mod:`.free_motion` and :mod:`.observer_evaluation` (the
  observers re-run and scored), :mod:`.limit_checks` (a value against its limit, decision
  rules), :mod:`.plausibility`,
  :mod:`.trial_analysis` (one trial, pure), :mod:`.trial_files` (read or reject one file);
- one region: :mod:`.regression` with :mod:`.fit_diagnostics`, :mod:`.tolerance` and
  :mod:`.speed_basis` (fits, bands, tolerance bounds, the permissible speed), :mod:`.operating`
  (the verdict about the operating speed), :mod:`.lab_rules` (energy-model correction, pressure
  coverage), :mod:`.compliance` (the region rules);
- the campaign: :mod:`.overall` (maximum permissible speed, blockers, overall verdict),
  :mod:`.aggregate` (outcomes -> the ``Analysis``), :mod:`.actuator_design` (the design record),
  :mod:`.pipeline` (the runner);
- what comes next: :mod:`.plan` with :mod:`.plan_design` (the next tests) and
  :mod:`.plan_command` (their twin command), :mod:`.tune` with :mod:`.tune_scoring` (observer
  gains against the measured force).

May import: standard, actuator, observers, record, logs, twin (the planner names
the twin's ``simulate`` command); never the report, fleet or CLI.
"""
