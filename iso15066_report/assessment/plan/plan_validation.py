"""The next tests of a contact point validated at its operating speed: no speed
sweep, only the repetitions it lacks (:func:`validation_plan`, called by :mod:`.plan`)."""

from __future__ import annotations

from typing import Literal

from ..record import (BracketReason, ConfirmationReason, LimitBasis, PlanNote, PlannedPoint,
                      PointReason, RegionPlan, RegionResult)
from ..verdicts.validation import MIN_VALIDATION_REPETITIONS


def validation_plan(region: RegionResult, limit: float, limit_basis: LimitBasis,
                    force_uncertainty: float) -> RegionPlan:
    """A validated contact point's next tests: none when it passes with margin; the missing
    repetitions at the operating speed when it has fewer than 3; 3 more there when the
    tolerance bound of its peaks is above the limit (a small margin). Never a speed sweep:
    the application runs at its operating speed. ``limit`` [N], which limit it is and the device's
    ``force_uncertainty`` U [N] are the ones the other regions' plans use (:mod:`.plan`)."""
    found = region.validation
    assert found is not None
    needed = max(0, MIN_VALIDATION_REPETITIONS - found.repetitions)
    if not needed and found.small_margin and found.verdict == "PASS":
        needed = MIN_VALIDATION_REPETITIONS
    too_few = found.repetitions < MIN_VALIDATION_REPETITIONS
    code: Literal["too_few_repetitions", "small_margin"] = (
        "too_few_repetitions" if too_few else "small_margin")
    enough = MIN_VALIDATION_REPETITIONS if too_few else None
    points = (PlannedPoint(found.speed_rpm, needed, "confirmation", None,
                           PointReason(code, needed=enough)),) if needed else ()
    return RegionPlan(
        key=region.key, name=region.name, status="validation", limit=limit,
        limit_basis=limit_basis, n_trials=found.repetitions,
        tested_speeds_rpm=(found.speed_rpm,), point_speed_rpm=None, bound_speed_rpm=None,
        bracketed=False, bracket_reasons=(BracketReason("validation"),),
        expected_bound_speed_rpm=None, window_rpm=(), confirmation_speed_rpm=found.speed_rpm,
        confirmation_reason=ConfirmationReason("operating_speed"),
        force_uncertainty=force_uncertainty,
        confirmation_pass_probability=None, points=points,
        notes=(PlanNote("validated_with_margin") if not needed else
               PlanNote(code, needed=enough),),
        actuator=region.actuator)
