"""ISO/TS 15066 itself: body regions and their limits (Table A.2, A.3) from the limits data
file ``data/iso_ts_15066_2016.toml`` (:mod:`.limits`, read by :mod:`.limits_file`), the energy
model (Eq. 1-3, Eq. 27) and region names (:mod:`.iso`). Pure data and physics.

May import: :mod:`iso15066_report.errors` (numpy, the stdlib).
"""
