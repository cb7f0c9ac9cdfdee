"""The report's observer comparison of one region (or the campaign): rows, notes, caption.

Formats what :class:`~iso15066_report.record.ObserverComparison` holds: both filtering modes
side by side (as configured, and identical filtering, the paper's condition), the basis of the
peaks (smoothed), the rest segments kept out, Levant's condition and the free-motion model fit.
Never recomputes a metric.
"""

from __future__ import annotations

from ..record import Gamma, ObserverAggregate, ObserverComparison
from .view import MISSING, NBSP, ObserverRow, number, percent

OBSERVER_NAMES = {"simple": "Simple DOB (Eq. 18)", "hosm": "HOSM DOB (Eq. 19-20)"}
#: How many Levant violations a note names before "...".
NAMED_VIOLATIONS = 3


def _abs_nu(agg: ObserverAggregate) -> str:
    if agg.mean_abs_nu is None:
        return MISSING
    if agg.std_abs_nu is None:
        return percent(agg.mean_abs_nu)
    return f"{percent(agg.mean_abs_nu)} \u00b1 {percent(agg.std_abs_nu)}"


def _gamma_text(gamma: Gamma) -> str:
    """gamma on 1 - |nu| (the headline), the paper's signed form beside it."""
    if gamma.value is None:
        return f"not computable (n = {gamma.n_impacts})"
    signed = f"{100 * gamma.value:+.1f}{NBSP}%"
    if gamma.absolute_value is None:
        return f"{signed} signed (n = {gamma.n_impacts})"
    return (f"{100 * gamma.absolute_value:+.1f}{NBSP}% on 1\u2212|\u03bd|; {signed} signed "
            f"(n = {gamma.n_impacts})")


def _row(agg: ObserverAggregate, filtering: str, gamma: str) -> ObserverRow:
    return ObserverRow(
        observer=OBSERVER_NAMES.get(agg.observer, agg.observer),
        abs_nu=_abs_nu(agg),
        half_width=(number(1000 * agg.mean_half_width, 0, "ms")
                    if agg.mean_half_width is not None else MISSING),
        lag=(number(1000 * agg.mean_peak_lag, 1, "ms")
             if agg.mean_peak_lag is not None else MISSING),
        integral_error=percent(agg.mean_integral_error),
        gamma=gamma,
        impacts=str(agg.n_impacts),
        filtering=filtering,
    )


def observer_rows(comparison: ObserverComparison,
                  lowpass_cutoff: float | None = None) -> tuple[ObserverRow, ...]:
    """Simple DOB (the same in both modes), the HOSM as configured, the HOSM identically
    filtered; gamma of each HOSM row in its own mode against the simple DOB."""
    cutoff = f"{lowpass_cutoff:g}{NBSP}Hz" if lowpass_cutoff is not None else "f_c"
    configured = {a.observer: a for a in comparison.aggregates}
    rows = []
    if "simple" in configured:
        rows.append(_row(configured["simple"], f"low-pass {cutoff} (both modes)", "reference"))
    if "hosm" in configured:
        rows.append(_row(configured["hosm"], "unfiltered (as configured)",
                         _gamma_text(comparison.gamma)))
    identical = comparison.identical_filtering
    if identical is not None:
        for agg in identical.aggregates:
            if agg.observer == "hosm":
                rows.append(_row(agg, f"low-pass {cutoff} (identical filtering, the paper's "
                                      "condition)", _gamma_text(identical.gamma)))
    return tuple(rows)


def observer_notes(comparison: ObserverComparison) -> tuple[str, ...]:
    """The sentences under the table: rest segments, Levant's condition, the model fit."""
    notes = []
    if comparison.rest_segments:
        listed = "; ".join(f"{r.trial_id} impact {r.impact_index + 1} "
                           f"({number(r.peak_force, 0, 'N')}, {number(r.duration, 2, 's')})"
                           for r in comparison.rest_segments)
        notes.append(f"Kept out of the averages as quasi-static rests on the pad (the measured "
                     f"torque does not fall to half its peak within 0.5{NBSP}s): {listed}.")
    levant = comparison.levant
    if levant is not None and levant.n_impacts:
        if levant.n_violated:
            named = "; ".join(levant.violated[:NAMED_VIOLATIONS])
            more = (f"; and {levant.n_violated - NAMED_VIOLATIONS} more"
                    if levant.n_violated > NAMED_VIOLATIONS else "")
            notes.append(
                f"FLAGGED: Levant's condition N \u2265 max|d\u03c4/dt|/\u0134 is violated on "
                f"{levant.n_violated} of {levant.n_impacts} impacts with N = "
                f"{levant.hosm_gain:g} (the fastest needs N \u2265 "
                f"{number(levant.max_required_gain, 0)}): {named}{more}. On these impacts "
                "the HOSM differentiator is not exact; its figures are indicative.")
        else:
            notes.append(
                f"Levant's condition N \u2265 max|d\u03c4/dt|/\u0134 holds on all "
                f"{levant.n_impacts} impacts with N = {levant.hosm_gain:g} (the fastest needs "
                f"N \u2265 {number(levant.max_required_gain, 0)}).")
    free = comparison.free_motion
    if free is not None and free.n_trials:
        span = (f"{percent(free.min_relative)} to {percent(free.max_relative)}"
                if free.min_relative is not None else MISSING)
        text = (f"Free-motion model fit: the HOSM estimate's residual RMS in the approach before the first impact is "
                f"{span} of the impact peaks over {free.n_trials} trials (flagged above "
                f"{percent(free.threshold, 0)}).")
        if free.flagged:
            text = (f"FLAGGED: {text} Flagged trials: {', '.join(free.flagged)}: "
                    f"{free.note.split(': ', 1)[-1]}.")
        else:
            text += " No trial flagged."
        notes.append(text)
    return tuple(notes)


def observer_caption(comparison: ObserverComparison) -> str:
    """What the table and the figure show, in words."""
    parts = []
    trace = comparison.trace
    if trace is not None:
        shown = ("every sample shown" if trace.decimation <= 1
                 else f"1 in {trace.decimation} samples shown")
        parts.append(f"Representative impact: trial {trace.trial_id} ({trace.source_file}), "
                     f"impact {trace.impact_index + 1}, {shown}; the estimates are drawn raw "
                     "(as configured).")
    parts.append("Both filtering modes are shown: as configured, and identical filtering (the "
                 "paper's condition, Section 5.3). Transient impacts only.")
    if comparison.smoothing:
        parts.append(comparison.smoothing[0].upper() + comparison.smoothing[1:] + ".")
    parts.append("Definitions on the summary page.")
    return " ".join(parts)
