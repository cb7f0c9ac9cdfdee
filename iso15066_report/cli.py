"""The ``iso15066-report`` command line: ``analyze``, ``simulate``, ``bandwidth``.

Each subcommand is a ``_register_*`` function (adds its argparse sub-parser) and a ``_run_*``
function (does the work, returns the exit code). Exit codes: 0 all pass, 1 any region fails,
2 any input rejected or usage error. Errors print as one line; ``--debug`` shows the traceback.
"""

from __future__ import annotations

import argparse
import sys
from typing import Sequence

from . import __version__
from .errors import ReportError

EXIT_OK = 0
EXIT_FAIL = 1
EXIT_INPUT = 2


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
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except ReportError as error:
        if args.debug:
            raise
        print(f"iso15066-report: error: {error}", file=sys.stderr)
        return EXIT_INPUT


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
