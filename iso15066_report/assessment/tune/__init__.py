"""Observer gains against the measured force: :mod:`.tune` (``tune_campaign``) with
:mod:`.tune_search` (the grid), :mod:`.tune_scoring` (the figures of one setting) and
:mod:`.tune_decision` (better, or within the spread).

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io`,
:mod:`iso15066_report.assessment.record`, :mod:`iso15066_report.assessment.impacts`,
:mod:`iso15066_report.assessment.observer_scores`.
"""
