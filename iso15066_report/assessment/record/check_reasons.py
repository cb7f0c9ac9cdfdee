"""Why a limit check (:class:`~iso15066_report.assessment.record.Check`) is what it is, and why a
trial without an impact is NOT ASSESSED: codes and numbers (:class:`CheckReason`) the report puts
in words (:mod:`iso15066_report.report.check_words`). No program logic reads the words: it reads
these codes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from .measurement import PlausibilityFlag
from .serialisation import Serialisable

#: Why a check is what it is (:class:`CheckReason`).
CheckReasonCode = Literal[
    "energy_model_correction", "head_quasi_static_limit", "contact_ended",
    "record_ends_in_contact", "not_proven", "pressure_map", "measured_peak_pressure",
    "force_over_contact_area", "no_pressure_input", "no_impact", "no_impact_detected",
    "implausible_measurement"]
#: What each :data:`CheckReasonCode` means and which fields of :class:`CheckReason` it uses
#: (published in metrics.schema.json and docs/metrics-json.md; the report's words of each are
#: in :mod:`iso15066_report.report.check_words`).
CHECK_REASON_CODES: dict[str, str] = {
    "energy_model_correction": "the energy-model correction changed the value: the `measured` "
                               "force [N] times `factor` = sqrt(K / k_device) [-] is judged",
    "head_quasi_static_limit": "a head region ([analysis] head_transient_limit = "
                               "\"quasi-static\"): its transient check uses the quasi-static "
                               "limit, since ISO/TS 15066 does not permit transient contact there",
    "contact_ended": "the contact lasted less than 0.5 s: no quasi-static force or pressure to "
                     "judge, the check passes without a value",
    "record_ends_in_contact": "the force record stops `duration` [s] after the impact's onset, "
                              "still in contact: the quasi-static force is not measured (NOT "
                              "ASSESSED)",
    "not_proven": "guarded acceptance: the value lies within its expanded uncertainty "
                  "`uncertainty` (in `unit`) of the limit (value + U above it, value - U not): "
                  "conformity is not shown, the verdict is FAIL",
    "pressure_map": "the pressure is the peak over about 1 cm^2 of the pressure map `file`",
    "measured_peak_pressure": "the pressure is the trial's [trials] peak_pressure",
    "force_over_contact_area": "the pressure is the force over the trial's contact area",
    "no_pressure_input": "the trial has no pressure input (a pressure map, [trials] "
                         "peak_pressure or contact_area): the pressure check is NOT ASSESSED",
    "no_impact": "no impact to check",
    "no_impact_detected": "no impact found: the force never stays above `threshold` [N] for "
                          "`min_duration` [s] (the trial is NOT ASSESSED)",
    "implausible_measurement": "the check would pass, but the trial's plausibility `flags` "
                               "(those that concern this check) make it NOT ASSESSED",
}


@dataclass(frozen=True)
class CheckReason(Serialisable):
    """One reason a check is what it is (a code and the numbers it needs).

    Attributes
    ----------
    code : str
        :data:`CheckReasonCode` (:data:`CHECK_REASON_CODES` gives each code's meaning and the
        fields it uses; the others keep their defaults).
    measured : float or None
        [N] ``"energy_model_correction"``: the force as measured.
    factor : float or None
        [-] ``"energy_model_correction"``: sqrt(K / k_device), the measured force's factor.
    duration : float or None
        [s] ``"record_ends_in_contact"``: from the impact's onset to the record's end.
    uncertainty : float or None
        ``"not_proven"``: the expanded uncertainty U (k = 2) in ``unit``.
    unit : str
        ``"not_proven"``: ``"N"`` or ``"Pa"``.
    file : str
        ``"pressure_map"``: the map's file, relative to the campaign folder.
    threshold : float or None
        [N] ``"no_impact_detected"``: the impact threshold the force never stays above.
    min_duration : float or None
        [s] ``"no_impact_detected"``: how long it must stay above it.
    flags : tuple of PlausibilityFlag
        ``"implausible_measurement"``: the flags that make the check NOT ASSESSED.
    """

    code: CheckReasonCode
    measured: float | None = None
    factor: float | None = None
    duration: float | None = None
    uncertainty: float | None = None
    unit: str = ""
    file: str = ""
    threshold: float | None = None
    min_duration: float | None = None
    flags: tuple[PlausibilityFlag, ...] = ()
