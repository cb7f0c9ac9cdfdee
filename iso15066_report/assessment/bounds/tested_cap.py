"""A permissible speed that stands on a tested speed, not on a line.

When the data refute a fitted line's speed (a trial fails below it, a listed trial was not
analysed, the highest-peak line fails lack of fit), the speed is capped at a tested speed. "All
trials pass there" alone is weak: three passes out of three show, with 90 % confidence, only
that at least 46 % of contacts conform (0.1^(1/3)); about 45 would be needed for 95 %. So a cap
speed also needs the one-sided upper one-sample (p, 1 - alpha) tolerance bound of its trials'
highest peaks (first impact and re-impacts), at the fit's p and 1 - alpha, at or under the limit
the speed is derived against (L, or L - U under guarded acceptance):

    mean(F_max) + k s(F_max) <= L,    k = t'(1 - alpha; n - 1, z_p sqrt(n)) / sqrt(n)

(:func:`~.tolerance.one_sample_tolerance_factor`; n = 3 at 95 %/90 %: k = 5.311). A tested
speed that passes every trial but not the bound is skipped: the cap moves down to the next
tested speed that meets both, or the speed is "not determined".

Example: 119.5, 121 and 118 N at 400 rpm against a guarded limit of 125 N all pass, but their
bound is 119.5 + 5.311 * 1.5 = 127.5 N > 125 N, so 400 rpm is no cap; 300 rpm with 80, 81 and
82 N (bound 86.3 N) is.

>>> from types import SimpleNamespace
>>> rows = [SimpleNamespace(speed_rpm=s, verdict="PASS", peak_force=f) for s, f in
...         ((300.0, 80.0), (300.0, 81.0), (300.0, 82.0),
...          (400.0, 119.5), (400.0, 121.0), (400.0, 118.0))]
>>> cap = cap_at_tested_speed(500.0, rows, 125.0)
>>> cap.speed_rpm, round(cap.one_sample_bound, 1), cap.rejected_caps[0][0]
(300.0, 86.3, 400.0)
"""

from __future__ import annotations

from typing import Sequence

from ..record import (CAPPED_AT_TESTED_SPEED, NOT_DETERMINED_BASIS, PASS, SpeedBound,
                      TrialResult)
from ..record.verdicts import CapReason
from ...defaults import DEFAULT_CONFIDENCE, DEFAULT_COVERAGE
from .tolerance import one_sample_tolerance_bound


def by_tested_speed(trials: Sequence[TrialResult]) -> dict[float, list[TrialResult]]:
    """The trials grouped by their tested (commanded) speed [rpm]."""
    out: dict[float, list[TrialResult]] = {}
    for t in trials:
        out.setdefault(float(t.speed_rpm), []).append(t)
    return out


def axis_speed(trial: TrialResult) -> float:
    """[rpm] the trial's speed on the fit's axis: the lower of its commanded and measured
    contact speed (:attr:`~iso15066_report.assessment.record.TrialResult.fit_speed_rpm`; rows without one,
    such as hand-made ones, use the commanded speed)."""
    return float(getattr(trial, "fit_speed_rpm", trial.speed_rpm))


def speed_bound_at(rows: Sequence[TrialResult], coverage: float = DEFAULT_COVERAGE,
                   confidence: float = DEFAULT_CONFIDENCE) -> float | None:
    """[N] the one-sample tolerance bound of the highest peaks of ``rows`` (one tested
    speed), None with fewer than two trials (no standard deviation)."""
    if len(rows) < 2:
        return None
    return one_sample_tolerance_bound([t.peak_force for t in rows], coverage, confidence)


def cap_at_tested_speed(ceiling_rpm: float, trials: Sequence[TrialResult], limit: float,
                     coverage: float = DEFAULT_COVERAGE, confidence: float = DEFAULT_CONFIDENCE,
                     *, inclusive: bool = False, reason: CapReason = "") -> SpeedBound:
    """The highest tested speed below ``ceiling_rpm`` [rpm] where every one of ``trials`` (the
    assessed ones) passes and the one-sample tolerance bound of their highest peaks is at or
    under ``limit`` [N]; "not determined" when none.

    Without ``inclusive``, ``ceiling_rpm`` is a tested (commanded) speed and the cap lies at a
    tested speed strictly below it; with ``inclusive`` it is a line's speed on the fit's axis,
    and a tested speed qualifies when the speed it was driven at is at or below it.

    The cap's ``speed_rpm`` is the speed really driven there: the lowest of the commanded speed
    and its trials' measured contact speeds (:func:`axis_speed`: a speed
    relabelled upwards cannot raise it past what the encoder measured); ``tested_speed_rpm``
    the commanded one. ``basis`` is ``"capped_at_tested_speed"`` (``"not_determined"``
    without one), ``one_sample_bound`` and ``limit`` the numbers; ``rejected_caps`` the higher
    tested speeds where every trial passes but the bound exceeds the limit. ``reasons`` is
    left empty: the caller says why the speed is capped.
    """
    groups = by_tested_speed(trials)
    rejected: list[tuple[float, float | None]] = []
    for speed in sorted(groups, reverse=True):
        rows = groups[speed]
        driven = min(min(axis_speed(t) for t in rows), speed)
        if (driven > ceiling_rpm) if inclusive else (speed >= ceiling_rpm):
            continue
        if not all(t.verdict == PASS for t in rows):
            continue
        bound = speed_bound_at(rows, coverage, confidence)
        if bound is not None and bound <= limit:
            return SpeedBound("bounded", driven, basis=CAPPED_AT_TESTED_SPEED,
                              one_sample_bound=bound, limit=float(limit), cap_reason=reason,
                              rejected_caps=tuple(rejected), tested_speed_rpm=speed)
        rejected.append((speed, bound))
    return SpeedBound("not determined", None, basis=NOT_DETERMINED_BASIS, limit=float(limit),
                      cap_reason=reason, rejected_caps=tuple(rejected))
