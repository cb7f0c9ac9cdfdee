"""The fleet summary: ``fleet.csv`` and ``fleet.html`` from the campaigns' metrics.json.

One row per campaign and body region (one row for a campaign that failed): device, date,
actuator and controller, the region's verdict and maximum permissible speed [rpm] (the speed
the campaign's report gives: :attr:`RegionResult.permissible_speed`, the tolerance bound,
capped at failing trials) with its basis and note, the campaign's verdict and maximum for the
row's actuator, the regions not assessed, and the observer error (mean |nu| over the
campaign's impacts, Eq. 26 basis, per observer). A campaign with named actuators
(``[actuators.NAME]``) gives each region row its own actuator: motor speeds behind different
gearboxes are not comparable. Campaigns of the same actuator and controller (equal
parameters) form a series; ``fleet.html`` plots each series' maximum speed and observer error
against the campaign date, so drift between re-validations shows. Nothing is recomputed:
every number is read from a campaign's Analysis record.
"""

from __future__ import annotations

import csv
import dataclasses
import datetime as dt
import io
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

from markupsafe import Markup

from ..report.figures import figure_svg, in_report_style
from ..report.render import report_environment
from ..report.speed_reasons import note_words
from ..report.text import csv_cell

if TYPE_CHECKING:  # pragma: no cover
    from ..assessment.record import Analysis, OverallResult, SpeedBound
    from .runner import CampaignOutcome

COLUMNS = (
    "campaign_id", "status", "folder", "device", "date", "actuator_name", "actuator", "controller",
    "region", "region_verdict", "max_speed_rpm", "max_speed_basis", "max_speed_note",
    "campaign_verdict", "campaign_max_speed_rpm", "campaign_max_speed_provisional",
    "regions_not_assessed", "hosm_mean_abs_nu",
    "simple_mean_abs_nu", "exit_code", "error",
)
"""Columns of fleet.csv (speeds in rpm of the motor, |nu| dimensionless; a contact-speed
campaign's speeds in mm/s, its ``actuator`` cell saying so: :data:`CONTACT_SPEED_ACTUATOR`,
its own series). ``actuator_name``:
the region's ``[actuators.NAME]`` (empty for the unnamed ``[actuator]``);
``campaign_max_speed_rpm``: the campaign's maximum for that actuator;
``campaign_max_speed_provisional``: "true" when that maximum stands on incomplete data (a
region's speed provisional, or the campaign INCOMPLETE: :attr:`OverallResult.provisional`)."""


def _load(outcome: "CampaignOutcome") -> "Analysis | None":
    from ..assessment.record import Analysis

    path = Path(outcome.outdir) / "metrics.json" if outcome.outdir else None
    if outcome.status == "failed" or path is None or not path.is_file():
        return None
    return Analysis.from_json(path.read_text(encoding="utf-8"))


#: The ``actuator`` cell of a contact-speed campaign (a robot arm: no actuator, mm/s).
CONTACT_SPEED_ACTUATOR = "none: a robot arm, speeds are contact speeds in mm/s"


def actuator_label(analysis: "Analysis", name: str | None = None) -> tuple[str, str]:
    """Short descriptions of an actuator of the campaign (``name``: a named one, None: the
    campaign's) and of the controller the campaign was analysed with."""
    if analysis.speed_axis == "contact_speed_mm_s":  # never in one series with motor speeds
        return CONTACT_SPEED_ACTUATOR, "none"
    a, c = _actuator(analysis, name)[0], analysis.parameters.controller
    actuator = f"i={a.gear_ratio:g} J={a.reflected_inertia:g} kg m2 l={a.lever_arm:g} m"
    controller = f"inertia ratio {c.inertia_ratio:g}, D={c.damping:g}, K={c.stiffness:g}"
    return actuator, controller


def _actuator(analysis: "Analysis", name: str | None):  # -> (ActuatorParams, OverallResult)
    """The parameters and the overall result of the actuator ``name`` (None: the campaign's
    single actuator, or the campaign's own when it has named ones)."""
    for assessment in analysis.actuators:
        if assessment.name == name:
            return assessment.parameters, assessment.overall
    return analysis.parameters.actuator, analysis.overall


def _actuator_names(analysis: "Analysis") -> list[str | None]:
    return [a.name for a in analysis.actuators] or [None]


def speed_basis(overall_basis: str, bound: "SpeedBound") -> str:
    """The basis column: which speed, its status, the rule that set it and its
    marks.

    >>> from iso15066_report.assessment.record import SpeedBound
    >>> speed_basis("tolerance_speed", SpeedBound("bounded", 300.0, provisional=True))
    'tolerance_speed (bounded, provisional)'
    >>> speed_basis("tolerance_speed", SpeedBound("bounded", 400.0,
    ...                                           basis="capped_at_tested_speed"))
    'tolerance_speed (bounded, capped_at_tested_speed)'
    """
    marks = [bound.status] + ([bound.basis] if bound.basis and bound.speed_rpm is not None
                              else []) + [word for word, on in (("extrapolated", bound.extrapolated),
                                                    ("unsupported", bound.unsupported),
                                                    ("provisional", bound.provisional)) if on]
    return f"{overall_basis} ({', '.join(marks)})"


