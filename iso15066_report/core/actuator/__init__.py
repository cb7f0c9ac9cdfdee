"""The Wolfrom actuator: parameters, reflected inertia (Eq. 5, 17), sensitivities and the
impedance period (:mod:`.model`), the gearbox kinematics and inertia (Eq. 7-10, :mod:`.wolfrom`),
the drive bandwidths (Eq. 11-15, :mod:`.bandwidth`). The report's design record built from them,
with the Figure 3 grid, is :mod:`iso15066_report.assessment.campaign.actuator_design` (it makes record
types, so it sits above).

May import: :mod:`iso15066_report.core.standard` (and numpy, scipy).
"""

from .model import (
    ActuatorParams, ControllerParams, RPM, motor_side_inertia, load_side_inertia,
    reflected_inertia, load_inertia_sensitivity, efficiency_sensitivity, open_loop_period,
)
from .wolfrom import WolfromTeeth, WolfromRatios, wolfrom_ratios, WolfromInertias, gearbox_inertia
from .bandwidth import (
    forward_drive_transfer, backward_drive_transfer, solve_bandwidth, backward_bandwidth,
    forward_bandwidth,
)

__all__ = ["ActuatorParams", "ControllerParams", "RPM", "motor_side_inertia",
           "load_side_inertia", "reflected_inertia", "load_inertia_sensitivity",
           "efficiency_sensitivity", "WolfromTeeth", "WolfromRatios", "wolfrom_ratios",
           "WolfromInertias", "gearbox_inertia", "forward_drive_transfer",
           "backward_drive_transfer", "solve_bandwidth", "backward_bandwidth",
           "forward_bandwidth", "open_loop_period"]
