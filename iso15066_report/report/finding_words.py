"""The sentences of what a trial's measurement shows: one function per plausibility flag kind
(:class:`~iso15066_report.assessment.record.PlausibilityFlag`), per force filter finding
(:class:`~iso15066_report.assessment.record.FilterFinding`) and the free-motion model fit
(:class:`~iso15066_report.assessment.record.FreeMotionResidual`). The analysis gives each
finding's kind and figures; only this module puts them in words (each names the figure, the
tolerance and what to check), so a change of wording changes no verdict. A reader's message
(``record_conflict``, ``actuator_mismatch``) is printed as the reader wrote it.

>>> from iso15066_report.assessment.record import PlausibilityFlag
>>> flag_words(PlausibilityFlag("weak_alignment", 0.62, 0.8))
"weak alignment: the force and the model contact torque correlate at only 0.620 (below 0.8): is the force file this trial's?"
"""

from __future__ import annotations

import math
from typing import Callable

from ..assessment.impacts.force_filter import (CUTOFF_TOO_LOW, HALF_WIDTH_CYCLES,
                                               HIDES_EXCEEDANCE, LOWERS_PEAK, MAX_PEAK_REDUCTION)
from ..assessment.impacts.plausibility import (MAX_SPEED_DEVIATION, MAX_TARE_FORCE,
                                               MAX_TARE_FRACTION, MIN_MAP_FORCE_FRACTION,
                                               SPEED_WINDOW, TARE_WINDOW)
from ..assessment.record import FilterFinding, FreeMotionResidual, PlausibilityFlag

#: The probable cause of a flagged free-motion residual (the model fit, the model_mismatch
#: blocker, the observer comparison's note).
MODEL_MISMATCH = ("the actuator or friction parameters (gear ratio, reflected inertia, friction, "
                  "gravity torque, torque constant) probably do not match the hardware")

#: Force units a wrong factor may come from, and the factor each gives (measured / model).
_UNIT_FACTORS = {"lbf read as N": 1 / 4.448222, "daN read as N": 0.1, "kN read as N": 0.001,
                 "N read as lbf": 4.448222, "N read as daN": 10.0}


def _num(value: float | None) -> float:
    """A figure a kind always carries (0 where a hand-built flag left it out)."""
    return 0.0 if value is None else float(value)


def reader_message(f: PlausibilityFlag) -> str:
    """``record_conflict``, ``actuator_mismatch``: the reader's message, as it wrote it."""
    return f.detail


def saturated(f: PlausibilityFlag) -> str:
    """``saturated``: the flat top's length, level and start."""
    return (f"saturated force: {int(_num(f.value))} consecutive samples at the maximum "
            f"{_num(f.force):.6g} N from t = {_num(f.time):.4f} s (device clock), a flat top; the "
            f"true peak may be higher (at most {int(_num(f.limit)) - 1} equal samples at the "
            "maximum are accepted)")


def weak_alignment(f: PlausibilityFlag) -> str:
    """``weak_alignment``: the correlation and the tolerance."""
    return (f"weak alignment: the force and the model contact torque correlate at only "
            f"{_num(f.value):.3f} (below {_num(f.limit):g}): is the force file this trial's?")


def force_record_short(f: PlausibilityFlag) -> str:
    """``force_record_short``: which end of the force record falls short, and by how much."""
    where = (f"starts {_num(f.value):.3f} s after" if f.at_start
             else f"ends {_num(f.value):.3f} s before")
    return (f"the force record {where} the control record (accepted {_num(f.limit):g} s): "
            "a later contact may be missing, so the quasi-static checks are not assessed")


def device_too_slow(f: PlausibilityFlag) -> str:
    """``device_too_slow``: the samples on the rise, and the device rate it would need."""
    rise = _num(f.duration)
    needed = _num(f.limit) / rise if rise > 0 else math.inf
    need = "a faster device" if not math.isfinite(needed) else f"at least {needed:.4g} Hz"
    return (f"force device too slow for the impact at {_num(f.time):.3f} s: "
            f"{int(_num(f.value))} sample(s) from onset to peak ({rise * 1e3:.3g} ms at "
            f"{_num(f.rate):.4g} Hz); {int(_num(f.limit))} are needed to resolve the peak within "
            f"1.2 %, so {need}")


