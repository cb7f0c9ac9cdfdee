"""Is the guard band stated? Guarded acceptance (ILAC-G8:2019) judges value + U against the
limit, so a campaign that states no expanded uncertainty U of its force device has no guard
band and cannot PASS under it: a 278.8 N contact would pass a 280 N limit with the
device's U silently 0. U = 0 is accepted only when the lab states it with a reason.

Examples
--------
>>> from iso15066_report.assessment.record import DeviceInfo
>>> force_uncertainty_status(DeviceInfo())
'not stated'
>>> force_uncertainty_status(DeviceInfo(force_uncertainty_N=0.0, force_uncertainty_reason="x"))
'zero stated'
>>> force_uncertainty_status(DeviceInfo(force_uncertainty_percent=2.0))
'stated'
"""

from __future__ import annotations

from typing import Literal

from ..record import AnalysisSettings, Blocker, DeviceInfo
from .limit_checks import GUARDED

#: Blocker kind: guarded acceptance without a stated U (or U = 0 without a reason).
UNCERTAINTY_NOT_STATED = "measurement_uncertainty_not_stated"

Status = Literal["stated", "zero stated", "zero without reason", "not stated"]


def force_uncertainty_status(device: DeviceInfo) -> Status:
    """How the device's force U is stated: a positive U, 0 with the lab's reason, 0 without
    one, or not at all."""
    value = (device.force_uncertainty_N if device.force_uncertainty_N is not None
             else device.force_uncertainty_percent)
    if value is None:
        return "not stated"
    if value > 0:
        return "stated"
    return "zero stated" if device.force_uncertainty_reason.strip() else "zero without reason"


def uncertainty_blockers(settings: AnalysisSettings, device: DeviceInfo) -> tuple[Blocker, ...]:
    """One blocker when guarded acceptance has no stated guard band (INCOMPLETE, never PASS);
    none under simple acceptance (U is not used) or with a stated U."""
    if settings.decision_rule != GUARDED:
        return ()
    status = force_uncertainty_status(device)
    if status in ("not stated", "zero without reason"):
        return (Blocker(UNCERTAINTY_NOT_STATED, status=status),)
    return ()


def guard_band_words(settings: AnalysisSettings, device: DeviceInfo) -> str:
    """The title page's guard band: U as stated, "no guard band: U = 0 stated by the lab"
    with the reason, or why there is none."""
    status = force_uncertainty_status(device)
    if settings.decision_rule != GUARDED:
        return "none: simple acceptance does not use U as a guard band"
    if status == "not stated":
        return "measurement uncertainty not stated: no guard band, the campaign cannot pass"
    if status == "zero without reason":
        return "U = 0 stated without a reason: no guard band, the campaign cannot pass"
    if status == "zero stated":
        return f"no guard band: U = 0 stated by the lab ({device.force_uncertainty_reason.strip()})"
    if device.force_uncertainty_N is not None:
        return f"U = {device.force_uncertainty_N:.3g} N (k = 2) of force"
    return f"U = {device.force_uncertainty_percent:.3g} % of the force reading (k = 2)"
