"""Documentation generated from the code: the ``campaign.toml`` reference (:mod:`.reference`),
written by ``python3 -m iso15066_report.docs`` to ``docs/campaign-toml.md``.

May import: standard, actuator, observers, record, logs.
"""
