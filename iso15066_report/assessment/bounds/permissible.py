"""A region's permissible speed from its two responses.

Each trial gives two peaks: its first impact (the contact at the commanded speed) and its
highest peak over every impact (re-impacts included: a controller that drives into the body
again can hit harder than the first contact, 1.35-1.56x on the sample's skull). Both are fitted
against speed (both models, lack of fit, :func:`~.speed_basis.choose_model`); the permissible
speed is the lower of the two speeds, so re-impacts are bounded between tested speeds too, not
only at the speeds that were tested. Where the highest-peak line fails lack of fit, no line
bounds the re-impacts: the speed stands only on tested speeds, capped at the highest tested
speed at or below the first-impact speed where every trial passes and the one-sample tolerance
bound of the highest peaks meets the limit (:func:`~.tested_cap.cap_at_tested_speed`).
"""

from __future__ import annotations

import dataclasses
from typing import Sequence

from ..record import (NOT_DETERMINED_BASIS, TOLERANCE_BOUND, ForceSpeedFit, ResponseReason,
                      SpeedBasis, SpeedBound, SpeedReason, TrialResult)
from .tested_cap import cap_at_tested_speed
from ...defaults import DEFAULT_CONFIDENCE, DEFAULT_COVERAGE


def _general_line_fails(fits: Sequence[ForceSpeedFit]) -> bool:
    general = next((f for f in fits if f.model == "intercept"), None)
    return bool(general is not None and general.status == "fitted"
                and general.lack_of_fit is not None and general.lack_of_fit.passed is False)


def _basis(bound: SpeedBound) -> SpeedBasis:
    """A line's speed: the tolerance bound's when it is a number."""
    return TOLERANCE_BOUND if bound.speed_rpm is not None else NOT_DETERMINED_BASIS


def lower_of_responses(first: SpeedBound, peak: SpeedBound,
                       peak_fits: Sequence[ForceSpeedFit], trials: Sequence[TrialResult],
                       limit: float, coverage: float = DEFAULT_COVERAGE,
                       confidence: float = DEFAULT_CONFIDENCE
                       ) -> tuple[SpeedBound, ResponseReason]:
    """The permissible speed of the two responses and which one limits it, and why.

    Parameters
    ----------
    first, peak : SpeedBound
        [rpm] the chosen first-impact and highest-peak speeds (:func:`~.speed_basis.
        choose_model` of each response's fits).
    peak_fits : sequence of ForceSpeedFit
        The highest-peak fits (their lack of fit decides whether a line bounds re-impacts).
    trials : sequence of TrialResult
        The region's assessed trials (the tested speeds a cap may stand on).
    limit : float
        [N] the force the speeds are derived against.
    """
    first = dataclasses.replace(first, response="first_impact", basis=_basis(first))
    peak = dataclasses.replace(peak, response="highest_peak", basis=_basis(peak))
    if first.speed_rpm is None:
        return first, ResponseReason("first_impact_no_speed")
    if _general_line_fails(peak_fits):
        if first.speed_rpm == 0.0:
            return first, ResponseReason("first_impact_exceeded_at_zero",
                                         first_speed_rpm=first.speed_rpm)
        cap = cap_at_tested_speed(first.speed_rpm, trials, limit, coverage, confidence,
                               inclusive=True, reason="highest_peak_lack_of_fit")
        cap = dataclasses.replace(cap, response="highest_peak")
        if cap.speed_rpm is None:
            cap = dataclasses.replace(cap, basis=NOT_DETERMINED_BASIS)
        reason = SpeedReason("highest_peak_lack_of_fit_cap", line_speed_rpm=first.speed_rpm,
                             cap=cap)
        return dataclasses.replace(cap, reasons=(reason,)), ResponseReason(
            "highest_peak_lack_of_fit", first_speed_rpm=first.speed_rpm, cap=cap)
    speeds = dict(first_speed_rpm=first.speed_rpm, peak_speed_rpm=peak.speed_rpm)
    if peak.speed_rpm is None:
        return first, ResponseReason("highest_peak_no_speed", peak_status=peak.status, **speeds)
    if peak.speed_rpm < first.speed_rpm:
        return peak, ResponseReason("highest_peak_limits", **speeds)
    if abs(peak.speed_rpm - first.speed_rpm) < 0.5:
        return first, ResponseReason("same_speed", **speeds)
    return first, ResponseReason("first_impact_limits", **speeds)
