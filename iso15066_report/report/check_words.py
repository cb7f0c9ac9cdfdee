"""The words of a limit check's reasons (:class:`~iso15066_report.assessment.record.CheckReason`),
of a trial without an impact and of a rest on the pad: the analysis gives the code and its
numbers, only this module puts them in sentences (a trial not assessed in the blocker, the
checks of metrics.json read back), so a change of wording changes no verdict.

>>> from iso15066_report.assessment.record import CheckReason
>>> reason_words(CheckReason("record_ends_in_contact", duration=0.194))
'the force record ends in contact 0.194 s after onset: the force after 0.5 s is not measured'
"""

from __future__ import annotations

from typing import Callable

from ..assessment.record import Check, CheckReason, ImpactResult, TrialResult
from ..assessment.record import RestSegment
from .finding_words import flag_words


def _correction(r: CheckReason, unit: str) -> str:
    measured, factor = r.measured or 0.0, r.factor or 1.0
    return (f"energy-model correction: {measured * factor:.1f} N = {measured:.1f} N measured "
            f"x sqrt(K / k_device) = x {factor:.4f}")


def _contact_ended(r: CheckReason, unit: str) -> str:
    # a pressure check says it as the pressure rule's row does
    return "no contact beyond 0.5 s" if unit == "Pa" else "contact ended within 0.5 s of onset"


def _record_ends(r: CheckReason, unit: str) -> str:
    return (f"the force record ends in contact {r.duration or 0.0:.3f} s after onset: the "
            "force after 0.5 s is not measured")


def _not_proven(r: CheckReason, unit: str) -> str:
    return (f"not proven: the value plus its expanded uncertainty U = {r.uncertainty or 0.0:.3g} "
            f"{r.unit} exceeds the limit (guarded acceptance)")


def _no_impact_detected(r: CheckReason, unit: str) -> str:
    return (f"no impact detected: the force never stays above {r.threshold or 0.0:.3g} N for "
            f"{(r.min_duration or 0.0) * 1000:g} ms")


def _implausible(r: CheckReason, unit: str) -> str:
    return "implausible measurement: " + "; ".join(flag_words(f) for f in r.flags)


#: The words of each :data:`~iso15066_report.assessment.record.CheckReasonCode`, from the
#: reason and the unit of the check it is on.
WORDS: dict[str, Callable[[CheckReason, str], str]] = {
    "energy_model_correction": _correction,
    "head_quasi_static_limit": lambda r, unit: (
        "judged at the quasi-static limit: ISO/TS 15066 does not permit transient contact "
        "with this region ([analysis] head_transient_limit)"),
    "contact_ended": _contact_ended,
    "record_ends_in_contact": _record_ends,
    "not_proven": _not_proven,
    "pressure_map": lambda r, unit: f"pressure map {r.file} (peak over 1 cm^2)",
    "measured_peak_pressure": lambda r, unit: "[trials] peak_pressure",
    "force_over_contact_area": lambda r, unit: "force / contact area",
    "no_pressure_input": lambda r, unit: (
        "no pressure input (a pressure map beside the trial, [trials] peak_pressure or "
        "contact_area): pressure not assessed"),
    "no_impact": lambda r, unit: "no impact",
    "no_impact_detected": _no_impact_detected,
    "implausible_measurement": _implausible,
}


def reason_words(reason: CheckReason, unit: str = "N") -> str:
    """The sentence of one reason, on a check in ``unit`` (``"N"`` or ``"Pa"``)."""
    return WORDS[reason.code](reason, unit)


def check_words(check: Check) -> str:
    """Why ``check`` is what it is: its reasons' sentences joined by "; " (empty without)."""
    return "; ".join(reason_words(r, check.unit) for r in check.reasons)


def trial_words(trial: TrialResult) -> str:
    """Why a trial without an impact is NOT ASSESSED (empty when it has no such reason)."""
    return reason_words(trial.reason) if trial.reason is not None else ""


def rest_words(window: float | None) -> str:
    """Why an impact is a rest on the pad, from its ``rest_window`` [s]."""
    return ("the measured torque does not fall below half its peak within "
            f"{window or 0.0:.2f} s of onset: a quasi-static rest on the pad, not a transient "
            "impact")


def impact_kind_words(impact: ImpactResult) -> str:
    """Why an impact is a rest segment (empty for a transient impact)."""
    return rest_words(impact.rest_window) if impact.kind == "rest" else ""


def rest_segment_words(segment: RestSegment) -> str:
    """Why a segment kept out of the observer averages is a rest on the pad."""
    return rest_words(segment.window)
