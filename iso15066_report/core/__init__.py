"""The core: ISO/TS 15066 and the physics of the rig, pure functions and data, no files of a
campaign, no sentences of a report. Lowest first: :mod:`.standard` (body regions, limits,
the energy model, the speed axis), :mod:`.actuator` (the Wolfrom actuator model),
:mod:`.observers` (the simple and HOSM disturbance observers).

May import: :mod:`iso15066_report.errors`, :mod:`iso15066_report.defaults` (numpy, scipy,
numba); each sub-package only the ones before it.
"""
