"""The actuator section's numbers as an :class:`~iso15066_report.assessment.record.ActuatorDesign`.

Closed-form functions of the actuator and controller parameters (:mod:`iso15066_report.core.actuator.model`,
Eq. 5, 12-17, 24), evaluated once by the pipeline so the report only prints them
(renderers never recompute). The ``bandwidth`` sub-command uses the same functions.

Examples
--------
>>> from iso15066_report.core.actuator.model import ActuatorParams, ControllerParams
>>> d = actuator_design(ActuatorParams(), ControllerParams())
>>> round(d.reflected_inertia, 4), round(d.load_inertia_sensitivity, 3)   # J_L = 2.5 % of J
(1.2445, 0.025)
>>> len(d.figure3_table.gear_ratios), len(d.figure3_chart.gear_ratios)
(6, 81)
"""

from __future__ import annotations

import math

import numpy as np

from ...core import actuator as act
from ...core.actuator.model import ActuatorParams, ControllerParams
from ..record import ActuatorDesign, BandwidthGrid

#: Inertia ratios alpha^2 = J_L / J_M of the Figure 3 curves and table.
FIGURE3_INERTIA_RATIOS = (1.0, 10.0, 100.0, 1000.0)
#: Gear ratios of the Figure 3 table (the chart uses a fine log grid).
FIGURE3_GEAR_RATIOS = (10.0, 30.0, 100.0, 222.0, 300.0, 1000.0)
#: Gear-ratio grid of the Figure 3 chart: 10 to 1000, log spaced.
FIGURE3_GRID = tuple(10 ** (1 + 2 * k / 80) for k in range(81))


def _finite(value: float) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


def bandwidths(load_inertia: float, motor_inertia: float, gear_ratio: float,
               stiffness: float) -> tuple[float, float]:
    """[rad/s] forward (Eq. 12a, 13) and backward (Eq. 12b, 15) drive bandwidths.

    >>> f, b = bandwidths(0.0311, 2.462e-5, 222, 3.0e4)
    >>> round(b)
    1545
    """
    return (act.forward_bandwidth(load_inertia, motor_inertia, gear_ratio, stiffness),
            act.backward_bandwidth(load_inertia, motor_inertia, gear_ratio, stiffness))


def bandwidth_grid(gear_ratios: tuple[float, ...], inertia_ratios: tuple[float, ...],
                   load_inertia: float, stiffness: float) -> BandwidthGrid:
    """Figure 3: both drive bandwidths [rad/s] (Eq. 12a/13, 12b/15) over ``gear_ratios`` for
    each of ``inertia_ratios`` (alpha^2), J_L and K_s fixed and J_M = J_L / alpha^2; row =
    inertia ratio, column = gear ratio; non-finite bandwidths become None.

    >>> g = bandwidth_grid((10.0, 222.0), (1.0, 100.0), 0.0311, 3.0e4)
    >>> len(g.backward), len(g.backward[0]), g.backward[0][0] > g.backward[0][1]  # falls with i
    (2, 2, True)
    """
    gears = np.asarray(gear_ratios, dtype=float)
    ratios = np.asarray(inertia_ratios, dtype=float)
    forward = np.empty((ratios.size, gears.size))
    backward = np.empty_like(forward)
    for row, ratio in enumerate(ratios):
        for col, gear in enumerate(gears):
            j_m = load_inertia / ratio
            forward[row, col] = act.forward_bandwidth(load_inertia, j_m, gear, stiffness)
            backward[row, col] = act.backward_bandwidth(load_inertia, j_m, gear, stiffness)
    return BandwidthGrid(
        gear_ratios=tuple(float(g) for g in gear_ratios),
        inertia_ratios=tuple(float(r) for r in inertia_ratios),
        forward=tuple(tuple(_finite(v) for v in row) for row in forward),
        backward=tuple(tuple(_finite(v) for v in row) for row in backward),
        load_inertia=float(load_inertia),
        stiffness=float(stiffness),
    )


def figure3_curves(grid: BandwidthGrid) -> list[tuple[str, str, list[float]]]:
    """The Figure 3 curves of ``grid`` as (kind, label, bandwidth [rad/s]); None drawn as a gap."""
    curves = []
    for row, ratio in enumerate(grid.inertia_ratios):
        label = f"alpha\u00b2 = {ratio:g}"
        for kind, values in (("forward", grid.forward[row]), ("backward", grid.backward[row])):
            curves.append((kind, label, [math.nan if v is None else v for v in values]))
    return curves


def actuator_design(actuator: ActuatorParams, controller: ControllerParams) -> ActuatorDesign:
    """Inertia breakdown (Eq. 5, 17), sensitivities, bandwidths (Eq. 12-15), Eq. 24, Figure 3."""
    i = actuator.gear_ratio
    j_l = actuator.load_inertia
    j_m = actuator.motor_inertia
    k_s = actuator.gearbox_stiffness
    eta = actuator.gearbox_efficiency
    forward, backward = bandwidths(j_l, j_m, i, k_s)
    j_d = controller.virtual_inertia(actuator.reflected_inertia)
    try:
        period: float | None = act.open_loop_period(j_d, controller.stiffness)
    except ValueError:
        period = None
    return ActuatorDesign(
        gear_ratio=float(i),
        motor_inertia=float(j_m),
        load_inertia=float(j_l),
        reflected_motor_inertia=float(i**2 * j_m),
        reflected_inertia=float(act.reflected_inertia(j_l, j_m, i)),
        gearbox_efficiency=float(eta),
        reflected_inertia_with_efficiency=float(act.reflected_inertia(j_l, j_m, i, eta)),
        load_inertia_sensitivity=float(act.load_inertia_sensitivity(j_l, j_m, i)),
        efficiency_sensitivity=float(act.efficiency_sensitivity(j_l, j_m, i, eta)),
        stiffness=float(k_s),
        forward_bandwidth=_finite(forward),
        backward_bandwidth=_finite(backward),
        virtual_inertia=float(j_d),
        open_loop_period=period,
        figure3_table=bandwidth_grid(FIGURE3_GEAR_RATIOS, FIGURE3_INERTIA_RATIOS, j_l, k_s),
        figure3_chart=bandwidth_grid(FIGURE3_GRID, FIGURE3_INERTIA_RATIOS, j_l, k_s),
    )
