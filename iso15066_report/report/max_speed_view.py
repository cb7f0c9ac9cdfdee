"""The maximum permissible speed in words: the title page's rows (motor, load and contact
speed of each maximum, its basis, the point estimate, the regions without a permissible
speed) and the notes printed under it (extrapolated, provisional, unsupported). The terminal
summary prints the same words. Selects and formats; never recomputes.
"""

from __future__ import annotations

from ..assessment.record import Analysis, OverallResult
from .speed_words import (
    EXTRAPOLATED_MARK,
    PROVISIONAL_WORDS,
    UNSUPPORTED_MARK,
    region_name,
    rule_words,
    tolerance_words,
)
from ..core.standard import speed_axis
from .view import Row, number, speed_number
from .speed_reasons import note_words, provisional_words, reasons_words


def basis_words(analysis: Analysis) -> str:
    """What the maximum permissible speed stands on, in words (title page, appendix)."""
    if analysis.overall.basis == "tolerance_speed":
        words = (f"{tolerance_words(analysis)} of first impacts and of highest peaks "
                 "reaching the limit: the lower line of the models passing lack of fit (none if "
                 "the line with intercept fails), or where the data refute it a tested speed "
                 "passing the one-sample bound; the minimum over the regions; at the tested "
                 + ("contact point" if speed_axis.is_contact() else "contact radius")
                 + " and direction only")
        if analysis.overall.status == "per actuator":
            words += (" of each actuator, one maximum per actuator (its gear ratio, reflected "
                      "inertia and lever arm set its speeds; no fit pools two actuators)")
        limiting = next((r for r in analysis.regions
                         if r.key == analysis.overall.limiting_region), None)

        if limiting is not None and limiting.permissible_speed.speed_rpm is not None and (
                limiting.tolerance_speed.speed_rpm != limiting.permissible_speed.speed_rpm):
            words += f". {limiting.name}: {note_words(limiting.permissible_speed)}"
        return words
    return analysis.overall.basis


def limiting_rule(analysis: Analysis, overall: OverallResult, actuator: str | None = None) -> str:
    """Which rule set the maximum: the limiting region's rule in words (empty without one)."""
    region = next((r for r in analysis.regions if r.key == overall.limiting_region
                   and (actuator is None or r.actuator == actuator)), None)
    if region is None:
        return ""
    return f"{region.name}: {rule_words(region.permissible_speed, analysis)}"


def holds_at_words(analysis: Analysis) -> str:
    """Where the permissible speed holds: the tested contact radius and direction only."""
    if speed_axis.is_contact():
        radius = "the tested contact point"
    elif len(analysis.actuators) > 1:
        radius = "each actuator's tested contact radius (its lever arm)"
    else:
        radius = (f"the tested contact radius (lever arm "
                  f"{number(analysis.parameters.actuator.lever_arm, 3, 'm')})")
    other = "contact point" if speed_axis.is_contact() else "radius"
    return (f"at {radius} and contact direction only; another {other} or direction needs its "
            "own tests")


def not_determined_words(analysis: Analysis, overall: OverallResult | None = None,
                         actuator: str | None = None) -> str:
    """Why the campaign (or one actuator: ``overall`` of ``actuator``) has no maximum
    permissible speed, naming the regions (never blank)."""
    overall = analysis.overall if overall is None else overall
    regions = [r for r in analysis.regions if actuator is None or r.actuator == actuator]
    if not regions or overall.status == "insufficient data" and not any(
            r.verdict != "NOT ASSESSED" for r in regions):
        return "not determined: no body region was assessed"
    names = [r.name for key in overall.regions_without_bound for r in regions if r.key == key
             and (actuator is not None or r.actuator is None or len(analysis.actuators) == 1)]
    if names:
        return (f"not determined: no permissible speed for {', '.join(names)}; every "
                "assessed region must have one (the reasons are listed with the verdict)")
    validated = [r.name for r in regions if r.verdict != "NOT ASSESSED"
                 and r.campaign_kind == "validation"]
    if validated:
        return (f"not determined: {', '.join(validated)} measured at the operating speed only "
                "(a validation by repetitions there, no speed sweep); a permissible speed "
                "needs a speed sweep")
    return f"not determined ({overall.status})"


