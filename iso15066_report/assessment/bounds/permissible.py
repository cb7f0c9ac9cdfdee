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

from ...core.standard.speed_axis import speed_text
from ..record import (NOT_DETERMINED_BASIS, TOLERANCE_BOUND, ForceSpeedFit, SpeedBasis,
                      SpeedBound, SpeedReason, TrialResult)
from .tested_cap import cap_at_tested_speed, rejected_words
from ...defaults import DEFAULT_CONFIDENCE, DEFAULT_COVERAGE


def _general_line_fails(fits: Sequence[ForceSpeedFit]) -> bool:
    general = next((f for f in fits if f.model == "intercept"), None)
    return bool(general is not None and general.status == "fitted"
                and general.lack_of_fit is not None and general.lack_of_fit.passed is False)


def _basis(bound: SpeedBound) -> SpeedBasis:
    """A line's speed: the tolerance bound's when it is a number."""
    return TOLERANCE_BOUND if bound.speed_rpm is not None else NOT_DETERMINED_BASIS


def _rpm(bound: SpeedBound) -> str:
    return f"{speed_text(bound.speed_rpm)}" if bound.speed_rpm is not None else bound.status


def lower_of_responses(first: SpeedBound, peak: SpeedBound,
                       peak_fits: Sequence[ForceSpeedFit], trials: Sequence[TrialResult],
                       limit: float, coverage: float = DEFAULT_COVERAGE,
                       confidence: float = DEFAULT_CONFIDENCE) -> tuple[SpeedBound, str]:
    """The permissible speed of the two responses and which one limits it, in words.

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
        return first, "the first-impact line gives no permissible speed"
    if _general_line_fails(peak_fits):
        if first.speed_rpm == 0.0:
            return first, f"the first-impact bound exceeds the limit at {speed_text(0)}"
        cap = cap_at_tested_speed(first.speed_rpm, trials, limit, coverage, confidence,
                               inclusive=True, reason="highest_peak_lack_of_fit")
        cap = dataclasses.replace(cap, response="highest_peak")
        why = ("the highest-peak line (first impact and re-impacts) fails the lack-of-fit test, "
               "so no line bounds the re-impacts between tested speeds: the speed stands only "
               f"on tested speeds at or below the first-impact line's {_rpm(first)}")
        skipped = rejected_words(cap)
        if skipped:
            why = f"{why}; {skipped}"
        if cap.speed_rpm is None:
            cap = dataclasses.replace(cap, basis=NOT_DETERMINED_BASIS)
        reason = SpeedReason("highest_peak_lack_of_fit_cap", line_speed_rpm=first.speed_rpm,
                             cap=cap)
        return dataclasses.replace(cap, reasons=(reason,)), why
    if peak.speed_rpm is None:
        return first, (f"the first-impact line limits it ({_rpm(first)}); the highest-peak line "
                       f"gives no speed ({peak.status})")
    if peak.speed_rpm < first.speed_rpm:
        return peak, (f"the highest-peak line (first impact and re-impacts) limits it: "
                      f"{_rpm(peak)}, below the first-impact line's {_rpm(first)}, because "
                      "re-impacts reach higher forces than the first contact")
    if abs(peak.speed_rpm - first.speed_rpm) < 0.5:
        return first, (f"the first-impact and highest-peak lines give the same speed, "
                       f"{_rpm(first)} (no re-impact above its first impact)")
    return first, (f"the first-impact line limits it: {_rpm(first)}, below the "
                   f"highest-peak line's {_rpm(peak)}")
