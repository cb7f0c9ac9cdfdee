"""The ``iso15066-report`` command line: ``analyze``, ``simulate``, ``bandwidth``, ``tune``.

Each subcommand is a ``_register_*`` function (adds its argparse sub-parser) and a ``_run_*``
function (does the work, returns the exit code). Exit codes: :mod:`iso15066_report.exit_codes`
(0 PASS, 1 FAIL, 2 input/usage, 3 internal, 4 INCOMPLETE, 5 CHARACTERISED). Errors print as one
line; ``--debug`` shows the traceback.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from typing import Sequence

from . import __version__
from .arguments import OBSERVER_OPTIONS, bounded_int, positive_int
from .errors import ReportError, require_extra
from .exit_codes import EXIT_CODES_HELP, EXIT_FAIL, EXIT_INPUT, EXIT_INTERNAL
from .exit_codes import EXIT_PASS as EXIT_OK
from .twin.command import register as _register_simulate  # simulate's arguments: the twin's


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="iso15066-report",
        description="ISO/TS 15066 power-and-force-limiting assessment of collision tests.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    # Each subcommand module registers itself here (see _register_* below).
    _register_analyze(sub)
    _register_simulate(sub)
    _register_bandwidth(sub)
    _register_tune(sub)
    _register_fleet(sub)
    _register_plan(sub)
    _register_calibrate(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code (:mod:`iso15066_report.exit_codes`)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as stop:  # usage errors (2), --help and --version (0)
        return int(stop.code or 0) if isinstance(stop.code, int) or stop.code is None else 2
    args.argv = argv
    try:
        return int(args.func(args))
    except KeyboardInterrupt:
        print("iso15066-report: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into `head`: not an error of ours
        sys.stderr.close()
        return EXIT_OK
    except (ReportError, OSError) as error:
        if args.debug:
            raise
        print(f"iso15066-report: error: {_one_line(error)}", file=sys.stderr)
        return EXIT_INPUT
    except Exception as error:  # noqa: BLE001 - one line, not a traceback, unless --debug
        if args.debug:
            raise
        print(f"iso15066-report: internal error: {type(error).__name__}: {_one_line(error)} "
              "(rerun with --debug for the traceback)", file=sys.stderr)
        return EXIT_INTERNAL


def run() -> None:
    """The console script: :func:`main`; its exit code is the process's (the interpreter
    shuts down normally: atexit handlers run, buffers are flushed)."""
    code = main()
    try:
        sys.stdout.flush()
    except BrokenPipeError:  # output piped into `head`: no "Exception ignored" at shutdown
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    except (OSError, ValueError):  # an already closed stream
        pass
    sys.exit(code)


def _one_line(error: BaseException) -> str:
    from .report.text import terminal_text  # no control or bidi characters from a file name

    return terminal_text(str(error) or type(error).__name__)


# --------------------------------------------------------------------------- analyze

_ANALYZE_EXAMPLES = """\
examples:
  iso15066-report analyze sample_logs -o report
      HTML and PDF report, metrics.json, impacts.csv and regions.csv in report/
  iso15066-report analyze logs/2026-01 -o out --format html --jobs 2 --force
      HTML only, two processes, replace the report already in out/
  iso15066-report analyze logs -o out --alpha 0.05 --observer-hosm-gain 80
      95 % bands, HOSM gain N = 80 instead of the campaign's

