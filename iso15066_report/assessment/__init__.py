"""From trials to verdicts: the result types (:mod:`.record`) and the rules that compute them,
in the order the data flows:

- :mod:`.record`: the ``Analysis`` record, every number a report prints, its JSON and the
  published ``metrics.schema.json`` (the lowest sub-layer: it imports only the core);
- :mod:`.impacts`: one impact (segmentation, peaks, the force judged, a value against its
  limit, plausibility);
- :mod:`.observer_scores`: the observers re-run and scored against the measured force;
- :mod:`.bounds`: a region's fits, bands and tolerance bounds, the permissible speed;
- :mod:`.verdicts`: the region rules, the operating-speed and validation verdicts, the
  campaign's completeness and its overall verdict;
- :mod:`.trials`: one trial analysed, every trial of a campaign read and analysed;
- :mod:`.plan`, :mod:`.tune`, :mod:`.calibration`: what comes next (the next tests, observer
  gains, the twin fitted to a campaign);
- :mod:`.campaign`: the runner (:mod:`iso15066_report.assessment.campaign.pipeline`, whose
  ``analyze`` is ``iso15066_report.analyze``) and the ``Analysis`` it assembles (with the
  next tests).

Each sub-package imports only the ones listed before it (``record`` first, ``campaign``
last; ``tests/package/test_import_layers.py``). The rules (:mod:`.verdicts`) never import the
runners; only the runners, the tuner and the calibration read files.

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io`,
:mod:`iso15066_report.twin` (the planner's ``simulate`` command, the calibration's
simulations); never the report, the fleet or the CLI.
"""
