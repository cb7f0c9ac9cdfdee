"""What the report templates print: plain, already formatted rows (the "view").

The templates never format a number or look anything up: :func:`build_view` in
:mod:`iso15066_report.report.assemble` turns an :class:`~iso15066_report.assessment.record.Analysis`
into a :class:`ReportView` whose every number is a string with its unit. Keeping the view flat
keeps the templates readable and makes the HTML and the PDF print exactly the same text.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from markupsafe import Markup

from ..core.standard import speed_axis

NBSP = "\u00a0"
MISSING = "\u2014"  # em dash: no value


def number(value: float | None, digits: int = 1, unit: str = "") -> str:
    """``value`` with ``digits`` decimals and its unit, or an em dash when there is none.

    >>> number(259.94, 1, "N"), number(None, 1, "N"), number(0.45, 3, "m/s")
    ('259.9\\xa0N', '\u2014', '0.450\\xa0m/s')
    """
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return MISSING
    text = f"{value:,.{digits}f}".replace(",", NBSP) if abs(value) >= 10_000 else f"{value:.{digits}f}"
    if text.startswith("-") and float(text.replace(NBSP, "")) == 0.0:
        text = text[1:]
    return f"{text}{NBSP}{unit}" if unit else text


def speed_number(value: float | None, digits: int = 0) -> str:
    """A speed with the campaign's unit (``"2450 rpm"``, or ``"239 mm/s"`` on a contact-speed
    axis, :mod:`~iso15066_report.core.standard.speed_axis`): every printed speed goes through it.

    >>> speed_number(2450.0), speed_number(None)
    ('2450\\xa0rpm', '—')
    """
    return number(value, digits, speed_axis.unit())


def percent(value: float | None, digits: int = 1) -> str:
    """A fraction (0.085) printed as a percentage (``8.5 %``).

    >>> percent(0.085), percent(-0.35, 0)
    ('8.5\\xa0%', '-35\\xa0%')
    """
    return MISSING if value is None else number(100.0 * value, digits, "%")


def plain(text: str) -> str:
    """``text`` for the terminal: no-break spaces as spaces."""
    return text.replace(NBSP, " ")


def text_table(header: tuple[str, ...], rows: list[tuple[str, ...]], right: set[int]
               ) -> list[str]:
    """A plain-text table: ``header``, a dashed line, ``rows``; every column as wide as its
    widest cell, the columns numbered in ``right`` right-aligned, two spaces between."""
    rows = [tuple(plain(c) for c in row) for row in [header, *rows]]
    widths = [max(len(row[k]) for row in rows) for k in range(len(header))]
    lines = []
    for n, row in enumerate(rows):
        cells = [c.rjust(w) if k in right else c.ljust(w)
                 for k, (c, w) in enumerate(zip(row, widths))]
        lines.append("  ".join(cells).rstrip())
        if n == 0:
            lines.append("  ".join("-" * w for w in widths))
    return lines


def verdict_class(verdict: str) -> str:
    """CSS class of a verdict cell (``verdict-pass``, ``verdict-fail``, ``verdict-na``);
    INCOMPLETE and CHARACTERISED are not a pass, so they take the neutral class.

    >>> verdict_class("PASS"), verdict_class("NOT ASSESSED"), verdict_class("INCOMPLETE")
    ('verdict-pass', 'verdict-na', 'verdict-na')
    """
    return {"PASS": "verdict-pass", "FAIL": "verdict-fail",
            "NOT PERMISSIBLE": "verdict-fail"}.get(verdict.upper(), "verdict-na")


Row = tuple[str, str]


@dataclass(frozen=True)
class SummaryRow:
    region: str
    trials: str
    max_force: str
    limit: str
    allowed_speed: str
    conservative_speed: str
    energy_speed: str
    verdict: str
    permissible_speed: str = ""


@dataclass(frozen=True)
class TrialRow:
    trial: str
    file: str
    speed: str
    repetition: str
    peak_force: str
    quasi_static_force: str
    margin: str
    margin_percent: str
    verdict: str
    first_impact: str = ""
    reimpact: str = ""
    pressure: str = ""
    role: str = ""
    # With a force filter (its own table): the first impact's and the highest peak as
    # recorded, the filtered highest peak's change from it, the rules it breaks (or "met").
    raw_first_impact: str = ""
    raw_peak: str = ""
    filter_change: str = ""
    filter_rules: str = ""
    #: Measured over model force (Eq. 16) on the trial's largest impact.
    model_ratio: str = ""


@dataclass(frozen=True)
class FitRow:
    model: str
    chosen: bool
    slope: str
    intercept: str
    r_squared: str
    residual_se: str
    n: str
    allowed_speed: str
    conservative_speed: str
    diagnostics: str
    lack_of_fit: str = ""
    tolerance_speed: str = ""


@dataclass(frozen=True)
class ObserverRow:
    observer: str
    abs_nu: str
    half_width: str
    lag: str
    integral_error: str
    gamma: str
    impacts: str
    filtering: str = ""


@dataclass(frozen=True)
class RegionView:
    key: str
    name: str
    verdict: str
    reason: str
    notes: tuple[str, ...]
    limit_rows: tuple[Row, ...]
    speed_rows: tuple[Row, ...]
    trials: tuple[TrialRow, ...]
    fits: tuple[FitRow, ...]
    fit_caption: str
    force_speed_svg: Markup | None
    observers: tuple[ObserverRow, ...]
    observer_caption: str
    observer_svg: Markup | None
    speed_legend: str = ""
    observer_notes: tuple[str, ...] = ()
    basis: str = ""
    coverage: str = ""
    flags: tuple[str, ...] = ()
    pressure_svg: Markup | None = None
    pressure_caption: str = ""
    force_filter: str = ""  # the chosen force filter, empty without one (no raw-peak column)


@dataclass(frozen=True)
class ActuatorView:
    parameter_rows: tuple[Row, ...]
    inertia_rows: tuple[Row, ...]
    sensitivity_rows: tuple[Row, ...]
    bandwidth_rows: tuple[Row, ...]
    figure3_header: tuple[str, ...]
    figure3_rows: tuple[tuple[str, ...], ...]
    bandwidth_svg: Markup | None
    title: str = "Actuator"  # "Actuator A" for a named one
    anchor: str = "actuator"


@dataclass(frozen=True)
class FileRow:
    file: str
    sha256: str
    trial: str
    region: str


@dataclass(frozen=True)
class AppendixView:
    files: tuple[FileRow, ...]
    rejected: tuple[Row, ...]
    parameter_rows: tuple[Row, ...]
    version_rows: tuple[Row, ...]
    command_line: str
    skipped: tuple[Row, ...] = ()
    settings: tuple[tuple[str, str, str, bool], ...] = ()  # key, value with unit, default, changed


@dataclass(frozen=True)
class PlanPointRow:
    region: str
    purpose: str
    speed: str
    trials: str
    predicted_force: str
    note: str


@dataclass(frozen=True)
class PlanRegionRow:
    region: str
    tested: str
    point_speed: str
    bound_speed: str
    expected_bound: str
    bracket: str
    confirmation: str


@dataclass(frozen=True)
class PlanView:
    intro: str
    criterion: str
    points: tuple[PlanPointRow, ...]
    regions: tuple[PlanRegionRow, ...]
    notes: tuple[str, ...]
    settings: tuple[Row, ...]
    simulate_command: str


@dataclass(frozen=True)
class ReportView:
    title: str
    campaign_id: str
    campaign_rows: tuple[Row, ...]
    overall_verdict: str
    overall_statement: str
    overall_blockers: tuple[str, ...]
    max_speed_rows: tuple[Row, ...]
    limiting_region: str
    not_assessed: tuple[str, ...]
    summary: tuple[SummaryRow, ...]
    regions: tuple[RegionView, ...]
    actuators: tuple[ActuatorView, ...]  # one section per actuator (none without a design)
    appendix: AppendixView
    warnings: tuple[str, ...] = field(default=())
    max_speed_notes: tuple[str, ...] = field(default=())
    plan: PlanView | None = None  # the "Next tests" section (report.plan_view)
    tolerance_words: str = ""
    prediction_words: str = ""
    #: what the speeds are, in words ("motor speeds", or "contact speeds in mm/s")
    speed_kind: str = "motor speeds"
    rule_rows: tuple[Row, ...] = field(default=())
    coverage: str = ""
    device_rows: tuple[Row, ...] = field(default=())
    method_rows: tuple[tuple[str, str, str], ...] = field(default=())
    summary_legend: str = ""  # UNSUPPORTED_LEGEND when a summary speed is marked with it