""" + EXIT_CODES_HELP

def _formats(text: str) -> tuple[str, ...]:
    names = tuple(dict.fromkeys(p.strip().lower() for p in text.split(",") if p.strip()))
    bad = [n for n in names if n not in ("html", "pdf")]
    if bad or not names:
        raise argparse.ArgumentTypeError(
            f"invalid format list {text!r}: use html, pdf or html,pdf")
    return names


def _reports(text: str) -> tuple[str, ...]:
    names = tuple(dict.fromkeys(p.strip().lower() for p in text.split(",") if p.strip()))
    bad = [n for n in names if n not in ("certificate", "engineering")]
    if bad or not names:
        raise argparse.ArgumentTypeError(
            f"invalid report list {text!r}: use certificate, engineering or "
            "certificate,engineering")
    return names


def _alpha(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    from .logs.ranges import RANGES  # the same bound as campaign.toml's [analysis] alpha

    bound = RANGES["analysis.alpha"]
    if not (math.isfinite(value) and bound.low <= value <= bound.high):
        raise argparse.ArgumentTypeError(
            f"alpha must lie in {bound.text()} ({bound.reason}), got {value}")
    return value


def _analysis_level(key: str):  # type: ignore[no-untyped-def]
    """An argparse type for ``[analysis] key`` (coverage, confidence) within the range
    campaign.toml allows (:mod:`.logs.ranges`), the range named in its error."""
    from .logs.ranges import range_of

    allowed = range_of("analysis", key)

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        low_ok = allowed is None or (value > allowed.low if allowed.low_open
                                     else value >= allowed.low)
        high_ok = allowed is None or (value < allowed.high if allowed.high_open
                                      else value <= allowed.high)
        if allowed is not None and not (low_ok and high_ok):
            raise argparse.ArgumentTypeError(
                f"{key} must be {allowed.text()} ({allowed.reason}), got {value}")
        return value
    return parse


def _register_analyze(sub: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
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
    p.add_argument("--format", dest="formats", type=_formats, default=("html", "pdf"),
                   metavar="LIST", help="reports to write: html, pdf or html,pdf (default)")
    p.add_argument("--report", dest="reports", type=_reports,
                   default=("certificate", "engineering"), metavar="LIST",
                   help="which reports: certificate (report.html/.pdf, the customer's), "
                        "engineering (engineering.html/.pdf: observers, actuator, every "
                        "setting) or certificate,engineering (default); metrics.json and "
                        "the CSV tables are the same either way")
    p.add_argument("--jobs", "-j", type=positive_int, default=1, metavar="N",
                   help="trials analysed in N processes at once: this one and N - 1 "
                        "workers (default 1)")
    p.add_argument("--alpha", type=_alpha, default=None, metavar="A",
                   help="band level: (1 - A) confidence and prediction bands "
                        "(default: campaign.toml [analysis] alpha, else 0.1 = the paper's 90 %%)")
    p.add_argument("--limits", metavar="FILE", default=None,
                   help="a limits table in the format of the package's ISO/TS 15066:2016 table "
                        "(a newer edition or a stricter company rule; validated) (default: "
                        "campaign.toml [analysis] limits, else the package's table)")
    p.add_argument("--coverage", type=_analysis_level("coverage"), default=None, metavar="P",
                   help="coverage p of the one-sided upper tolerance bound the maximum "
                        "permissible speed stands on: with confidence C, at most 1 - P of "
                        "contacts exceed the limit (default: campaign.toml [analysis] coverage, "
                        "else 0.95)")
    p.add_argument("--confidence", type=_analysis_level("confidence"), default=None, metavar="C",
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
    p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                   help="show tracebacks on errors")
    p.set_defaults(func=_run_analyze)


def _run_analyze(args: argparse.Namespace) -> int:
    from .report.analyze_cli import run_analyze

    if "pdf" in args.formats:  # before the analysis, not after it
        from .report.pdf_engine import require_engine

        require_engine()

    return run_analyze(args, [field for _, field, _ in OBSERVER_OPTIONS])


# --------------------------------------------------------------------------- bandwidth

_BANDWIDTH_EXAMPLES = """\
examples:
  iso15066-report bandwidth
      the paper's actuator (Table 2): forward and backward drive bandwidths
  iso15066-report bandwidth --campaign sample_logs/campaign.toml --plot bw.svg
      the actuator of a campaign, and the Figure 3 chart as SVG
  iso15066-report bandwidth --gear-ratio 100 --inertia-ratios 1,10,100
