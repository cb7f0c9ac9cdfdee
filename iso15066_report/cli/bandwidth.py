"""The ``bandwidth`` subcommand's options (its work: :mod:`iso15066_report.cli.bandwidth_run`)."""

from __future__ import annotations

import argparse

from .options import add_debug_option

_BANDWIDTH_EXAMPLES = """\
examples:
  iso15066-report bandwidth
      the paper's actuator (Table 2): forward and backward drive bandwidths
  iso15066-report bandwidth --campaign sample_logs/campaign.toml --plot bw.svg
      the actuator of a campaign, and the Figure 3 chart as SVG
  iso15066-report bandwidth --gear-ratio 100 --inertia-ratios 1,10,100
"""


def positive_list(text: str) -> tuple[float, ...]:
    """Comma-separated positive numbers (inertia ratios [-], gear ratios [-])."""
    try:
        values = tuple(float(p) for p in text.split(",") if p.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}") from None
    if not values or any(v <= 0 for v in values):
        raise argparse.ArgumentTypeError(f"expected positive numbers, got {text!r}")
    return values


def register(sub: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
    """Add the ``bandwidth`` sub-parser."""
    p = sub.add_parser(
        "bandwidth",
        help="forward and backward drive bandwidth of the actuator (Eq. 12-15, Figure 3)",
        description=(
            "Print the forward drive F(s) and backward drive B(s) bandwidths of the actuator "
            "(double-inertia model, Eq. 12-15) and the Figure 3 table: both bandwidths against "
            "gear ratio for several inertia ratios alpha^2 = J_L / J_M."
        ),
        epilog=_BANDWIDTH_EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--campaign", metavar="TOML", default=None,
                   help="take the actuator from this campaign.toml (default: Table 2)")
    p.add_argument("--gear-ratio", type=float, default=None, metavar="I",
                   help="override the gear ratio i [-], keeping the motor and load inertias "
                        "(J_hat becomes J_L + i^2 J_M)")
    p.add_argument("--stiffness", type=float, default=None, metavar="K",
                   help="override the gearbox stiffness K_s [N m/rad]")
    p.add_argument("--inertia-ratios", type=positive_list, default=(1.0, 10.0, 100.0),
                   metavar="LIST", help="alpha^2 values of the Figure 3 table (default 1,10,100)")
    p.add_argument("--gear-ratios", type=positive_list,
                   default=(10.0, 30.0, 100.0, 222.0, 300.0, 1000.0), metavar="LIST",
                   help="gear ratios of the Figure 3 table")
    p.add_argument("--plot", metavar="FILE", default=None,
                   help="write the Figure 3 chart (.svg, .png or .pdf)")
    add_debug_option(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print the bandwidths (and write the chart)."""
    from .bandwidth_run import run_bandwidth

    return run_bandwidth(args)
