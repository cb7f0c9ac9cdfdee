"""A region's force against speed: :mod:`.regression` with :mod:`.fit_diagnostics` (the two
straight lines, Eq. 27, and their checks), :mod:`.tolerance` (upper tolerance bounds),
:mod:`.limit_crossing` (where a bound meets the limit), :mod:`.speed_basis` (which fit the
speed stands on), :mod:`.tested_cap` (no speed above the tested ones), :mod:`.recording_coverage`
(no speed from recordings that stop before the contact and what follows), :mod:`.permissible`
and :mod:`.region_speed` (the permissible speed), :mod:`.provisional` (speeds on incomplete data).

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io`, and below it in
:mod:`iso15066_report.assessment`: ``record``, ``impacts``, ``observer_scores``.
"""
