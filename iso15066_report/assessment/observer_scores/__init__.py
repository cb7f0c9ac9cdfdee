"""The observers re-run offline and scored against the measured force: :mod:`.observer_metrics`
(peak errors, half-widths, gamma), :mod:`.free_motion` (the residual before contact),
:mod:`.observer_evaluation` (both observers over one trial), :mod:`.observer_sources` (where
each gain comes from).

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io`, and below it in
:mod:`iso15066_report.assessment`: ``record``, ``impacts``.
"""
