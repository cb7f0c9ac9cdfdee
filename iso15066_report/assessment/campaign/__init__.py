"""The campaign, the top of the assessment: :mod:`.pipeline` (the runner: ``analyze``),
:mod:`.aggregate` (outcomes -> the ``Analysis``), :mod:`.actuator_design` (the design record),
:mod:`.settings_table` (campaign.toml's settings as the record's table rows).

May import: every sub-package of :mod:`iso15066_report.assessment`, :mod:`iso15066_report.io`,
:mod:`iso15066_report.core`, :mod:`iso15066_report.twin`.
"""
