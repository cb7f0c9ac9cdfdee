"""Observer gains against the measured force: :mod:`.tune` (``tune_campaign``) with
:mod:`.tune_search` (the grid), :mod:`.tune_scoring` (the figures of one setting) and
:mod:`.tune_decision` (better, or within the spread).

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io`, and below it in
:mod:`iso15066_report.assessment`: ``record``, ``impacts``, ``observer_scores``, ``trials``.
"""
