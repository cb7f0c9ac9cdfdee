"""The ``plan`` subcommand's options (its work: :mod:`iso15066_report.cli.plan_run`)."""

from __future__ import annotations

import argparse

from ..arguments import bounded_int
from ..defaults import DEFAULT_BUDGET, DEFAULT_REPETITIONS, MIN_CONFIRMATION
from .options import add_debug_option, add_jobs_option, band_alpha

_PLAN_EXAMPLES = """\
examples:
  iso15066-report plan sample_logs
      the next tests per body region, plan/plan.csv, and the simulate command that rehearses them
  iso15066-report plan logs -o out --budget 9 --simulate-into rehearsal
      9 design trials per region (3 points of 3), the table in next.csv, the twin's folder

exit codes: 0 a plan was made, 2 an input file was rejected (the plan stands on the others),
no trial found, or a usage or campaign.toml error, 3 internal error.
"""

#: Most trials ``plan`` designs per region and per point: a region's campaign is tens of
#: trials, 200 is days of a lab's work (--budget 100000000 searched for hours; 200 takes as
#: long as the default 6, 1000 four times as long).
MAX_PLANNED = 200


def confirmation_size(text: str) -> int:
    """The trials of a confirmation set: at least ``defaults.MIN_CONFIRMATION``, at most
    :data:`MAX_PLANNED`."""
    value = bounded_int(1, MAX_PLANNED, "trials a lab can run")(text)
    if value < MIN_CONFIRMATION:
        raise argparse.ArgumentTypeError(
            f"a confirmation set needs at least {MIN_CONFIRMATION} trials, got {value}")
    return value


def register(sub: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
    """Add the ``plan`` sub-parser."""
    p = sub.add_parser(
        "plan",
        help="plan the next tests: bracket each region's limit, shrink the bound, confirm",
        description=(
            "Read LOGDIR as analyze does and propose, per body region: speeds that bracket the "
            "speed where the force reaches the limit when the tested speeds do not yet lie on "
            "both sides of it; the design trials (--budget) that raise the bound's speed at the "
            "limit the most (the least variance of the inverse prediction: points near the "
            "crossing and at the end of the range); the confirmation set (at least 3 trials) "
            "at the application's operating speed or today's bound speed, each to stay below "
            "the limit less the device's uncertainty U. Prints a table, writes plan.csv and "
            "prints the iso15066-report simulate command that runs the plan on the virtual twin."
        ),
        epilog=_PLAN_EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("logdir", metavar="LOGDIR", help="campaign folder")
    p.add_argument("--budget", type=bounded_int(0, MAX_PLANNED, "trials a lab can run"),
                   default=None, metavar="N",
                   help="design trials per region beyond bracket and confirmation "
                        f"(default {DEFAULT_BUDGET})")
    p.add_argument("--repetitions", type=bounded_int(1, MAX_PLANNED, "trials a lab can run"),
                   default=DEFAULT_REPETITIONS, metavar="N",
                   help=f"trials per bracket and design point (default {DEFAULT_REPETITIONS}, "
                        "what labs do)")
    p.add_argument("--confirmation-repetitions", type=confirmation_size,
                   default=MIN_CONFIRMATION, metavar="N",
                   help=f"trials of the confirmation set (default and minimum {MIN_CONFIRMATION})")
    p.add_argument("-o", "--output", default="plan", metavar="DIR",
                   help="folder the plan table plan.csv is written into (default plan/)")
    p.add_argument("--csv", default=None, metavar="FILE",
                   help="write the plan table to FILE instead of DIR/plan.csv")
    p.add_argument("--force", action="store_true",
                   help="replace an existing plan table (otherwise refused, like analyze)")
    p.add_argument("--simulate-into", default=None, metavar="DIR",
                   help="the folder the printed simulate command writes (default LOGDIR_next)")
    p.add_argument("--twin", default=None, metavar="FILE",
                   help="rehearse on the twin calibrated in FILE (the [twin] block of "
                        "iso15066-report calibrate): the printed simulate command uses it")
    p.add_argument("--planned-only", action="store_true",
                   help="the printed simulate command runs the planned points only (a new "
                        "campaign of the next tests), not the tested ones as well")
    add_jobs_option(p)
    p.add_argument("--alpha", type=band_alpha, default=None, metavar="A",
                   help="band level as for analyze (default: campaign.toml [analysis] alpha)")
    add_debug_option(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Plan the next tests of the campaign."""
    from .plan_run import run_plan

    return run_plan(args)
