"""Command-line value types and option tables shared by the subcommands (:mod:`.cli` and the
twin's ``simulate``, :mod:`iso15066_report.twin.command`). Every layer may import it; it imports
nothing of the package."""

from __future__ import annotations

import argparse
from typing import Callable

#: The observer options of ``analyze`` and ``simulate``: (option, ObserverParams field, help).
OBSERVER_OPTIONS = (
    # (option, ObserverParams field, unit/help)
    ("--observer-cutoff", "lowpass_cutoff", "low-pass cutoff on current and speed [Hz]"),
    ("--observer-l1", "luenberger_l1", "Luenberger gain l1 [1/s]"),
    ("--observer-l2", "luenberger_l2", "Luenberger gain l2 [1/s^2]"),
    ("--observer-hosm-gain", "hosm_gain", "HOSM gain N of Eq. 19 [-]"),
    ("--observer-alpha1", "hosm_alpha1", "HOSM alpha_1 of Eq. 19 [-]"),
    ("--observer-alpha2", "hosm_alpha2", "HOSM alpha_2 of Eq. 19 [-]"),
    ("--observer-alpha3", "hosm_alpha3", "HOSM alpha_3 of Eq. 19 [-]"),
)


def bounded_int(low: int, high: int, why: str = "") -> "Callable[[str], int]":
    """An argparse type: a whole number from ``low`` to ``high`` (``why`` says the bound's
    reason in the error).

    >>> bounded_int(2, 50)("5"), bounded_int(2, 50).__name__
    (5, 'whole number from 2 to 50')
    """
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text[:40]!r}") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(
                f"must be from {low} to {high}{f' ({why})' if why else ''}, got {value}")
        return value

    parse.__name__ = f"whole number from {low} to {high}"
    return parse


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not value > 0.0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text!r}")
    return value
