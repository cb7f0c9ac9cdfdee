"""The ``analyze`` sub-command's work (its options are registered in :mod:`iso15066_report.cli`).

Order: check the arguments and the output folder (fail in a second, not after the analysis),
analyse with a progress bar over the trials on stderr, write every output into a staging folder
and move it into place, print the summary table, name each rejected file on stderr, return the
exit code of :func:`.terminal.exit_code`.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import warnings
from pathlib import Path
from typing import Sequence

from ..errors import CampaignConfigError
from ..core.standard import speed_axis
from ..io.campaign.campaign import CAMPAIGN_FILE, load_campaign_config
from ..core.observers.estimators import ObserverParams
from ..report.assemble import rejected_line
from ..report.outputs import check_output_dir, write_outputs
from ..report.terminal import exit_code, summary_table
from ..report.text import strip_controls, terminal_text


def observer_overrides(args: argparse.Namespace, logdir: Path,
                       fields: Sequence[str]) -> ObserverParams | None:
    """The campaign's observer gains with the ``--observer-*`` options applied; None if none."""
    overrides = {f: getattr(args, f"observer_{f}") for f in fields
                 if getattr(args, f"observer_{f}", None) is not None}
    if not overrides:
        return None  # analyze() takes the campaign's [observer] section
    toml = logdir / CAMPAIGN_FILE
    base = load_campaign_config(toml).observer if toml.is_file() else ObserverParams()
    return dataclasses.replace(base, **overrides)


def run_analyze(args: argparse.Namespace, observer_fields: Sequence[str]) -> int:
    """Run ``iso15066-report analyze`` for parsed ``args``; return the exit code."""
    logdir, outdir = Path(args.logdir), Path(args.outdir)
    if not logdir.is_dir():
        raise CampaignConfigError(f"{logdir}: not a folder (expected a campaign folder)")
    if outdir.resolve() == logdir.resolve():
        raise CampaignConfigError(f"{outdir}: the output folder must not be the campaign folder")
    check_output_dir(outdir, force=args.force)
    observer = observer_overrides(args, logdir, observer_fields)
    limits = getattr(args, "limits", None)
    if limits is not None:
        from ..core.standard.limits_compare import load_lab_limits

        load_lab_limits(limits)  # a bad table fails now, naming the row, before any analysis

    from ..assessment.campaign.pipeline import analyze  # heavy imports only once the arguments are good

    bar = None
    if not args.quiet:
        from tqdm import tqdm

        # disable=None: a bar on a terminal, nothing when stderr is a file or a pipe.
        bar = tqdm(total=0, unit="trial", desc="analysing", file=sys.stderr, leave=False,
                   disable=None)

    def progress(done: int, total: int) -> None:
        if bar is not None:
            if bar.total != total:
                bar.total = total
                bar.refresh()
            bar.update(done - bar.n)

    try:
        analysis = analyze(logdir, jobs=args.jobs, observer=observer, alpha=args.alpha,
                           progress=progress, limits=limits,
                           coverage=getattr(args, "coverage", None),
                           confidence=getattr(args, "confidence", None))
    finally:
        if bar is not None:
            bar.close()
    if not analysis.trials and not analysis.rejected:
        skipped = "; ".join(f"{f.path}: {f.reason}" for f in analysis.skipped[:5])
        raise CampaignConfigError(
            f"{logdir}: no trial files found (expected *.mcap or NAME.csv with NAME.force.csv)"
            + (f"; not read: {skipped}" if skipped else ""))
    analysis = dataclasses.replace(analysis, command=("iso15066-report", *args.argv))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")  # matplotlib, numpy: one line each, never raw text
        written = write_outputs(
            analysis, outdir, formats=args.formats, force=args.force,
            reports=getattr(args, "reports", ("certificate", "engineering")),
            campaign_folder=logdir,
            log=lambda line: print("iso15066-report: " + terminal_text(line), file=sys.stderr))
    for line in dict.fromkeys(f"{w.category.__name__}: {w.message}" for w in caught):
        print("iso15066-report: warning: " + terminal_text(line), file=sys.stderr)
    if not args.quiet:  # names from the logs without control or bidi characters
        with speed_axis.using(analysis.speed_axis):  # the summary in the campaign's unit
            summary = summary_table(analysis)
        print("\n".join(strip_controls(line) for line in summary.splitlines()))
        print("")
    print("wrote " + ", ".join(str(p) for p in written))
    for rejected in analysis.rejected:
        print("iso15066-report: rejected "
              + terminal_text(rejected_line(rejected.path, rejected.reason)), file=sys.stderr)
    for skipped in analysis.skipped:
        print("iso15066-report: not read " + terminal_text(f"{skipped.path}: {skipped.reason}"),
              file=sys.stderr)
    for name in analysis.missing_trials:
        print("iso15066-report: missing " + terminal_text(name) + ": listed in [trials] of "
              "campaign.toml, no such file", file=sys.stderr)
    return exit_code(analysis)
