"""The cells of a region page's tables: a trial's pressure, re-impact, force after 0.5 s and
raw and filtered peaks; a fit's row with its lack-of-fit test. Formatting only: each cell prints
what the record holds.
"""

from __future__ import annotations

from ..core.standard import speed_axis
from ..assessment.record import ForceSpeedFit, TrialResult
from .speed_words import speed
from .region_reasons import diagnostic_words, lack_of_fit_words
from .view import MISSING, NBSP, FitRow, number

#: Marks a re-impact above its trial's first impact in the trial table (explained below it).
ABOVE_FIRST_MARK = "\u2191"
MODEL_NAMES = {"intercept": "OLS with intercept", "origin": "OLS through origin (Eq. 27)"}


def filter_cells(trial: TrialResult) -> dict[str, str]:
    """With a force filter: the :class:`TrialRow` cells of the raw and filtered peaks table
    (empty without one)."""
    raw = trial.raw_peak_force
    if raw is None:
        return {}
    first = trial.impacts[0].raw_peak_force if trial.impacts else None
    kinds = sorted({f.kind.removeprefix("force_filter_").replace("_", " ")
                    for f in trial.force_filter_findings})
    return {
        "raw_first_impact": number(first, 1, "N"),
        "raw_peak": number(raw, 1, "N"),
        "filter_change": (f"{100 * (trial.peak_force - raw) / raw:+.1f}{NBSP}%" if raw > 0
                          else MISSING),
        "filter_rules": ("NOT MET: " + ", ".join(kinds)) if kinds else "met",
    }


def pressure_cell(trial: TrialResult) -> str:
    """The trial table's pressure: the transient pressure check's value and its verdict, or
    "not assessed"."""
    check = next((c for c in trial.pressures if c.name == "transient pressure"), None)
    if check is None or check.verdict == "NOT ASSESSED" or check.value is None:
        return "not assessed"
    text = number(check.value / 1e4, 1, "N/cm²")
    if check.decision == "not proven":
        return f"{text} (not proven)"
    return f"{text} ({check.verdict})"


def reimpact_cell(trial: TrialResult) -> str:
    """The trial table's re-impact: the highest later peak, flagged when above the first."""
    if trial.reimpact_force is None:
        return MISSING
    cell = number(trial.reimpact_force, 1, "N")
    return f"{cell}{NBSP}{ABOVE_FIRST_MARK}" if trial.reimpact_above_first else cell


def lack_of_fit_cell(fit: ForceSpeedFit) -> str:
    """F, p and the result of the lack-of-fit test, or why it was not made."""
    lof = fit.lack_of_fit
    if lof is None:
        return MISSING
    if lof.passed is None:
        return lack_of_fit_words(lof) or "not tested"
    f = "F = \u221e" if lof.statistic is None else f"F{NBSP}={NBSP}{lof.statistic:.2f}"
    return (f"{f} ({lof.df_lack_of_fit}, {lof.df_pure_error}), p{NBSP}={NBSP}"
            f"{lof.p_value:.3g}: {'ok' if lof.passed else 'FLAGGED (line does not fit)'}")


def quasi_static_cell(trial: TrialResult) -> str:
    """The trial table's "force after 0.5 s": the value, "not measured" when a force record
    ends in contact within 0.5 s of an onset (after the value of earlier contacts, if any),
    "none (< 0.5 s)" when every contact ended sooner, an em dash without any impact."""
    if trial.quasi_static.verdict == "NOT ASSESSED":
        if not trial.peak_measured:
            return MISSING
        if trial.quasi_static_force is None:
            return "not measured"
        return f"{number(trial.quasi_static_force, 1, 'N')}, then not measured"
    if trial.quasi_static_force is not None:
        return number(trial.quasi_static_force, 1, "N")
    return "none (< 0.5 s)"


def fit_row(fit: ForceSpeedFit, chosen: bool) -> FitRow:
    if fit.status != "fitted":
        return FitRow(MODEL_NAMES[fit.model], chosen, MISSING, MISSING, MISSING, MISSING,
                      f"{fit.n} ({fit.distinct_speeds} speeds)", speed(fit.allowed_speed),
                      speed(fit.conservative_speed), fit.status, MISSING,
                      speed(fit.tolerance_speed))
    diagnostics = []
    for d in fit.diagnostics:
        if d.passed is None:
            note = diagnostic_words(d)
            diagnostics.append(f"{d.name}: not run{(' (' + note + ')') if note else ''}")
        else:
            p = f"p{NBSP}={NBSP}{d.p_value:.3f}" if d.p_value is not None else ""
            diagnostics.append(f"{d.name} {p}: {'ok' if d.passed else 'FLAGGED'}")
    intercept = ("0 (fixed)" if fit.model == "origin" else number(fit.intercept, 1, "N"))
    return FitRow(
        model=MODEL_NAMES[fit.model],
        chosen=chosen,
        slope=number(fit.slope, 5, f"N/({speed_axis.unit()})" if speed_axis.is_contact()
                     else "N/rpm"),
        intercept=intercept,
        r_squared=number(fit.r_squared, 3),
        residual_se=number(fit.residual_std_error, 2, "N"),
        n=f"{fit.n} ({fit.distinct_speeds} speeds)",
        allowed_speed=speed(fit.allowed_speed),
        conservative_speed=speed(fit.conservative_speed),
        diagnostics="; ".join(diagnostics) or MISSING,
        lack_of_fit=lack_of_fit_cell(fit),
        tolerance_speed=speed(fit.tolerance_speed),
    )
