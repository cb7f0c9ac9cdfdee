"""Documentation generated from the code: the ``campaign.toml`` reference (:mod:`.reference`),
and the ``metrics.json`` page (:mod:`.metrics_page`), both reading the code's docstrings through
:mod:`.docstrings`; ``python3 -m iso15066_report.report.docs`` writes them to
``docs/campaign-toml.md`` and ``docs/metrics-json.md``.

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io`,
:mod:`iso15066_report.assessment.record`.
"""
