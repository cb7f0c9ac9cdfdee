"""One trial, then every trial: :mod:`.trial_analysis` (one trial's impacts, observers and checks,
pure) with :mod:`.contact_checks` (a trial's contacts against their limits) and
:mod:`.duplicate_evidence` (the same recording given twice), :mod:`.trial_files` (read or reject
one file), :mod:`.trial_pool` (every file, in this process or in workers).

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io`, and below it in
:mod:`iso15066_report.assessment`: ``record``, ``impacts``, ``observer_scores``, ``bounds``,
``verdicts``.
"""
