"""The report's observer comparison of one region (or the campaign): rows, notes, caption.

Formats what :class:`~iso15066_report.assessment.record.ObserverComparison` holds: both filtering modes
side by side (as configured, and identical filtering, the paper's condition), the basis of the
peaks (smoothed), the rest segments kept out, Levant's condition and the free-motion model fit.
Never recomputes a metric.
"""

from __future__ import annotations

from .finding_words import MODEL_MISMATCH
from ..core.observers.estimators import ObserverParams
from ..assessment.record import Gamma, ObserverAggregate, ObserverComparison, ObserverSetting
from .observer_words import levant_violation_words, smoothing_words
from .view import MISSING, NBSP, ObserverRow, Row, number, percent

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
    """Simple DOB (the same in both comparisons), the HOSM as configured, the HOSM with
    identical filtering (the same low-passed inputs as the simple DOB); gamma of each HOSM
    row in its own comparison against the simple DOB."""
    cutoff = f"{lowpass_cutoff:g}{NBSP}Hz" if lowpass_cutoff is not None else "f_c"
    configured = {a.observer: a for a in comparison.aggregates}
    rows = []
    if "simple" in configured:
        rows.append(_row(configured["simple"], f"current and encoder speed low-passed at "
                                               f"{cutoff} (both comparisons)", "reference"))
    if "hosm" in configured:
        rows.append(_row(configured["hosm"], "unfiltered current and encoder angle (as "
                                             "configured)", _gamma_text(comparison.gamma)))
    identical = comparison.identical_filtering
    if identical is not None:
        for agg in identical.aggregates:
            if agg.observer == "hosm":
                rows.append(_row(agg, f"current and encoder angle low-passed at {cutoff}, "
                                      "the simple DOB's inputs (identical filtering, the "
                                      "paper's condition)", _gamma_text(identical.gamma)))
    return tuple(rows)


#: Where an observer setting comes from, in the report's words.
SOURCE_WORDS = {
    "table_2": "the paper's Table 2",
    "campaign": "the campaign file",
    "tune": "the campaign file, as recommended by the tuning run",
    "command_line": "the command line of this run",
    "package_default": "this software's default (the paper gives no value)",
}
#: The report's name of each observer setting.
SETTING_NAMES = {
    "lowpass_cutoff": "Low-pass cut-off on current and speed (both observers)",
    "luenberger_l1": "Luenberger gain l1 [1/s]",
    "luenberger_l2": "Luenberger gain l2 [1/s\u00b2]",
    "hosm_gain": "HOSM gain N",
    "hosm_alpha1": "HOSM alpha1",
    "hosm_alpha2": "HOSM alpha2",
    "hosm_alpha3": "HOSM alpha3",
}


def _setting_text(setting: ObserverSetting) -> str:
    value = (number(setting.value, 1, "Hz") if setting.key == "lowpass_cutoff"
             else f"{setting.value:g}")
    words = SOURCE_WORDS.get(setting.source, setting.source)
    if setting.equals_table_2 is False:
        words += f"; Table 2 gives {getattr(ObserverParams(), setting.key):g}"
    elif setting.equals_table_2 and setting.source != "table_2":
        words += ", equal to Table 2"
    elif setting.equals_table_2 is None and setting.source != "package_default":
        words += " (the paper gives no value)"
    return f"{value} \u2014 from {words}"


def observer_setting_rows(observer: ObserverParams,
                          sources: tuple[ObserverSetting, ...]) -> tuple[Row, ...]:
    """The observer gains and the cut-off used, each with where it comes from (without
    ``sources``, from an analysis made in Python: the values only)."""
    if not sources:
        return tuple((SETTING_NAMES[key], f"{getattr(observer, key):g}") for key in SETTING_NAMES)
    return tuple((SETTING_NAMES.get(s.key, s.key), _setting_text(s)) for s in sources)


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
            named = "; ".join(levant_violation_words(v)
                              for v in levant.violated[:NAMED_VIOLATIONS])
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
                    f"{MODEL_MISMATCH}.")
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
                     f"impact {trace.impact_index + 1}, {shown}; the figure shows the "
                     "comparison as configured, the estimates drawn raw.")
    parts.append("The table shows both comparisons: as configured (the HOSM on the unfiltered "
                 "signals), and identical filtering (the paper's condition, Sections 5.3 and "
                 "5.4: both observers fed the same low-passed current and encoder signals; no "
                 "estimate is filtered afterwards). Transient impacts only.")
    smoothing = smoothing_words(comparison.smoothing)
    if smoothing:
        parts.append(smoothing[0].upper() + smoothing[1:] + ".")
    parts.append("Definitions on the summary page.")
    return " ".join(parts)
