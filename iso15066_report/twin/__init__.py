"""The paper's virtual twin: plant (Eq. 4, 6, 22) and pad, impedance controller (Eq. 21), the
rig's sensors, LSPB move, one trial and its scenario, the open-loop release test, a campaign's
plan and the whole campaign written in the real log formats, its pressure maps, and the
``simulate`` command's arguments (:mod:`.command`, also read by the planner).

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io`; never the assessment,
the report or the fleet (the assessment imports the twin: the planner's command, the
calibration's simulations).
"""
