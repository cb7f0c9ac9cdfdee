"""The sentences of a body region's flags
(:class:`~iso15066_report.assessment.record.RegionFlag`): the findings a lab must see on a
region's page. One function per code; the analysis gives codes and numbers, only this module
puts them in words.

>>> from iso15066_report.assessment.record import RegionFlag
>>> region_flag_words(RegionFlag("energy_model_correction", region="Chest", factor=0.9129))
'Chest: energy-model correction applied to the limit checks, measured forces x sqrt(K / k_device) = x 0.9129 (the force-speed fit uses the measured forces)'
"""

from __future__ import annotations

from typing import Callable

from ..assessment.record import RegionFlag
from ..core.standard.limits import N_PER_M_PER_N_PER_MM
from ..core.standard.speed_axis import speed_text


def _few_repetitions(f: RegionFlag) -> str:
    points = ", ".join(f"{speed_text(speed)} ({n})" for speed, n in zip(f.speeds, f.counts))
    return (f"{f.region}: fewer than {f.minimum} repetitions at {points}: three per "
            "measuring point is what labs do")


def _spring_rate_differs(f: RegionFlag) -> str:
    assert f.rate is not None and f.spring_constant is not None
    assert f.difference is not None and f.tolerance is not None
    return (f"{f.region}: the device spring rate {f.rate / 1e3:.3g} N/mm differs from "
            f"K = {f.spring_constant / N_PER_M_PER_N_PER_MM:.3g} N/mm (Table A.3) by "
            f"{100 * f.difference:+.0f} %, more than {100 * f.tolerance:.0f} %: the "
            "measured force does not represent this body region")


def _energy_model_correction(f: RegionFlag) -> str:
    return (f"{f.region}: energy-model correction applied to the limit checks, measured "
            f"forces x sqrt(K / k_device) = x {f.factor:.4f} (the force-speed fit uses the "
            "measured forces)")


def _energy_model_correction_not_applied(f: RegionFlag) -> str:
    return (f"{f.region}: energy-model correction asked for, but [device] gives no spring "
            "rate for this region: not applied")


def _contact_speed_differs(f: RegionFlag) -> str:
    assert f.difference is not None and f.tolerance is not None
    return (f"{f.trial_id}: the encoder speed before contact, {f.measured_rpm:.0f} rpm, "
            f"differs from the commanded {f.commanded_rpm:.0f} rpm by "
            f"{100 * f.difference:+.1f} % (more than {100 * f.tolerance:g} %)")


#: The words of each code.
_WORDS: dict[str, Callable[[RegionFlag], str]] = {
    "few_repetitions": _few_repetitions,
    "spring_rate_differs": _spring_rate_differs,
    "energy_model_correction": _energy_model_correction,
    "energy_model_correction_not_applied": _energy_model_correction_not_applied,
    "contact_speed_differs": _contact_speed_differs,
}


def region_flag_words(flag: RegionFlag) -> str:
    """The sentence of one region flag, as the region's page prints it."""
    return _WORDS[flag.code](flag)