def _speed_rows(analysis: Analysis, overall: OverallResult, actuator: str | None,
                prefix: str = "") -> list[Row]:
    """Motor, load and contact speed of one maximum, its point estimate and the regions
    without a permissible speed (``prefix`` names the actuator)."""
    rows: list[Row] = []
    name = "Contact speed" if speed_axis.is_contact() else "Motor speed"
    if overall.motor_speed_rpm is None:
        rows.append((f"{prefix}{name}", not_determined_words(analysis, overall, actuator)))
    elif speed_axis.is_contact():  # no actuator: no load speed, nothing converted
        rows.append((f"{prefix}{name}", speed_number(overall.motor_speed_rpm)
                     + (EXTRAPOLATED_MARK if overall.extrapolated else "")
                     + (PROVISIONAL_WORDS if overall.provisional else "")
                     + f" ({limiting_rule(analysis, overall, actuator)})"))
    else:
        rows += [
            (f"{prefix}Motor speed", speed_number(overall.motor_speed_rpm)
             + (EXTRAPOLATED_MARK if overall.extrapolated else "")
             + (PROVISIONAL_WORDS if overall.provisional else "")
             + f" ({limiting_rule(analysis, overall, actuator)})"),
            (f"{prefix}Load (joint) speed", speed_number(overall.load_speed_rpm, 2)),
            (f"{prefix}Contact-point speed", number(overall.contact_speed, 3, "m/s")),
        ]
    return rows


def _point_rows(analysis: Analysis, overall: OverallResult, actuator: str | None,
                prefix: str = "") -> list[Row]:
    rows: list[Row] = []
    if overall.point_motor_speed_rpm is not None:
        where = (f" ({region_name(overall.point_limiting_region)})"
                 if overall.point_limiting_region else "")
        mark = (UNSUPPORTED_MARK if overall.point_unsupported else
                EXTRAPOLATED_MARK if overall.point_extrapolated else "")
        rows.append((f"{prefix}Point estimate (fit reaches the limit; not a permissible speed)",
                     speed_number(overall.point_motor_speed_rpm) + mark + where))
    for key in overall.regions_without_bound:
        region = next((r for r in analysis.regions if r.key == key
                       and (actuator is None or r.actuator == actuator)), None)
        if region is not None:
            bound, note = region.permissible_speed, note_words(region.permissible_speed)
            rows.append((f"{region.name}: no permissible speed",
                         f"{bound.status}" + (f": {note}" if note else "")))
    return rows


def max_speed_rows(analysis: Analysis, level: str) -> tuple[Row, ...]:
    overall = analysis.overall
    if analysis.actuators:  # one maximum per (named) actuator, never pooled
        rows: list[Row] = []
        for a in analysis.actuators:
            rows += _speed_rows(analysis, a.overall, a.name, f"Actuator {a.name}: ")
        rows.append(("Basis", basis_words(analysis)))
        for a in analysis.actuators:
            rows += _point_rows(analysis, a.overall, a.name, f"Actuator {a.name}: ")
        return tuple(rows)
    rows = _speed_rows(analysis, overall, None)
    rows.append(("Basis", basis_words(analysis)))
    rows += _point_rows(analysis, overall, None)
    return tuple(rows)


def max_speed_notes(analysis: Analysis, *, point: bool = True) -> tuple[str, ...]:
    """The sentences under the maximum permissible speed when it (or, with ``point``, the
    point estimate printed beside it) is extrapolated and so marked *.

    The same words on the title page and the terminal summary (which prints no point estimate:
    ``point=False``), from ``OverallResult.reasons`` and ``point_reasons`` (of each actuator's
    maximum when the campaign has several).
    """
    if analysis.actuators:
        return tuple(f"Actuator {a.name}: {note}" for a in analysis.actuators
                     for note in _notes(a.overall, point))
    return _notes(analysis.overall, point)


def _notes(overall: OverallResult, point: bool) -> tuple[str, ...]:
    fallback = "extrapolated beyond the tested speeds: confirm by a test at this speed"
    notes = []
    if overall.extrapolated and overall.motor_speed_rpm is not None:
        notes.append(f"{EXTRAPOLATED_MARK} The maximum permissible speed is "
                     f"{reasons_words(overall.reasons) or fallback}.")
    if overall.provisional and overall.motor_speed_rpm is not None:
        notes.append(provisional_words(overall))
    if point and overall.point_unsupported and overall.point_motor_speed_rpm is not None:
        notes.append(f"{UNSUPPORTED_MARK} The point estimate: "
                     f"{reasons_words(overall.point_reasons)}.")
    elif point and overall.point_extrapolated and overall.point_motor_speed_rpm is not None:
        notes.append(f"{EXTRAPOLATED_MARK} The point estimate is "
                     f"{reasons_words(overall.point_reasons) or fallback}.")
    return tuple(notes)