def _abs_nu(analysis: "Analysis") -> dict[str, float | None]:
    return {a.observer: a.mean_abs_nu for a in analysis.observers.aggregates}


def _number(value: float | None) -> str:
    return "" if value is None else repr(float(value))


def _maximum(overall: "OverallResult") -> dict[str, str]:
    """The campaign maximum's cells: the speed [rpm] and whether it is provisional."""
    speed = overall.motor_speed_rpm
    return {"campaign_max_speed_rpm": _number(speed),
            "campaign_max_speed_provisional": "" if speed is None else
            ("true" if overall.provisional else "false")}


def fleet_rows(outcomes: Sequence["CampaignOutcome"]) -> list[dict[str, str]]:
    """The rows of fleet.csv, in campaign order then the report's region order."""
    rows = []
    for outcome in outcomes:
        base = {k: "" for k in COLUMNS}
        base.update(campaign_id=outcome.campaign_id, status=outcome.status, folder=outcome.folder,
                    exit_code=str(outcome.exit_code), error=outcome.error)
        analysis = _load(outcome)
        if analysis is None:
            rows.append(base)
            continue
        overall = analysis.overall
        nu = _abs_nu(analysis)
        base.update(
            device=analysis.campaign.device, date=analysis.campaign.date or "",
            campaign_verdict=overall.verdict,
            regions_not_assessed=" ".join(overall.regions_not_assessed),
            hosm_mean_abs_nu=_number(nu.get("hosm")), simple_mean_abs_nu=_number(nu.get("simple")),
        )
        if not analysis.regions:
            for name in _actuator_names(analysis):
                actuator, controller = actuator_label(analysis, name)
                rows.append({**base, "actuator_name": name or "", "actuator": actuator,
                             "controller": controller,
                             **_maximum(_actuator(analysis, name)[1])})
        for region in analysis.regions:
            actuator, controller = actuator_label(analysis, region.actuator)
            mine = _actuator(analysis, region.actuator)[1]
            bound = region.permissible_speed
            rows.append({**base, "actuator_name": region.actuator or "", "actuator": actuator,
                         "controller": controller, "region": region.key,
                         "region_verdict": region.verdict,
                         "max_speed_rpm": _number(bound.speed_rpm if bound.is_number else None),
                         "max_speed_basis": speed_basis(mine.basis, bound),
                         "max_speed_note": note_words(bound), **_maximum(mine)})
    return rows


@dataclasses.dataclass(frozen=True)
class SeriesPoint:
    """One campaign of a series: its date, maximum speed [rpm] and observer errors."""

    date: dt.date
    campaign_id: str
    max_speed_rpm: float | None
    abs_nu: dict[str, float | None]


def calendar_date(text: str) -> dt.date | None:
    """The calendar day of a campaign's date, or None when it is not an ISO 8601 date.

    The record's date is the recordings' (ISO) when they give one, else the lab's as written in
    campaign.toml, which may be any text: only an ISO date can be placed on a trend's axis.

    >>> calendar_date("2026-12-22"), calendar_date("2026-12-22T09:30:00")
    (datetime.date(2026, 12, 22), datetime.date(2026, 12, 22))
    >>> calendar_date("22.12.2026") is None and calendar_date("") is None
    True
    """
    try:
        return dt.date.fromisoformat(text)
    except ValueError:
        pass
    try:
        return dt.datetime.fromisoformat(text).date()
    except ValueError:
        return None


def series(outcomes: Sequence["CampaignOutcome"]) -> dict[tuple[str, str], list[SeriesPoint]]:
    """Campaigns grouped by (actuator, controller) label, each group in date order; a campaign
    without an ISO date is not on a trend (:func:`undated_campaigns` names it)."""
    groups: dict[tuple[str, str], list[SeriesPoint]] = {}
    for outcome in outcomes:
        analysis = _load(outcome)
        day = calendar_date(analysis.campaign.date or "") if analysis is not None else None
        if analysis is None or day is None:
            continue
        for name in _actuator_names(analysis):  # each named actuator its own series
            groups.setdefault(actuator_label(analysis, name), []).append(SeriesPoint(
                day, outcome.campaign_id,
                _actuator(analysis, name)[1].motor_speed_rpm, _abs_nu(analysis)))
    return {k: sorted(v, key=lambda p: (p.date, p.campaign_id)) for k, v in groups.items()}


def undated_campaigns(outcomes: Sequence["CampaignOutcome"]) -> list[str]:
    """The analysed campaigns left off the trends, each with the date it gives ("no date", or
    the lab's text that is not an ISO date), e.g. ``"C-7 (22.12.2026)"``."""
    out = []
    for outcome in outcomes:
        analysis = _load(outcome)
        if analysis is not None and calendar_date(analysis.campaign.date or "") is None:
            out.append(f"{outcome.campaign_id} ({analysis.campaign.date or 'no date'})")
    return out


