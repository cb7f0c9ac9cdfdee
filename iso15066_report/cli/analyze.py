"""The ``analyze`` subcommand's options (its work: :mod:`iso15066_report.cli.analyze_run`)."""

from __future__ import annotations

import argparse

from ..arguments import OBSERVER_OPTIONS
from ..exit_codes import EXIT_CODES_HELP
from .options import (add_debug_option, add_formats_option, add_jobs_option, analysis_level,
                      band_alpha, report_kinds)

_ANALYZE_EXAMPLES = """\
examples:
  iso15066-report analyze sample_logs -o report
      HTML and PDF report, metrics.json, impacts.csv and regions.csv in report/
  iso15066-report analyze logs/2026-01 -o out --format html --jobs 2 --force
      HTML only, two processes, replace the report already in out/
  iso15066-report analyze logs -o out --alpha 0.05 --observer-hosm-gain 80
      95 % bands, HOSM gain N = 80 instead of the campaign's

""" + EXIT_CODES_HELP


def register(sub: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
    """Add the ``analyze`` sub-parser."""
    p = sub.add_parser(
        "analyze",
        help="analyse a campaign folder and write the compliance report",
        description=(
            "Read every trial of LOGDIR (campaign.toml plus *.mcap or NAME.csv/NAME.force.csv "
            "files), re-run the simple and HOSM observers offline, fit peak force against "
            "speed per body region and write the certificate (report.html, report.pdf), the "
            "engineering report (engineering.html, engineering.pdf), metrics.json, "
            "impacts.csv and regions.csv into OUTDIR. Files are written into a temporary "
            "folder first and moved into place, so a failed run leaves no half report."
        ),
        epilog=_ANALYZE_EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("logdir", metavar="LOGDIR", help="campaign folder")
    p.add_argument("-o", "--output", dest="outdir", metavar="OUTDIR", required=True,
                   help="output folder (created; must be empty unless --force)")
    add_formats_option(p)
    p.add_argument("--report", dest="reports", type=report_kinds,
                   default=("certificate", "engineering"), metavar="LIST",
                   help="which reports: certificate (report.html/.pdf, the customer's), "
                        "engineering (engineering.html/.pdf: observers, actuator, every "
                        "setting) or certificate,engineering (default); metrics.json and "
                        "the CSV tables are the same either way")
    add_jobs_option(p)
    p.add_argument("--alpha", type=band_alpha, default=None, metavar="A",
                   help="band level: (1 - A) confidence and prediction bands "
                        "(default: campaign.toml [analysis] alpha, else 0.1 = the paper's 90 %%)")
    p.add_argument("--limits", metavar="FILE", default=None,
                   help="a limits table in the format of the package's ISO/TS 15066:2016 table "
                        "(a newer edition or a stricter company rule; validated) (default: "
                        "campaign.toml [analysis] limits, else the package's table)")
    p.add_argument("--coverage", type=analysis_level("coverage"), default=None, metavar="P",
                   help="coverage p of the one-sided upper tolerance bound the maximum "
                        "permissible speed stands on: with confidence C, at most 1 - P of "
                        "contacts exceed the limit (default: campaign.toml [analysis] coverage, "
                        "else 0.95)")
    p.add_argument("--confidence", type=analysis_level("confidence"), default=None, metavar="C",
                   help="confidence 1 - alpha of that tolerance bound (default: campaign.toml "
                        "[analysis] confidence, else 1 - alpha = 0.90)")
    for option, field, text in OBSERVER_OPTIONS:
        p.add_argument(option, dest=f"observer_{field}", type=float, default=None,
                       metavar="X", help=f"{text} (default: campaign.toml [observer])")
    p.add_argument("--force", action="store_true",
                   help="replace the report in a non-empty OUTDIR: only the files an earlier "
                        "run listed in OUTDIR/manifest.json (all at once; its report.pdf goes "
                        "too when only html is written now); other files are kept")
    p.add_argument("--quiet", "-q", action="store_true",
                   help="no progress bar and no summary table")
    add_debug_option(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Analyse the campaign (the PDF engine checked first, before the analysis)."""
    from .analyze_run import run_analyze

    if "pdf" in args.formats:  # before the analysis, not after it
        from ..report.pdf_engine import require_engine

        require_engine()

    return run_analyze(args, [field for _, field, _ in OBSERVER_OPTIONS])
