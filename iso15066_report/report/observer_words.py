"""The words of the observer comparison's method: which signals each observer takes
(:class:`~iso15066_report.assessment.record.ObserverFiltering`), how the peaks are taken
(:class:`~iso15066_report.assessment.record.PeakSmoothing`), the sign convention of gamma, the
observers' discretisation and each impact that violates Levant's condition. The analysis
records codes and numbers; only this module puts them in words (the engineering report's
observer captions and notes, its settings table).

>>> from iso15066_report.assessment.record import LevantViolation
>>> levant_violation_words(LevantViolation("abdomen_05700rpm_r1", 0, 511.3))
'abdomen_05700rpm_r1 impact 1: N >= 511'
"""

from __future__ import annotations

from typing import Callable

from ..assessment.record import LevantViolation, ObserverFiltering, PeakSmoothing


def _as_configured(f: ObserverFiltering) -> str:
    return (f"as configured: the simple DOB on current and encoder speed low-passed at "
            f"{f.lowpass_cutoff_hz:g} Hz (Eq. 18), the HOSM on the unfiltered current and "
            "encoder angle")


def _identical(f: ObserverFiltering) -> str:
    return (f"identical filtering (the paper's condition, Sections 5.3 and 5.4): the same "
            f"first-order low-pass at {f.lowpass_cutoff_hz:g} Hz on the current and the speed "
            "measurement fed to both observers (the simple DOB differentiates the low-passed "
            "encoder speed, Eq. 18; the HOSM takes the low-passed encoder angle, whose rate is "
            "that speed, and the low-passed current, Eq. 16, 19, 20); no estimate filtered")


#: The words of each filtering code (:data:`~iso15066_report.assessment.record.FilteringCode`).
FILTERING_WORDS: dict[str, Callable[[ObserverFiltering], str]] = {
    "as_configured": _as_configured,
    "identical_filtering": _identical,
}


def filtering_words(filtering: ObserverFiltering | None) -> str:
    """Which signals each observer takes in a comparison ("" when not recorded)."""
    return FILTERING_WORDS[filtering.code](filtering) if filtering is not None else ""


def _moving_average(s: PeakSmoothing) -> str:
    return ("peaks, peak times, half-widths and Eq. 25 are taken after a zero-phase moving "
            f"average over 1/{round(1 / s.half_width_fraction)} of each impact's measured "
            f"half-width (at least {s.min_samples} samples), applied alike to the measured "
            "torque and the estimates, so the HOSM's chattering does not raise its peak; raw "
            "peaks are in metrics.json")


#: The words of each smoothing code (:data:`~iso15066_report.assessment.record.SmoothingCode`).
SMOOTHING_WORDS: dict[str, Callable[[PeakSmoothing], str]] = {
    "zero_phase_moving_average": _moving_average,
}


def smoothing_words(smoothing: PeakSmoothing | None) -> str:
    """How the peaks were taken, lower-case, no full stop ("" when not recorded)."""
    return SMOOTHING_WORDS[smoothing.code](smoothing) if smoothing is not None else ""


#: The sign convention of gamma in words
#: (:data:`~iso15066_report.assessment.record.GammaConvention`).
GAMMA_CONVENTION_WORDS: dict[str, str] = {
    "ratio_minus_one": "gamma = (A_hat_HOSM / t_peak_HOSM) / (A_hat_simple / t_peak_simple) - 1, "
                       "positive when HOSM outperforms simple; Eq. 26 as printed (1 - ratio) is "
                       "its negative",
}

#: The observers' discretisation in words
#: (:data:`~iso15066_report.assessment.record.ObserverDiscretisation`).
DISCRETISATION_WORDS: dict[str, str] = {
    "log_sample_period": "at the log's sample period: the simple DOB with backward differences "
                         "of the encoder and a first-order low-pass discretised exactly "
                         "(zero-order hold), the HOSM with explicit (forward) Euler of the "
                         "Luenberger observer and the Levant differentiator (Eq. 19)",
}


def levant_violation_words(violation: LevantViolation) -> str:
    """One impact that violates Levant's condition and the gain it needs."""
    return (f"{violation.trial_id} impact {violation.impact_index + 1}: "
            f"N >= {violation.required_gain:.0f}")
