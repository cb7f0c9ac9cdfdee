"""One impact and one trial: :mod:`.metrics` (segmentation, peaks, gamma Eq. 26),
:mod:`.force_filter` and :mod:`.trial_force` (the force the verdict judges),
:mod:`.contact_speed` (the speed really driven), :mod:`.limit_checks` (a value against its
limit, decision rules), :mod:`.uncertainty` (the guard band stated), :mod:`.contact_checks`
(a trial's contacts against their limits), :mod:`.pressure_figures` (a pressure map's peaks,
mean, area and force), :mod:`.recording_coverage` (the recording covers the contact and what
follows), :mod:`.model_ratio` and :mod:`.plausibility` (is the measurement plausible) with
:mod:`.plausibility_verdicts` (what a finding does to the verdicts), :mod:`.trial_analysis`
(one trial, pure), :mod:`.trial_files` (read or reject one file), :mod:`.trial_pool` (every
file, in this process or workers), :mod:`.photos`.

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io`,
:mod:`iso15066_report.assessment.record`, :mod:`iso15066_report.assessment.observer_scores`.
"""
