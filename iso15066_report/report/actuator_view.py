"""The report's actuator section: parameters, reflected inertia, sensitivities, bandwidths.

Prints what the analysis holds: the parameters (``Analysis.parameters``) and the numbers derived
from them once by the pipeline (``Analysis.actuator_design``, see
:mod:`iso15066_report.assessment.campaign.actuator_design`). Nothing here evaluates a model.
"""

from __future__ import annotations

import math

from markupsafe import Markup

from ..core.actuator.model import ActuatorParams, ControllerParams
from ..assessment.campaign.actuator_design import figure3_curves
from ..assessment.record import ActuatorDesign, Analysis
from . import figures
from .view import MISSING, NBSP, ActuatorView, Row, number, percent

KG_M2 = "kg m\u00b2"


def parameter_rows(actuator: ActuatorParams, controller: ControllerParams,
                   design: ActuatorDesign) -> tuple[Row, ...]:
    """The actuator and controller parameters as printed (units on every value)."""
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
        ("Virtual inertia J_d", number(design.virtual_inertia, 4, KG_M2)),
        ("Virtual damping C_d", number(controller.damping, 2, "N m s/rad")),
        ("Virtual stiffness K_d", number(controller.stiffness, 2, "N m/rad")),
        ("Open-loop period (Eq. 24)", number(design.open_loop_period, 2, "s")),
    )


def actuator_views(analysis: Analysis) -> tuple[ActuatorView, ...]:
    """One actuator section per named actuator (``Analysis.actuators``), else the campaign's
    single one (none when the analysis holds no actuator design)."""
    if analysis.actuators:
        return tuple(actuator_view(analysis, a.design, a.parameters, f"Actuator {a.name}",
                                   f"actuator-{index + 1}", f"bandwidth-{index + 1}")
                     for index, a in enumerate(analysis.actuators) if a.design is not None)
    if analysis.actuator_design is None:
        return ()
    return (actuator_view(analysis, analysis.actuator_design, analysis.parameters.actuator),)


def actuator_view(analysis: Analysis, design: ActuatorDesign, actuator: ActuatorParams,
                  title: str = "Actuator", anchor: str = "actuator",
                  figure_id: str = "bandwidth") -> ActuatorView:
    """The section of one actuator: its parameters, inertia breakdown, bandwidths, Figure 3."""
    controller = analysis.parameters.controller
    inertia_rows: tuple[Row, ...] = (
        ("Load side J_L (Eq. 5b)", number(design.load_inertia, 4, KG_M2)),
        ("Motor side J_M (Eq. 5a)", f"{design.motor_inertia:.4g}{NBSP}{KG_M2}"),
        ("Motor reflected i\u00b2 J_M", number(design.reflected_motor_inertia, 4, KG_M2)),
        ("J = J_L + i\u00b2 J_M (Eq. 17)", number(design.reflected_inertia, 4, KG_M2)),
        (f"J with eta = {design.gearbox_efficiency:g} (J_L / eta + i\u00b2 J_M)",
         number(design.reflected_inertia_with_efficiency, 4, KG_M2)),
    )
    sensitivity_rows: tuple[Row, ...] = (
        ("S_JL = J_L / J", percent(design.load_inertia_sensitivity, 2)),
        ("S_eta (erratum 5)", percent(design.efficiency_sensitivity, 2)),
    )
    bandwidth_rows: tuple[Row, ...] = tuple(
        (label, f"{number(value, 1, 'rad/s')} "
                f"({number(None if value is None else value / (2 * math.pi), 1, 'Hz')})")
        for label, value in (("Forward drive F(s), Eq. 12a, 13", design.forward_bandwidth),
                             ("Backward drive B(s), Eq. 12b, 15", design.backward_bandwidth))
    )
    table = design.figure3_table
    header = ("gear ratio i",) + tuple(
        f"{kind}, alpha\u00b2 = {ratio:g} [rad/s]"
        for ratio in table.inertia_ratios for kind in ("forward", "backward"))
    rows = tuple(
        (f"{gear:g}",) + tuple(
            MISSING if (value := getattr(table, kind)[row][col]) is None else number(value, 0)
            for row in range(len(table.inertia_ratios)) for kind in ("forward", "backward"))
        for col, gear in enumerate(table.gear_ratios)
    )
    chart = design.figure3_chart
    svg = Markup(figures.bandwidth_svg(figure_id=figure_id, gear_ratios=chart.gear_ratios,
                                       curves=figure3_curves(chart),
                                       design_gear_ratio=design.gear_ratio))
    return ActuatorView(
        parameter_rows=parameter_rows(actuator, controller, design),
        inertia_rows=inertia_rows,
        sensitivity_rows=sensitivity_rows,
        bandwidth_rows=bandwidth_rows,
        figure3_header=header,
        figure3_rows=rows,
        bandwidth_svg=svg,
        title=title,
        anchor=anchor,
    )
