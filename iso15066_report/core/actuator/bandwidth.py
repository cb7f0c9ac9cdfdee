"""Forward drive F(s) and backward drive B(s) of the double-inertia model (Eq. 11-14), their
-3 dB bandwidths [rad/s] by solving Eq. 13 numerically and in closed form (Eq. 15 is exact for
the undamped model, erratum 6). Figure 3, both over gear ratio and inertia ratio, is
:func:`iso15066_report.assessment.campaign.actuator_design.bandwidth_grid`.
"""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np


def forward_drive_transfer(
    s: complex | np.ndarray,
    load_inertia: float,
    motor_inertia: float,
    gear_ratio: float,
    stiffness: float,
) -> complex | np.ndarray:
    """F(s) of Eq. 12a, motor torque to motor acceleration [1/(kg m^2)]."""
    i2 = gear_ratio**2
    return (i2 * (load_inertia * s**2 + stiffness)) / (
        i2 * motor_inertia * load_inertia * s**2 + stiffness * (i2 * motor_inertia + load_inertia)
    )


def backward_drive_transfer(
    s: complex | np.ndarray,
    load_inertia: float,
    motor_inertia: float,
    gear_ratio: float,
    stiffness: float,
) -> complex | np.ndarray:
    """B(s) of Eq. 12b, load-side disturbance / i to motor acceleration [1/(kg m^2)]."""
    i2 = gear_ratio**2
    return (i2 * stiffness) / (
        i2 * motor_inertia * load_inertia * s**2 + stiffness * (i2 * motor_inertia + load_inertia)
    )


def solve_bandwidth(
    transfer: Callable[..., Any], *args: float, bracket: tuple[float, float] | None = None
) -> float:
    """-3 dB bandwidth of Eq. 13 by root finding [rad/s]: the lowest omega at which
    ``|G(j omega)|`` falls through ``|G(0)| / sqrt(2)``.

    Without ``bracket`` the magnitude is scanned on a log grid (1e-3 to 1e7 rad/s, 4000 points)
    for the first crossing from above; a notch narrower than the grid (F(s) near its
    anti-resonance when ``J_L << i^2 J_M``) needs a ``bracket`` (lo, hi) with the crossing
    inside. Brent's method then refines to 1e-12 relative.
    """
    from scipy.optimize import brentq  # lazy: start-up time

    target = abs(transfer(0.0, *args)) / math.sqrt(2.0)

    def excess(w: float) -> float:
        return float(abs(transfer(1j * w, *args)) - target)

    if bracket is None:
        grid = np.logspace(-3, 7, 4000)
        above = np.abs(transfer(1j * grid, *args)) - target
        crossings = np.nonzero((above[:-1] > 0) & (above[1:] <= 0))[0]
        if crossings.size == 0:
            raise ValueError("no -3 dB crossing found between 1e-3 and 1e7 rad/s")
        lo, hi = float(grid[crossings[0]]), float(grid[crossings[0] + 1])
    else:
        lo, hi = bracket
    return float(brentq(excess, lo, hi, xtol=1e-300, rtol=1e-12))


def backward_bandwidth(
    load_inertia: float, motor_inertia: float, gear_ratio: float, stiffness: float
) -> float:
    """-3 dB bandwidth of the backward drive B(s), Eq. 15 [rad/s].

    ``omega_BW^2 = (1 + sqrt 2) K_s (1/J_L + 1/(i^2 J_M))``. Exact for the undamped model
    (erratum 6): with ``omega_0^2 = K_s (1/J_L + 1/(i^2 J_M))``,
    ``|B(j omega)| / B(0) = 1 / |1 - omega^2 / omega_0^2|``, which is ``1/sqrt 2`` at
    ``omega^2 = (1 + sqrt 2) omega_0^2`` (above the resonance omega_0). Eq. 14 is the same with
    ``alpha^2 = J_L / J_M``.

    >>> from iso15066_report.core.actuator import ActuatorParams
    >>> act = ActuatorParams()
    >>> round(backward_bandwidth(act.load_inertia, act.motor_inertia, 222, act.gearbox_stiffness))
    1545
    """
    return math.sqrt(
        (1.0 + math.sqrt(2.0))
        * stiffness
        * (1.0 / load_inertia + 1.0 / (gear_ratio**2 * motor_inertia))
    )


def forward_bandwidth(
    load_inertia: float, motor_inertia: float, gear_ratio: float, stiffness: float
) -> float:
    """-3 dB bandwidth of the forward drive F(s), Eq. 12a and 13, in closed form [rad/s].

    Below the anti-resonance ``K_s / J_L`` F is real and falls from F(0) to 0; setting
    ``F(j omega) = F(0) / sqrt 2`` is linear in omega^2: with ``a = i^2 J_M + J_L``,
    ``omega^2 = (sqrt 2 - 1) K_s a / (J_L (sqrt 2 a - i^2 J_M))``.
    """
    a = gear_ratio**2 * motor_inertia + load_inertia
    return math.sqrt(
        (math.sqrt(2.0) - 1.0)
        * stiffness
        * a
        / (load_inertia * (math.sqrt(2.0) * a - gear_ratio**2 * motor_inertia))
    )
