"""The paper's open-loop test on the twin (seed Section 5.2): the link released at rest, no pad.

With friction and gravity compensated by Eq. 21 the link oscillates with the period of Eq. 24;
:meth:`ReleaseResponse.period` measures it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..core.actuator.model import ActuatorParams, ControllerParams
from ..core.observers.estimators import ObserverName, ObserverParams
from .control import plant_params, run_closed_loop


@dataclass(frozen=True)
class ReleaseResponse:
    """The paper's open-loop test (seed Section 5.2): released at rest, no pad.

    Attributes
    ----------
    t : ndarray
        [s] control sample times.
    load_position : ndarray
        [rad] true load angle.
    """

    t: np.ndarray
    load_position: np.ndarray

    def period(self) -> float:
        """[s] mean period from the upward zero crossings of the load angle (linear interp.)."""
        angle = self.load_position
        rising = np.flatnonzero((angle[:-1] < 0.0) & (angle[1:] >= 0.0))
        if rising.size < 2:
            raise ValueError("fewer than two upward zero crossings: no period to measure")
        fraction = -angle[rising] / (angle[rising + 1] - angle[rising])
        crossings = self.t[rising] + fraction * (self.t[rising + 1] - self.t[rising])
        return float(np.mean(np.diff(crossings)))


def simulate_release(
    actuator: ActuatorParams = ActuatorParams(),
    controller: ControllerParams = ControllerParams(inertia_ratio=1.0, damping=0.0, stiffness=3.2),
    observer: ObserverParams = ObserverParams(),
    *,
    online_observer: ObserverName = "simple",
    release_angle_deg: float = 90.0,
    duration: float = 9.0,
    dt: float = 1.0e-3,
    substeps: int = 10,
    speed_cutoff: float | None = 50.0,
) -> ReleaseResponse:
    """The open-loop test of seed Section 5.2: reference 0, link released at 90 deg at rest.

    With friction and gravity compensated by Eq. 21 the link oscillates with the period of
    Eq. 24, ``T = 2 pi sqrt(J_d / K_d)`` (3.92 s for J_d = J_hat, K_d = 3.2, C_d = 0).
    """
    n = int(math.ceil(duration / dt))
    zeros = np.zeros(n)
    loop = run_closed_loop(
        (zeros, zeros, zeros),
        math.radians(release_angle_deg),
        plant_params(actuator),
        actuator,
        controller,
        observer,
        online_observer,
        dt=dt,
        substeps=substeps,
        speed_cutoff=speed_cutoff,
    )
    return ReleaseResponse(t=loop.t, load_position=loop.load_position)