def tare_offset(f: PlausibilityFlag) -> str:
    """``tare_offset``: the force before contact (or at the record's start) and the bound."""
    before = TARE_WINDOW[0]
    if f.at_start:
        return (f"the force record starts above the impact threshold {_num(f.limit):.4g} N "
                f"(median {_num(f.value):.4g} N over its first {before * 1e3:.0f} ms): a tare "
                "offset or a record started in contact; zero the device and record from before "
                "the contact")
    return (f"tare offset: the force before contact (median over {before * 1e3:.0f} ms before "
            f"onset) is {_num(f.value):.4g} N, more than {_num(f.limit):.3g} N from zero "
            f"({MAX_TARE_FRACTION:.0%} of the peak {_num(f.force):.4g} N, at least "
            f"{MAX_TARE_FORCE:g} N): zero the device before the test")


def unit_hint(k: float) -> str:
    """The force unit a factor ``k`` looks like, within 25 % (empty when none is near).

    >>> unit_hint(4.45)
    ' (as if N read as lbf: x 4.448)'
    >>> unit_hint(2.0)
    ''
    """
    if not k > 0:
        return ""
    guess = min(_UNIT_FACTORS, key=lambda name: abs(math.log(k / _UNIT_FACTORS[name])))
    return (f" (as if {guess}: x {_UNIT_FACTORS[guess]:.4g})"
            if abs(math.log(k / _UNIT_FACTORS[guess])) < math.log(1.25) else "")


def force_model_mismatch(f: PlausibilityFlag) -> str:
    """``force_model_mismatch``: the factor, the unit it looks like, the accepted range."""
    k, most = _num(f.value), _num(f.limit)
    return (f"measured force x lever arm is {k:.3g} times the contact torque the observers' "
            f"model gives from the encoder and the motor torque (Eq. 16) over the impact at "
            f"{_num(f.time):.3f} s{unit_hint(k)}; accepted 1/{most:g} to {most:g}: check "
            "[mapping.units] force, the lever arm and the pairing of the files")


def speed_not_measured(f: PlausibilityFlag) -> str:
    """``speed_not_measured``: too few control samples before the onset."""
    return (f"the speed at impact cannot be measured: fewer than 3 control samples in the "
            f"{SPEED_WINDOW[0] * 1e3:.0f} ms before the onset at {_num(f.time):.3f} s")


def speed_mismatch(f: PlausibilityFlag) -> str:
    """``speed_mismatch``: the encoder and the commanded speed, how far apart."""
    measured, commanded = _num(f.value), _num(f.limit)
    deviation = abs(measured - commanded) / commanded if commanded else math.inf
    return (f"the encoder speed before contact is {measured:.5g} rpm, the commanded speed "
            f"{commanded:.5g} rpm ({deviation:.0%} apart, accepted {MAX_SPEED_DEVIATION:.0%}): "
            "check speed_rpm of the trial")


def pressure_map_mismatch(f: PlausibilityFlag) -> str:
    """``pressure_map_mismatch``: the map's force against the trial's peak force."""
    map_force, peak = _num(f.value), _num(f.force)
    ratio = map_force / peak if peak else math.inf
    return (f"the pressure map's force (pressure x cell area summed) is {map_force:.4g} N, "
            f"{ratio:.2g} times the trial's peak force {peak:.4g} N (accepted at least "
            f"{MIN_MAP_FORCE_FRACTION:g}): is the map this trial's, in N/cm^2, and did it "
            "register? The pressure checks are not assessed")


def recording_salvaged(f: PlausibilityFlag) -> str:
    """``recording_salvaged``: a truncated file, only its intact part read."""
    return ("the file is truncated and only its intact part was read: what followed the cut "
            "(a re-impact, the force after 0.5 s) is not known, so the trial supports no "
            "verdict; record it again")


def recording_short(f: PlausibilityFlag) -> str:
    """``recording_short``: how long the recording goes on after the first onset."""
    return (f"the recording ends {_num(f.value):.3f} s after the first contact's onset at "
            f"{_num(f.time):.3f} s, less than the {_num(f.limit):g} s in which a re-impact "
            "comes: a later contact may be missing; record until the link rests")


