"""The ``bandwidth`` sub-command: the actuator's drive bandwidths and the Figure 3 table.

The numbers come from :mod:`iso15066_report.core.actuator.model` (Eq. 12-15); this module only chooses the
actuator, prints and plots.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from pathlib import Path

from ..core.actuator.model import ActuatorParams
from ..errors import ReportError
from ..assessment.campaign.actuator_design import (FIGURE3_GRID, bandwidth_grid, bandwidths,
                                                   figure3_curves)
from ..report.view import NBSP


def _actuator(args: argparse.Namespace) -> ActuatorParams:
    if args.campaign:
        from ..io.campaign.campaign import load_campaign_config

        actuator = load_campaign_config(Path(args.campaign)).actuator
    else:
        actuator = ActuatorParams()
    changes = {}
    if args.gear_ratio is not None:
        if args.gear_ratio < 1:
            raise ReportError(f"--gear-ratio must be at least 1, got {args.gear_ratio}")
        # Same motor, other gearbox: keep J_M and J_L, so J_hat = J_L + i^2 J_M changes.
        changes["gear_ratio"] = args.gear_ratio
        changes["reflected_inertia"] = (actuator.load_inertia
                                        + args.gear_ratio**2 * actuator.motor_inertia)
    if args.stiffness is not None:
        if args.stiffness <= 0:
            raise ReportError(f"--stiffness must be positive, got {args.stiffness}")
        changes["gearbox_stiffness"] = args.stiffness
    return dataclasses.replace(actuator, **changes) if changes else actuator


def _fmt(value: float) -> str:
    return "-" if not math.isfinite(value) else f"{value:.1f}"


def run_bandwidth(args: argparse.Namespace) -> int:
    """Print both bandwidths of the actuator and the Figure 3 table; optionally plot it."""
    if args.plot and Path(args.plot).suffix.lower() not in (".svg", ".png", ".pdf"):
        raise ReportError(f"{args.plot}: --plot needs a .svg, .png or .pdf file name")
    actuator = _actuator(args)
    j_l, j_m, k_s = actuator.load_inertia, actuator.motor_inertia, actuator.gearbox_stiffness
    forward, backward = bandwidths(j_l, j_m, actuator.gear_ratio, k_s)
    print(f"actuator: i = {actuator.gear_ratio:g}, J_L = {j_l:.4g} kg m^2, "
          f"J_M = {j_m:.4g} kg m^2, K_s = {k_s:.4g} N m/rad, "
          f"alpha^2 = J_L/J_M = {j_l / j_m:.4g}")
    for name, value in (("forward drive F(s), Eq. 12a/13", forward),
                        ("backward drive B(s), Eq. 12b/15", backward)):
        hz = value / (2 * math.pi)
        print(f"{name}: {_fmt(value)} rad/s ({_fmt(hz)} Hz)".replace(NBSP, " "))
    print("")
    print("Figure 3: bandwidth [rad/s] against gear ratio i for inertia ratios alpha^2 = J_L/J_M")
    header = ["i"] + [f"{kind} a2={a:g}" for a in args.inertia_ratios
                      for kind in ("forward", "backward")]
    rows = []
    for gear in args.gear_ratios:
        cells = [f"{gear:g}"]
        for ratio in args.inertia_ratios:
            f, b = bandwidths(j_l, j_l / ratio, gear, k_s)
            cells += [_fmt(f), _fmt(b)]
        rows.append(cells)
    widths = [max(len(r[k]) for r in [header] + rows) for k in range(len(header))]
    for row in [header] + rows:
        print("  ".join(c.rjust(w) for c, w in zip(row, widths)))
    if args.plot:
        _plot(Path(args.plot), actuator, args.inertia_ratios)
        print(f"\nwrote {args.plot}")
    return 0


def _plot(path: Path, actuator: ActuatorParams, ratios: tuple[float, ...]) -> None:
    from ..report import figures

    curves = figure3_curves(bandwidth_grid(FIGURE3_GRID, tuple(ratios), actuator.load_inertia,
                                           actuator.gearbox_stiffness))
    suffix = path.suffix.lower()
    if suffix == ".svg":
        svg = figures.bandwidth_svg(figure_id="bandwidth", gear_ratios=FIGURE3_GRID,
                                    curves=curves, design_gear_ratio=actuator.gear_ratio)
        path.write_text(svg, encoding="utf-8")
    elif suffix in (".png", ".pdf"):
        figure = figures.bandwidth_figure(gear_ratios=FIGURE3_GRID, curves=curves,
                                          design_gear_ratio=actuator.gear_ratio)
        figure.savefig(path, dpi=150, metadata={"Software": None} if suffix == ".png" else {})
    else:
        raise ReportError(f"{path}: --plot needs a .svg, .png or .pdf file name")
