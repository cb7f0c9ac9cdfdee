"""Documentation generated from the code: the ``campaign.toml`` reference (:mod:`.reference`),
written by ``python3 -m iso15066_report.report.docs`` to ``docs/campaign-toml.md``.

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io`,
:mod:`iso15066_report.assessment.record`.
"""