@in_report_style
def trend_svg(points: Sequence[SeriesPoint], title: str, figure_id: str) -> str:
    """Maximum permissible speed [rpm] and mean |nu| per observer against campaign date."""
    from matplotlib.figure import Figure

    figure = Figure(figsize=(6.6, 4.2), layout="constrained")
    speed_axes, nu_axes = figure.subplots(2, 1, sharex=True)
    dates = [p.date for p in points]
    speeds = [p.max_speed_rpm for p in points]
    known = [(d, s) for d, s in zip(dates, speeds) if s is not None]
    if known:
        speed_axes.plot(*zip(*known), marker="o", color="#1b7837", label="maximum permissible speed")
    speed_axes.set_ylabel("max speed [mm/s]" if CONTACT_SPEED_ACTUATOR in title
                          else "max speed [rpm]")
    speed_axes.set_title(title, fontsize=8)
    for name, colour in (("hosm", "#2166ac"), ("simple", "#e08214")):
        values = [(d, p.abs_nu.get(name)) for d, p in zip(dates, points) if p.abs_nu.get(name) is not None]
        if values:
            nu_axes.plot(*zip(*values), marker="s", color=colour, label=f"{name} mean |nu|")
    nu_axes.set_ylabel("observer error |nu| [-]")
    nu_axes.set_xlabel("campaign date")
    nu_axes.legend(loc="best", frameon=False)
    figure.autofmt_xdate()
    return figure_svg(figure, figure_id)


def _csv_safe(cell: str) -> str:
    """A number as it is; any text as impacts.csv writes it (a device named "=cmd()" is shown
    as text by a spreadsheet, never run as a formula)."""
    try:
        float(cell)
        return cell
    except ValueError:
        return csv_cell(cell)


def write_csv(rows: Sequence[dict[str, str]], path: Path) -> None:
    """``fleet.csv``: the header row then one row per campaign and region."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows({k: _csv_safe(v) for k, v in row.items()} for row in rows)
    path.write_text(buffer.getvalue(), encoding="utf-8")


_SHOWN = {"max_speed_rpm": "{:.0f}", "campaign_max_speed_rpm": "{:.0f}",
          "hosm_mean_abs_nu": "{:.3f}", "simple_mean_abs_nu": "{:.3f}"}


def _shown(column: str, text: str) -> str:
    """A cell as the page prints it: speeds to 1 rpm, |nu| to 3 decimals (fleet.csv has all)."""
    if column in _SHOWN and text:
        return _SHOWN[column].format(float(text))
    return text


def _page_rows(rows: Sequence[dict[str, str]]) -> list[dict[str, Any]]:
    """The table rows as the page prints them: each row's status, campaign id (linked to its
    report unless the campaign failed) and the other cells (:func:`_shown`), without the
    folder."""
    return [{"status": row["status"], "campaign_id": row["campaign_id"],
             "linked": row["status"] != "failed",
             "cells": [_shown(c, row[c]) for c in COLUMNS[1:] if c != "folder"]}
            for row in rows]


def _trend_figures(outcomes: Sequence["CampaignOutcome"]) -> list[dict[str, Any]]:
    """One trend figure per series, in label order: its title, whether it has a single
    campaign (no trend yet) and its SVG (markup the package drew)."""
    figures = []
    for k, ((actuator, controller), points) in enumerate(sorted(series(outcomes).items())):
        title = f"{actuator}; {controller}"
        figures.append({"title": title, "single": len(points) <= 1,
                        "svg": Markup(trend_svg(points, title, f"fleet-trend-{k}"))})
    return figures


def fleet_html(outcomes: Sequence["CampaignOutcome"], rows: Sequence[dict[str, str]]) -> str:
    """The self-contained fleet page (``report/templates/fleet.html.j2``, the reports' environment):
    counts, the table, one trend figure per series."""
    counts = {s: sum(o.status == s for o in outcomes) for s in ("analysed", "skipped", "failed")}
    template = report_environment().get_template("fleet.html.j2")
    return template.render(counts={**counts, "total": len(outcomes)},
                           columns=[c for c in COLUMNS if c != "folder"],
                           rows=_page_rows(rows), figures=_trend_figures(outcomes),
                           undated=undated_campaigns(outcomes))


def write_summary(outcomes: Sequence["CampaignOutcome"], outdir: Path) -> list[Path]:
    """Write fleet.csv and fleet.html into ``outdir``; their paths."""
    rows = fleet_rows(outcomes)
    csv_path, html_path = Path(outdir) / "fleet.csv", Path(outdir) / "fleet.html"
    write_csv(rows, csv_path)
    html_path.write_text(fleet_html(outcomes, rows), encoding="utf-8")
    return [csv_path, html_path]