#: The words of each plausibility flag kind.
FLAG_WORDS: dict[str, Callable[[PlausibilityFlag], str]] = {
    "record_conflict": reader_message,
    "actuator_mismatch": reader_message,
    "saturated": saturated,
    "weak_alignment": weak_alignment,
    "force_record_short": force_record_short,
    "device_too_slow": device_too_slow,
    "tare_offset": tare_offset,
    "force_model_mismatch": force_model_mismatch,
    "speed_not_measured": speed_not_measured,
    "speed_mismatch": speed_mismatch,
    "pressure_map_mismatch": pressure_map_mismatch,
    "recording_salvaged": recording_salvaged,
    "recording_short": recording_short,
}


def flag_words(flag: PlausibilityFlag) -> str:
    """One sentence naming the flag's figure, the tolerance and what to check."""
    return FLAG_WORDS[flag.kind](flag)


def _impact(f: FilterFinding) -> str:
    return f"impact {f.impact} at {f.time:.3f} s (device clock)"


def hides_exceedance(f: FilterFinding) -> str:
    """``force_filter_hides_exceedance``: the recorded and the filtered peak, the limit."""
    return (f"{_impact(f)}: the recorded peak {f.raw_peak:.1f} N exceeds the "
            f"{_num(f.limit):g} N limit, the filtered peak {f.filtered_peak:.1f} N does not: the "
            "filter alone brings it under the limit, which the measured samples do not show")


def lowers_peak(f: FilterFinding) -> str:
    """``force_filter_lowers_peak``: the peak before and after, the reduction."""
    reduction = (f.raw_peak - f.filtered_peak) / f.raw_peak if f.raw_peak > 0 else 0.0
    return (f"{_impact(f)}: the force filter lowers the peak from {f.raw_peak:.1f} N to "
            f"{f.filtered_peak:.1f} N ({100 * reduction:.1f} %, more than "
            f"{100 * MAX_PEAK_REDUCTION:g} %): the filter removes part of the measured peak")


def cutoff_too_low(f: FilterFinding) -> str:
    """``force_filter_cutoff_too_low``: the cut-off the impact's width needs, against the
    chosen one or the device's Nyquist frequency."""
    needed = math.inf if f.needed_cutoff is None else f.needed_cutoff
    if f.nyquist is not None:
        return (f"{_impact(f)}: the impact's half-width {1000 * f.half_width:.1f} ms needs a "
                f"cut-off of at least {HALF_WIDTH_CYCLES:g} / half-width = {needed:.0f} Hz, not "
                f"below the device's Nyquist frequency {f.nyquist:.0f} Hz: no low-pass keeps "
                "this peak at this sampling rate")
    return (f"{_impact(f)}: the cut-off {f.cutoff:g} Hz is below {HALF_WIDTH_CYCLES:g} / "
            f"half-width = {needed:.0f} Hz the impact's half-width {1000 * f.half_width:.1f} ms "
            "needs (a half-sine keeps its peak within 0.7 % only above it)")


#: The words of each force filter finding kind.
FILTER_WORDS: dict[str, Callable[[FilterFinding], str]] = {
    HIDES_EXCEEDANCE: hides_exceedance,
    LOWERS_PEAK: lowers_peak,
    CUTOFF_TOO_LOW: cutoff_too_low,
}


def filter_finding_words(finding: FilterFinding) -> str:
    """One sentence naming the impact, the figures and the rule the chosen filter breaks."""
    return FILTER_WORDS[finding.kind](finding)


def free_motion_words(residual: FreeMotionResidual) -> str:
    """A flagged free-motion residual: the HOSM estimate's RMS, its share of the impact peak,
    the threshold and the probable cause."""
    return (f"in free motion the HOSM estimate keeps an RMS of {_num(residual.hosm_rms):.2f} N m, "
            f"{100 * _num(residual.hosm_relative):.1f} % of the mean impact peak (threshold "
            f"{100 * residual.threshold:g} %): {MODEL_MISMATCH}")

