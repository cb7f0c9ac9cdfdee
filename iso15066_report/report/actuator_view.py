"""The report's actuator section: parameters, reflected inertia, sensitivities, bandwidths.

The numbers here are closed-form functions of the actuator parameters the analysis used
(``Analysis.parameters.actuator``), not of the recorded data: printing them presents the
parameters. They are evaluated by :mod:`iso15066_report.actuator` (Eq. 12-17, issue 2), never
re-derived here.
"""

from __future__ import annotations

import math

from markupsafe import Markup

from .. import actuator as act
from ..actuator import ActuatorParams, ControllerParams
from . import figures
from .view import MISSING, NBSP, ActuatorView, Row, number, percent

#: Inertia ratios alpha^2 = J_L / J_M of the Figure 3 curves and table.
FIGURE3_INERTIA_RATIOS = (1.0, 10.0, 100.0, 1000.0)
#: Gear ratios of the Figure 3 table (the chart uses a fine log grid).
FIGURE3_GEAR_RATIOS = (10.0, 30.0, 100.0, 222.0, 300.0, 1000.0)
#: Gear-ratio grid of the Figure 3 chart: 10 to 1000, log spaced.
FIGURE3_GRID = tuple(10 ** (1 + 2 * k / 80) for k in range(81))
KG_M2 = "kg m\u00b2"


def bandwidths(load_inertia: float, motor_inertia: float, gear_ratio: float,
               stiffness: float) -> tuple[float, float]:
    """[rad/s] forward (Eq. 12a, 13) and backward (Eq. 12b, 15) drive bandwidths.

    >>> f, b = bandwidths(0.0311, 2.462e-5, 222, 3.0e4)
    >>> round(b)
    1545
    """
    return (act.forward_bandwidth(load_inertia, motor_inertia, gear_ratio, stiffness),
            act.backward_bandwidth(load_inertia, motor_inertia, gear_ratio, stiffness))


def figure3_curves(load_inertia: float, stiffness: float,
                   inertia_ratios: tuple[float, ...] = FIGURE3_INERTIA_RATIOS,
                   ) -> list[tuple[str, str, list[float]]]:
    """The Figure 3 curves on :data:`FIGURE3_GRID` as (kind, label, bandwidth [rad/s])."""
    table = act.bandwidth_table(list(FIGURE3_GRID), list(inertia_ratios), load_inertia, stiffness)
    curves = []
    for row, ratio in enumerate(table.inertia_ratios):
        label = f"alpha\u00b2 = {ratio:g}"
        curves.append(("forward", label, [float(v) for v in table.forward[row]]))
        curves.append(("backward", label, [float(v) for v in table.backward[row]]))
    return curves


def parameter_rows(actuator: ActuatorParams, controller: ControllerParams) -> tuple[Row, ...]:
    """The actuator and controller parameters as printed (units on every value)."""
    j_d = controller.virtual_inertia(actuator.reflected_inertia)
    return (
        ("Gear ratio i", f"{actuator.gear_ratio:g}"),
        ("Reflected inertia J_hat", number(actuator.reflected_inertia, 4, KG_M2)),
        ("Lever arm l (contact radius)", number(actuator.lever_arm, 3, "m")),
        ("Viscous friction (motor side)", f"{actuator.viscous_friction:.3g}{NBSP}N m s/rad"),
        ("Coulomb friction (motor side)", number(actuator.coulomb_friction, 4, "N m")),
        ("Gravity torque G (Eq. 22)", number(actuator.gravity_torque, 3, "N m")),
        ("Torque constant", number(actuator.torque_constant, 4, "N m/A")),
        ("Gearbox stiffness K_s", f"{actuator.gearbox_stiffness:.4g}{NBSP}N m/rad"),
        ("Gearbox efficiency eta", percent(actuator.gearbox_efficiency, 0)),
        ("Motor torque limit", number(actuator.max_motor_torque, 2, "N m")),
        ("Controller J_hat / J_d", f"{controller.inertia_ratio:g}"),
        ("Virtual inertia J_d", number(j_d, 4, KG_M2)),
        ("Virtual damping C_d", number(controller.damping, 2, "N m s/rad")),
        ("Virtual stiffness K_d", number(controller.stiffness, 2, "N m/rad")),
        ("Open-loop period (Eq. 24)",
         number(act.open_loop_period(j_d, controller.stiffness), 2, "s")),
    )


def actuator_view(actuator: ActuatorParams, controller: ControllerParams) -> ActuatorView:
    """The actuator section for the parameters an analysis used."""
    i = actuator.gear_ratio
    j_l = actuator.load_inertia
    j_m = actuator.motor_inertia
    k_s = actuator.gearbox_stiffness
    eta = actuator.gearbox_efficiency
    inertia_rows: tuple[Row, ...] = (
        ("Load side J_L (Eq. 5b)", number(j_l, 4, KG_M2)),
        ("Motor side J_M (Eq. 5a)", f"{j_m:.4g}{NBSP}{KG_M2}"),
        ("Motor reflected i\u00b2 J_M", number(i**2 * j_m, 4, KG_M2)),
        ("J = J_L + i\u00b2 J_M (Eq. 17)", number(act.reflected_inertia(j_l, j_m, i), 4, KG_M2)),
        (f"J with eta = {eta:g} (J_L / eta + i\u00b2 J_M)",
         number(act.reflected_inertia(j_l, j_m, i, eta), 4, KG_M2)),
    )
    sensitivity_rows: tuple[Row, ...] = (
        ("S_JL = J_L / J", percent(act.load_inertia_sensitivity(j_l, j_m, i), 2)),
        ("S_eta (erratum 5)", percent(act.efficiency_sensitivity(j_l, j_m, i, eta), 2)),
    )
    forward, backward = bandwidths(j_l, j_m, i, k_s)
    bandwidth_rows: tuple[Row, ...] = tuple(
        (label, f"{number(value, 1, 'rad/s')} ({number(value / (2 * math.pi), 1, 'Hz')})")
        for label, value in (("Forward drive F(s), Eq. 12a, 13", forward),
                             ("Backward drive B(s), Eq. 12b, 15", backward))
    )
    table = act.bandwidth_table(list(FIGURE3_GEAR_RATIOS), list(FIGURE3_INERTIA_RATIOS), j_l, k_s)
    header = ("gear ratio i",) + tuple(
        f"{kind}, alpha\u00b2 = {ratio:g} [rad/s]"
        for ratio in FIGURE3_INERTIA_RATIOS for kind in ("forward", "backward"))
    rows = tuple(
        (f"{gear:g}",) + tuple(
            number(float(getattr(table, kind)[row, col]), 0)
            if math.isfinite(float(getattr(table, kind)[row, col])) else MISSING
            for row in range(len(FIGURE3_INERTIA_RATIOS)) for kind in ("forward", "backward"))
        for col, gear in enumerate(FIGURE3_GEAR_RATIOS)
    )
    svg = Markup(figures.bandwidth_svg(figure_id="bandwidth", gear_ratios=FIGURE3_GRID,
                                       curves=figure3_curves(j_l, k_s), design_gear_ratio=i))
    return ActuatorView(
        parameter_rows=parameter_rows(actuator, controller),
        inertia_rows=inertia_rows,
        sensitivity_rows=sensitivity_rows,
        bandwidth_rows=bandwidth_rows,
        figure3_header=header,
        figure3_rows=rows,
        bandwidth_svg=svg,
    )
