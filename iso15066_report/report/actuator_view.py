"""The report's actuator section: parameters, reflected inertia, sensitivities, bandwidths.

The numbers here are closed-form functions of the actuator parameters the analysis used
(``Analysis.parameters.actuator``), not of the recorded data, so printing them is presenting
the parameters: they are evaluated by :mod:`iso15066_report.actuator` (the functions of issue 2),
never re-derived here. Functions the actuator module does not provide are left out of the
section rather than re-implemented.
"""

from __future__ import annotations

import math
from typing import Any, Callable

from markupsafe import Markup

from .. import actuator as actuator_module
from ..actuator import ActuatorParams, ControllerParams
from . import figures
from .view import NBSP, ActuatorView, Row, number, percent

#: Inertia ratios alpha^2 = J_L / J_M of the Figure 3 curves and table.
FIGURE3_INERTIA_RATIOS = (1.0, 10.0, 100.0)
#: Gear ratios of the Figure 3 table (the chart uses a fine log grid).
FIGURE3_GEAR_RATIOS = (10.0, 30.0, 100.0, 222.0, 300.0, 1000.0)


def _function(name: str) -> Callable[..., Any] | None:
    candidate = getattr(actuator_module, name, None)
    return candidate if callable(candidate) else None


def _call(name: str, *args: Any, **kwargs: Any) -> Any:
    function = _function(name)
    if function is None:
        return None
    try:
        return function(*args, **kwargs)
    except (TypeError, ValueError):
        return None


def parameter_rows(actuator: ActuatorParams, controller: ControllerParams) -> tuple[Row, ...]:
    """The actuator and controller parameters as printed (units on every value)."""
    j_d = controller.virtual_inertia(actuator.reflected_inertia)
    return (
        ("Gear ratio i", f"{actuator.gear_ratio:g}"),
        ("Reflected inertia J_hat", number(actuator.reflected_inertia, 4, "kg m\u00b2")),
        ("Lever arm l (contact radius)", number(actuator.lever_arm, 3, "m")),
        ("Viscous friction (motor side)", f"{actuator.viscous_friction:.3g}{NBSP}N m s/rad"),
        ("Coulomb friction (motor side)", number(actuator.coulomb_friction, 4, "N m")),
        ("Gravity torque G (Eq. 22)", number(actuator.gravity_torque, 3, "N m")),
        ("Torque constant", number(actuator.torque_constant, 4, "N m/A")),
        ("Gearbox stiffness K_s", f"{actuator.gearbox_stiffness:.4g}{NBSP}N m/rad"),
        ("Gearbox efficiency eta", percent(actuator.gearbox_efficiency, 0)),
        ("Motor torque limit", number(actuator.max_motor_torque, 2, "N m")),
        ("Controller J_hat / J_d", f"{controller.inertia_ratio:g}"),
        ("Virtual inertia J_d", number(j_d, 4, "kg m\u00b2")),
        ("Virtual damping C_d", number(controller.damping, 2, "N m s/rad")),
        ("Virtual stiffness K_d", number(controller.stiffness, 2, "N m/rad")),
    )


def actuator_view(actuator: ActuatorParams, controller: ControllerParams) -> ActuatorView:
    """The actuator section for the parameters an analysis used."""
    i = actuator.gear_ratio
    j_l = actuator.load_inertia
    j_m = actuator.motor_inertia
    k_s = actuator.gearbox_stiffness
    inertia_rows: list[Row] = [
        ("Load inertia J_L", number(j_l, 4, "kg m\u00b2")),
        ("Motor-side inertia J_M", f"{j_m:.4g}{NBSP}kg m\u00b2"),
        ("Motor side reflected i\u00b2 J_M", number(i**2 * j_m, 4, "kg m\u00b2")),
        ("Total J_L + i\u00b2 J_M (Eq. 17)", number(j_l + i**2 * j_m, 4, "kg m\u00b2")),
    ]
    sensitivity_rows: list[Row] = [("S_JL = J_L / J_hat", percent(j_l / actuator.reflected_inertia, 2))]
    s_eta = _call("efficiency_sensitivity", j_l, j_m, i, actuator.gearbox_efficiency)
    if isinstance(s_eta, float) and math.isfinite(s_eta):
        sensitivity_rows.append(("S_eta (corrected, erratum 5)", f"{s_eta:.4f}"))

    bandwidth_rows: list[Row] = []
    forward = _call("forward_bandwidth", j_l, j_m, i, k_s)
    backward = _call("backward_bandwidth", j_l, j_m, i, k_s)
    for label, value in (("Forward drive F(s), Eq. 12a, 13", forward),
                         ("Backward drive B(s), Eq. 12b, 14-15", backward)):
        if isinstance(value, float) and math.isfinite(value):
            bandwidth_rows.append((label, f"{number(value, 1, 'rad/s')} "
                                          f"({number(value / (2 * math.pi), 2, 'Hz')})"))

    header: tuple[str, ...] = ()
    rows: tuple[tuple[str, ...], ...] = ()
    svg = None
    if _function("forward_bandwidth") and _function("backward_bandwidth"):
        header = ("gear ratio i",) + tuple(
            f"{kind} {NBSP}alpha\u00b2 = {a:g} [rad/s]"
            for a in FIGURE3_INERTIA_RATIOS for kind in ("forward", "backward"))
        table = []
        for gear in FIGURE3_GEAR_RATIOS:
            cells = [f"{gear:g}"]
            for ratio in FIGURE3_INERTIA_RATIOS:
                for name in ("forward_bandwidth", "backward_bandwidth"):
                    value = _call(name, j_l, j_l / ratio, gear, k_s)
                    cells.append(number(value, 1) if isinstance(value, float) else "\u2014")
            table.append(tuple(cells))
        rows = tuple(table)
        grid = [10 ** (1 + 2 * k / 80) for k in range(81)]
        curves = []
        for ratio in FIGURE3_INERTIA_RATIOS:
            for kind, name in (("forward", "forward_bandwidth"), ("backward", "backward_bandwidth")):
                values = [_call(name, j_l, j_l / ratio, g, k_s) for g in grid]
                curves.append((kind, f"alpha\u00b2 = {ratio:g}",
                               [v if isinstance(v, float) else math.nan for v in values]))
        svg = Markup(figures.bandwidth_svg(figure_id="bandwidth", gear_ratios=grid,
                                           curves=curves, design_gear_ratio=i))
    return ActuatorView(
        parameter_rows=parameter_rows(actuator, controller),
        inertia_rows=tuple(inertia_rows),
        sensitivity_rows=tuple(sensitivity_rows),
        bandwidth_rows=tuple(bandwidth_rows),
        figure3_header=header,
        figure3_rows=rows,
        bandwidth_svg=svg,
    )
