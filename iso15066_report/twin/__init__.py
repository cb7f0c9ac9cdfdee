"""The paper's virtual twin: plant (Eq. 4, 6, 22) and pad, impedance controller (Eq. 21), LSPB
move, one trial, a whole campaign written in the real log formats, its pressure maps, and the
``simulate`` command's arguments (:mod:`.command`, also read by the planner).

May import: standard, actuator, observers, record, logs; never the analysis, report
or fleet.
"""
