"""The verdicts: :mod:`.plausibility_verdicts` (what an implausible measurement does to them),
:mod:`.operating` (the verdict about the operating speed), :mod:`.validation` (a contact point
at its operating speed only), :mod:`.head_contact`, :mod:`.lab_rules` (energy-model
correction, repetitions, pressure coverage), :mod:`.compliance` (the region rules),
:mod:`.completeness` (what a PASS must have seen), :mod:`.overall` (maximum permissible speed,
blockers, overall verdict).

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io`, and below it in
:mod:`iso15066_report.assessment`: ``record``, ``impacts``, ``observer_scores``, ``bounds``;
never the trials' runner or the campaign's.
"""
