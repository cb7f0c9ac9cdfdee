"""The twin fitted to a campaign: :mod:`.calibrate` (``calibrate_trials``) with
:mod:`.calibrate_fit` (the rig's parameters fitted) and :mod:`.calibrate_impact` (one first
impact measured and simulated).

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io`,
:mod:`iso15066_report.twin`, and below it in :mod:`iso15066_report.assessment`: ``impacts``,
``tune``.
"""
