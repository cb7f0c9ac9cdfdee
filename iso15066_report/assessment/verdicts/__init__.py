"""The verdicts: :mod:`.operating` (the verdict about the operating speed), :mod:`.validation`
(a contact point at its operating speed only), :mod:`.head_contact`, :mod:`.lab_rules`
(energy-model correction, repetitions, pressure coverage), :mod:`.duplicate_evidence`,
:mod:`.compliance` (the region rules), :mod:`.completeness` (what a PASS must have seen),
:mod:`.overall` (maximum permissible speed, blockers, overall verdict).

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io`,
:mod:`iso15066_report.assessment.record`, :mod:`iso15066_report.assessment.impacts`,
:mod:`iso15066_report.assessment.bounds`; never the runner (:mod:`..campaign`).
"""
