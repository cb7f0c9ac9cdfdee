"""The next tests of a capped region (:mod:`.plan`): its trials fail at a tested speed at or
below the fit's point estimate, so the permissible speed is capped below the failing speed and
tests above it cannot raise it: the midpoint between the cap and the failing speed, then the
confirmation (:mod:`.plan_confirmation`)."""

from __future__ import annotations

import numpy as np

from ..record import (Analysis, BracketReason, PlanNote, PlannedPoint, PointReason, RegionPlan,
                      RegionResult)
from .plan_confirmation import confirmation_set
from .plan_design import LineFit, round_near


def capped_plan(analysis: Analysis, region: RegionResult, common: dict, chosen: LineFit,
                x: np.ndarray, point: float, bound: float, failing: float,
                target: float | None, repetitions: int, confirmation_repetitions: int,
                u: float) -> RegionPlan:
    """The plan of a region whose trials fail at ``failing`` [rpm], at or below the fit's
    point estimate ``point``: the fit of first impacts is refuted there (a re-impact, the
    quasi-static force or the pressure fails first), and the permissible speed is capped at
    ``bound``, the highest tested speed below ``failing`` where every trial passes
    (:func:`~.speed_basis.cap_at_failing_trials`). Tests above ``failing`` cannot raise it and
    the design around the point estimate would aim at a refuted speed: the one useful test is
    the midpoint between ``bound`` and ``failing`` (rounded), which raises the cap to it only
    when every trial there passes; otherwise the failure mode itself must go."""
    planned: list[PlannedPoint] = []
    middle = round_near(0.5 * (bound + failing))
    if bound < middle < failing:
        planned.append(PlannedPoint(
            middle, repetitions, "bracket", chosen.mean(middle),
            PointReason("narrows_cap", speed_rpm=bound, failing_rpm=failing)))
    expected = middle if planned else bound
    confirm, basis, probability, notes = confirmation_set(
        analysis, region, chosen, x, bound, target, confirmation_repetitions, u, planned,
        common["limit"])
    why = PlanNote("capped", speed_rpm=bound, failing_rpm=failing, point_rpm=point,
                   middle_rpm=middle if planned else None)
    return RegionPlan(
        **common, status="capped", point_speed_rpm=point, bound_speed_rpm=bound,
        bracketed=True,
        bracket_reasons=(BracketReason("capped", speed_rpm=bound, failing_rpm=failing),),
        expected_bound_speed_rpm=expected, window_rpm=(bound, failing),
        confirmation_speed_rpm=confirm if confirm > 0 else None, confirmation_reason=basis,
        confirmation_pass_probability=probability, points=tuple(planned),
        notes=(*notes, why),
    )
