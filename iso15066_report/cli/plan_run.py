"""The ``plan`` sub-command's work (its options are registered in :mod:`iso15066_report.cli`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from typing import TYPE_CHECKING

from ..errors import CampaignConfigError
from ..core.standard import speed_axis
from ..exit_codes import EXIT_INPUT, EXIT_PASS
from ..report.assemble import rejected_line
from ..report.outputs import OutputDirectoryError
from ..report.plan_view import plan_table
from ..report.tables import plan_csv

if TYPE_CHECKING:
    from ..assessment.record import Analysis


def plan_path(args: argparse.Namespace) -> Path:
    """Where the plan table goes: ``--csv FILE``, else ``plan.csv`` in the output folder
    (``-o``, default ``plan/``); an existing table is replaced only with ``--force``.

    Raises
    ------
    OutputDirectoryError
        The table exists and ``--force`` is not given, or the output folder is a file.
    """
    out = Path(getattr(args, "output", None) or "plan")
    if args.csv is None and out.exists() and not out.is_dir():
        raise OutputDirectoryError(f"{out}: exists and is not a folder")
    path = Path(args.csv) if args.csv is not None else out / "plan.csv"
    if path.exists() and not getattr(args, "force", False):
        raise OutputDirectoryError(
            f"{path}: a plan table is already there; pass --force to replace it, or choose "
            "another output folder (-o)")
    return path


def run_plan(args: argparse.Namespace) -> int:
    """Run ``iso15066-report plan`` for parsed ``args``; return the exit code (0 planned, 2 an
    input file rejected or no trial)."""
    logdir = Path(args.logdir)
    if not logdir.is_dir():
        raise CampaignConfigError(f"{logdir}: not a folder (expected a campaign folder)")
    from ..assessment.campaign.pipeline import analyze

    csv_path = plan_path(args)
    if getattr(args, "twin", None) is not None:
        from ..twin.calibrated import load_twin

        load_twin(args.twin)  # a bad twin file fails now, naming the key, before the analysis

    analysis = analyze(logdir, jobs=args.jobs, alpha=args.alpha)
    if not analysis.trials:
        raise CampaignConfigError(
            f"{logdir}: no trial to plan from (expected *.mcap or NAME.csv with NAME.force.csv)")
    name = args.logdir.rstrip("/\\") or args.logdir
    with speed_axis.using(analysis.speed_axis):  # the plan's speeds in the campaign's unit
        return _plan(analysis, args, logdir, name, csv_path)


def _plan(analysis: Analysis, args: argparse.Namespace, logdir: Path, name: str,
          csv_path: Path) -> int:
    from ..assessment.plan.plan import plan_tests
    from ..defaults import DEFAULT_BUDGET

    plan = plan_tests(analysis, folder=logdir, name=name,
                      budget=DEFAULT_BUDGET if args.budget is None else args.budget,
                      repetitions=args.repetitions,
                      confirmation_repetitions=args.confirmation_repetitions,
                      simulate_into=args.simulate_into, planned_only=args.planned_only,
                      twin=getattr(args, "twin", None))
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    csv_path.write_bytes(plan_csv(plan).encode("utf-8"))
    print(plan_table(plan))
    print("")
    print(f"wrote {csv_path}")
    for rejected in analysis.rejected:
        print(f"iso15066-report: rejected {rejected_line(rejected.path, rejected.reason)}",
              file=sys.stderr)
    return EXIT_INPUT if analysis.rejected else EXIT_PASS
