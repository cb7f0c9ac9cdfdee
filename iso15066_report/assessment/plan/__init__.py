"""The next tests: :mod:`.plan` with :mod:`.plan_design`, :mod:`.plan_confirmation`,
:mod:`.plan_capped`, :mod:`.plan_missing` and :mod:`.plan_validation` (the next tests of a
region) and :mod:`.plan_command` (the twin's ``simulate`` command that rehearses them).

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io`,
:mod:`iso15066_report.twin`, and below it in :mod:`iso15066_report.assessment`: ``record``,
``impacts``, ``observer_scores``, ``bounds``, ``verdicts``, ``trials``.
"""
