"""A region's force against speed: :mod:`.regression` with :mod:`.fit_diagnostics` (the two
straight lines, Eq. 27, and their checks), :mod:`.tolerance` (upper tolerance bounds),
:mod:`.limit_crossing` (where a bound meets the limit), :mod:`.speed_basis` (which fit the
speed stands on), :mod:`.tested_cap` (no speed above the tested ones), :mod:`.permissible` and
:mod:`.region_speed` (the permissible speed), :mod:`.provisional` (speeds on incomplete data).

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.assessment.record`,
:mod:`iso15066_report.assessment.impacts`.
"""