"""


def _float_list(text: str) -> tuple[float, ...]:
    try:
        values = tuple(float(p) for p in text.split(",") if p.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}") from None
    if not values or any(v <= 0 for v in values):
        raise argparse.ArgumentTypeError(f"expected positive numbers, got {text!r}")
    return values


def _register_bandwidth(sub: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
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
    p.add_argument("--inertia-ratios", type=_float_list, default=(1.0, 10.0, 100.0),
                   metavar="LIST", help="alpha^2 values of the Figure 3 table (default 1,10,100)")
    p.add_argument("--gear-ratios", type=_float_list,
                   default=(10.0, 30.0, 100.0, 222.0, 300.0, 1000.0), metavar="LIST",
                   help="gear ratios of the Figure 3 table")
    p.add_argument("--plot", metavar="FILE", default=None,
                   help="write the Figure 3 chart (.svg, .png or .pdf)")
    p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                   help="show tracebacks on errors")
    p.set_defaults(func=_run_bandwidth)


def _run_bandwidth(args: argparse.Namespace) -> int:
    from .report.bandwidth_cli import run_bandwidth

    return run_bandwidth(args)


# --------------------------------------------------------------------------- plan

_PLAN_EXAMPLES = """\
examples:
  iso15066-report plan sample_logs
      the next tests per body region, plan/plan.csv, and the simulate command that rehearses them
  iso15066-report plan logs -o out --budget 9 --simulate-into rehearsal
      9 design trials per region (3 points of 3), the table in next.csv, the twin's folder

exit codes: 0 a plan was made, 2 an input file was rejected (the plan stands on the others),
no trial found, or a usage or campaign.toml error, 3 internal error.
"""


def _non_negative_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must not be negative, got {value}")
    return value


#: Most trials ``plan`` designs per region and per point: a region's campaign is tens of
#: trials, 200 is days of a lab's work (--budget 100000000 searched for hours; 200 takes as
#: long as the default 6, 1000 four times as long).
MAX_PLANNED = 200


def _at_least_three(text: str) -> int:
    value = bounded_int(1, MAX_PLANNED, "trials a lab can run")(text)
    if value < 3:
        raise argparse.ArgumentTypeError(f"a confirmation set needs at least 3 trials, got {value}")
    return value


def _register_plan(sub: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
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
                   help="design trials per region beyond bracket and confirmation (default 6)")
    p.add_argument("--repetitions", type=bounded_int(1, MAX_PLANNED, "trials a lab can run"),
                   default=3, metavar="N",
                   help="trials per bracket and design point (default 3, what labs do)")
    p.add_argument("--confirmation-repetitions", type=_at_least_three, default=3, metavar="N",
                   help="trials of the confirmation set (default and minimum 3)")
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
    p.add_argument("--jobs", "-j", type=positive_int, default=1, metavar="N",
                   help="trials analysed in N processes at once: this one and N - 1 "
                        "workers (default 1)")
    p.add_argument("--alpha", type=_alpha, default=None, metavar="A",
                   help="band level as for analyze (default: campaign.toml [analysis] alpha)")
    p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                   help="show tracebacks on errors")
    p.set_defaults(func=_run_plan)


def _run_plan(args: argparse.Namespace) -> int:
    from .report.plan_cli import run_plan

    return run_plan(args)


# --------------------------------------------------------------------------- tune


def _register_tune(sub: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
    from .report.tune_cli import register

    register(sub)


# --------------------------------------------------------------------------- calibrate


def _register_calibrate(sub: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
    from .report.calibrate_cli import register

    register(sub)


# --------------------------------------------------------------------------- fleet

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


def _register_fleet(sub: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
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
    p.add_argument("--format", dest="formats", type=_formats, default=("html", "pdf"),
                   metavar="LIST", help="reports to write: html, pdf or html,pdf (default)")
    p.add_argument("--alpha", type=_alpha, default=None, metavar="A",
                   help="band level for every campaign (default: each campaign.toml's)")
    p.add_argument("--force", action="store_true", help="redo campaigns whose inputs did not change")
    p.add_argument("--quiet", "-q", action="store_true", help="no progress bar")
    p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                   help="show tracebacks on errors")
    p.set_defaults(func=_run_fleet)


def _run_fleet(args: argparse.Namespace) -> int:
    require_extra("fleet")
    if "pdf" in args.formats:
        from .report.pdf_engine import require_engine

        require_engine()
    from .fleet.runner import fleet_exit_code, run_fleet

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


if __name__ == "__main__":  # pragma: no cover
    run()
