"""Value types and options several subcommands share: report formats and kinds, the band level
alpha and the analysis levels (each within the range campaign.toml allows), ``--jobs``,
``--format`` and ``--debug``.

The shared options are added by functions, not argparse parent parsers: a parent's options come
first in a subcommand's ``--help``, and each subcommand lists them where it always has.
"""

from __future__ import annotations

import argparse
import math

from ..arguments import positive_int


def report_formats(text: str) -> tuple[str, ...]:
    """The report file formats of ``--format``: ``html``, ``pdf`` or both, in the order given."""
    names = tuple(dict.fromkeys(p.strip().lower() for p in text.split(",") if p.strip()))
    bad = [n for n in names if n not in ("html", "pdf")]
    if bad or not names:
        raise argparse.ArgumentTypeError(
            f"invalid format list {text!r}: use html, pdf or html,pdf")
    return names


def report_kinds(text: str) -> tuple[str, ...]:
    """The reports of ``--report``: ``certificate``, ``engineering`` or both."""
    names = tuple(dict.fromkeys(p.strip().lower() for p in text.split(",") if p.strip()))
    bad = [n for n in names if n not in ("certificate", "engineering")]
    if bad or not names:
        raise argparse.ArgumentTypeError(
            f"invalid report list {text!r}: use certificate, engineering or "
            "certificate,engineering")
    return names


def band_alpha(text: str) -> float:
    """The band level alpha [-] of ``--alpha``: the bound of campaign.toml's [analysis] alpha."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    from ..io.ranges import RANGES  # the same bound as campaign.toml's [analysis] alpha

    bound = RANGES["analysis.alpha"]
    if not (math.isfinite(value) and bound.low <= value <= bound.high):
        raise argparse.ArgumentTypeError(
            f"alpha must lie in {bound.text()} ({bound.reason}), got {value}")
    return value


def analysis_level(key: str):  # type: ignore[no-untyped-def]
    """An argparse type for ``[analysis] key`` (coverage, confidence) within the range
    campaign.toml allows (:mod:`iso15066_report.io.ranges`), the range named in its error."""
    from ..io.ranges import range_of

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


def add_formats_option(p: argparse.ArgumentParser) -> None:
    """``--format LIST``: which report files to write (default html and pdf)."""
    p.add_argument("--format", dest="formats", type=report_formats, default=("html", "pdf"),
                   metavar="LIST", help="reports to write: html, pdf or html,pdf (default)")


def add_jobs_option(p: argparse.ArgumentParser) -> None:
    """``--jobs N``: trials analysed in N processes at once (default 1)."""
    p.add_argument("--jobs", "-j", type=positive_int, default=1, metavar="N",
                   help="trials analysed in N processes at once: this one and N - 1 "
                        "workers (default 1)")


def add_debug_option(p: argparse.ArgumentParser) -> None:
    """``--debug`` after the subcommand as well as before it (absent unless given, so the
    top-level one stands)."""
    p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                   help="show tracebacks on errors")
