"""The ``iso15066-report`` command line: ``analyze``, ``simulate``, ``bandwidth``, ``tune``.

Each subcommand's module has a ``register`` function (adds its argparse sub-parser) and a
``run`` function (does the work, returns the exit code): :mod:`.analyze`, :mod:`.bandwidth`,
:mod:`.plan`, :mod:`.fleet`, :mod:`.tune`, :mod:`.calibrate`; the options they share in
:mod:`.options`. The work of ``analyze``, ``bandwidth`` and ``plan`` is in their ``*_run``
module (:mod:`.analyze_run`, :mod:`.bandwidth_run`, :mod:`.plan_run`), imported only once the
arguments are good, so that ``--help`` stays light; ``simulate`` is the twin's
(:mod:`iso15066_report.twin.command`: the planner writes the same command line). Exit codes:
:mod:`iso15066_report.exit_codes` (0 PASS, 1 FAIL, 2 input/usage, 3 internal, 4 INCOMPLETE,
5 CHARACTERISED). Errors print as one line; ``--debug`` shows the traceback.

May import: every layer.
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import Sequence

from ..version import __version__
from ..errors import ReportError
from ..exit_codes import EXIT_INPUT, EXIT_INTERNAL
from ..exit_codes import EXIT_PASS as EXIT_OK
from ..twin.command import register as _register_simulate  # simulate's arguments: the twin's
from . import analyze, bandwidth, fleet, plan


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="iso15066-report",
        description="ISO/TS 15066 power-and-force-limiting assessment of collision tests.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    # Each subcommand module registers itself here.
    analyze.register(sub)
    _register_simulate(sub)
    bandwidth.register(sub)
    _register_tune(sub)
    fleet.register(sub)
    plan.register(sub)
    _register_calibrate(sub)
    return parser


def _register_tune(sub: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
    from .tune import register

    register(sub)


def _register_calibrate(sub: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
    from .calibrate import register

    register(sub)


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


#: The console script's thresholds of the cyclic garbage collector (``gc.set_threshold``;
#: Python's defaults are 700, 10, 10), see :func:`run`.
GC_THRESHOLDS = (50_000, 20, 20)


def run() -> None:
    """The console script: :func:`main`; its exit code is the process's (the interpreter
    shuts down normally: atexit handlers run, buffers are flushed).

    The cyclic garbage collector runs its youngest generation after every
    :data:`GC_THRESHOLDS` [0] new container objects instead of Python's 700 (the older ones
    after 20 of those): the command imports numba, scipy and matplotlib, hundreds of thousands
    of long-lived objects, and the default traverses them again and again while they load. It
    still collects (reference cycles, matplotlib's figures); the peak memory of the sample's
    analysis stays the same. Before the shutdown every object is frozen out of the collector
    (``gc.freeze``): the interpreter's last collections then skip that heap. The modules are
    still torn down and the atexit handlers still run, unlike ``os._exit``. What each buys is
    measured by ``benchmarks/library_tricks.py`` (docs/benchmarks.md). Only the console script
    sets these, never an importer of the package.
    """
    import gc

    gc.set_threshold(*GC_THRESHOLDS)
    code = main()
    gc.freeze()
    try:
        sys.stdout.flush()
    except BrokenPipeError:  # output piped into `head`: no "Exception ignored" at shutdown
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    except (OSError, ValueError):  # an already closed stream
        pass
    sys.exit(code)


def _one_line(error: BaseException) -> str:
    from ..report.text import terminal_text  # no control or bidi characters from a file name

    return terminal_text(str(error) or type(error).__name__)
