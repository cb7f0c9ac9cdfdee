"""The speed that was really driven.

The fit's x is, per trial, the lower of the commanded motor speed and the speed measured from
the encoder over the last 20 ms before the first impact's onset. Where the encoder ran slower
than commanded, the force belongs to the lower speed: fitting it at the commanded speed makes
the line flatter than the truth (non-conservative); the lower speed steepens it. A difference
over 3 % is flagged (the lab sees it); over 10 % the trial's checks are not assessed
(:func:`~.plausibility.speed_flag`), which keeps the campaign from a PASS. A trial without an
encoder record (a measuring device's export alone) uses its commanded speed, and the report
says so. The speed holds at the tested contact radius (lever arm) and direction only.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from ...io.recordings.trial import Trial
from ..record import RegionFlag, TrialResult

#: [s] the contact speed a trial's fit uses is the encoder's over this window before the first
#: impact's onset.
CONTACT_SPEED_WINDOW = 0.020
#: [-] a relative difference between commanded and measured contact speed above this is
#: flagged (not blocking; above :data:`MAX_SPEED_DEVIATION` the trial is not assessed).
SPEED_DIFFERENCE_FLAG = 0.03


def contact_speed_rpm(trial: Trial, onset_time: float) -> float | None:
    """[rpm] the motor speed measured from the encoder over the last
    :data:`CONTACT_SPEED_WINDOW` before ``onset_time`` [s] (median of |d theta_M / dt|, central
    differences); None without an encoder record or with fewer than 3 samples there."""
    t = trial.t
    position = getattr(trial, "motor_position", None)
    if position is None or len(position) != len(t) or len(t) < 3:
        return None
    window = (t >= onset_time - CONTACT_SPEED_WINDOW) & (t < onset_time)
    if np.count_nonzero(window) < 3:
        return None
    omega = np.gradient(np.asarray(position, dtype=np.float64), t)
    return float(np.median(np.abs(omega[window]))) * 60.0 / (2.0 * math.pi)


def speed_difference(commanded_rpm: float, measured_rpm: float | None) -> float | None:
    """[-] (measured - commanded) / commanded, None without a measurement.

    >>> round(speed_difference(400.0, 380.0), 3)
    -0.05
    """
    if measured_rpm is None or not commanded_rpm:
        return None
    return (measured_rpm - commanded_rpm) / commanded_rpm



def speed_axis_flags(trials: Sequence[TrialResult]) -> tuple[RegionFlag, ...]:
    """One ``"contact_speed_differs"`` flag per trial whose measured contact speed differs
    from the commanded one by more than :data:`SPEED_DIFFERENCE_FLAG` (the fit then uses the
    lower of the two)."""
    out = []
    for t in trials:
        d = speed_difference(t.speed_rpm, t.contact_speed_rpm)
        if d is not None and abs(d) > SPEED_DIFFERENCE_FLAG:
            out.append(RegionFlag("contact_speed_differs", trial_id=t.trial_id,
                                  commanded_rpm=t.speed_rpm, measured_rpm=t.contact_speed_rpm,
                                  difference=d, tolerance=SPEED_DIFFERENCE_FLAG))
    return tuple(out)
