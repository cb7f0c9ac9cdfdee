"""One impact: :mod:`.metrics` (segmentation, peaks, gamma Eq. 26), :mod:`.force_filter` and
:mod:`.trial_force` (the force the verdict judges), :mod:`.contact_speed` (the speed really
driven), :mod:`.limit_checks` (a value against its limit, decision rules), :mod:`.uncertainty`
(the guard band stated), :mod:`.pressure_figures` (a pressure map's peaks, mean, area and
force), :mod:`.model_ratio` and :mod:`.plausibility` (is the measurement plausible),
:mod:`.photos`.

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io`,
:mod:`iso15066_report.assessment.record`.
"""
