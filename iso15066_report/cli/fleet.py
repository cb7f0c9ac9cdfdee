"""The ``fleet`` subcommand: its options, and its run over :mod:`iso15066_report.fleet.runner`
(the campaigns' outcomes and their counts printed)."""

from __future__ import annotations

import argparse
import sys

from ..arguments import positive_int
from ..errors import ReportError, require_extra
from .options import add_debug_option, add_formats_option, band_alpha

_FLEET_EXAMPLES = """\
examples:
  iso15066-report fleet cells/ -o fleet-report
      every campaign under cells/ on a local Dask cluster (one worker per core)
  iso15066-report fleet /shared/cells -o /shared/fleet --scheduler tcp://scheduler-host:8786
      on a running cluster (dask scheduler / dask worker); paths shared by all workers
  iso15066-report fleet cells/ -o fleet-report --force --format html
      redo every campaign, HTML reports only

exit code: the most severe of the campaigns' (3 > 2 > 1 > 4 > 5 > 0; a campaign that could
not be analysed counts as 2, or 3 for an internal error).
"""


def register(sub: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
    """Add the ``fleet`` sub-parser."""
    p = sub.add_parser(
        "fleet",
        help="analyse every campaign folder under ROOT on Dask and write a fleet summary",
        description=(
            "Find every campaign folder under ROOT (a folder with campaign.toml) and analyse each "
            "on Dask distributed, writing its report into OUTDIR/<campaign id>/ as analyze "
            "writes it. A campaign whose files did not change since its report was written is "
            "skipped (--force redoes it); a failing campaign is reported and the others go on. "
            "Then OUTDIR/fleet.csv and OUTDIR/fleet.html: one row per campaign and region, and "
            "the trend of maximum speed and observer error for each actuator and controller."
        ),
        epilog=_FLEET_EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("root", metavar="ROOT", help="folder holding campaign folders")
    p.add_argument("-o", "--output", dest="outdir", metavar="OUTDIR", required=True,
                   help="output folder (created); one subfolder per campaign")
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="a running Dask scheduler, e.g. tcp://HOST:8786 (default: a LocalCluster)")
    p.add_argument("--workers", type=positive_int, default=None, metavar="N",
                   help="LocalCluster worker processes (default: one per core)")
    add_formats_option(p)
    p.add_argument("--alpha", type=band_alpha, default=None, metavar="A",
                   help="band level for every campaign (default: each campaign.toml's)")
    p.add_argument("--force", action="store_true", help="redo campaigns whose inputs did not change")
    p.add_argument("--quiet", "-q", action="store_true", help="no progress bar")
    add_debug_option(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Analyse every campaign under ROOT; print the failed ones and the counts."""
    require_extra("fleet")
    if "pdf" in args.formats:
        from ..report.pdf_engine import require_engine

        require_engine()
    from ..fleet.runner import fleet_exit_code, run_fleet

    if args.scheduler and args.workers:
        raise ReportError("--workers sizes the local cluster; it cannot be used with --scheduler")
    outcomes = run_fleet(args.root, args.outdir, scheduler=args.scheduler, workers=args.workers,
                         formats=args.formats, alpha=args.alpha, force=args.force,
                         progress=not args.quiet)
    for outcome in outcomes:
        if outcome.status == "failed":
            print(f"iso15066-report: campaign {outcome.campaign_id} failed: {outcome.error}",
                  file=sys.stderr)
    counts = {s: sum(o.status == s for o in outcomes) for s in ("analysed", "skipped", "failed")}
    print(f"{len(outcomes)} campaigns: {counts['analysed']} analysed, {counts['skipped']} "
          f"unchanged (skipped), {counts['failed']} failed")
    print(f"wrote {args.outdir}/fleet.csv, {args.outdir}/fleet.html")
    return fleet_exit_code(outcomes)
