"""The next tests of a contact point validated at its operating speed: no speed
sweep, only the repetitions it lacks (:func:`validation_plan`, called by :mod:`.plan`)."""

from __future__ import annotations

from ..record import PlannedPoint, RegionPlan, RegionResult
from ..verdicts.validation import MIN_VALIDATION_REPETITIONS


def validation_plan(region: RegionResult, limit: float, limit_name: str,
                    force_uncertainty: float) -> RegionPlan:
    """A validated contact point's next tests: none when it passes with margin; the missing
    repetitions at the operating speed when it has fewer than 3; 3 more there when the
    tolerance bound of its peaks is above the limit (a small margin). Never a speed sweep:
    the application runs at its operating speed. ``limit`` [N], its name and the device's
    ``force_uncertainty`` U [N] are the ones the other regions' plans use (:mod:`.plan`)."""
    found = region.validation
    assert found is not None
    needed = max(0, MIN_VALIDATION_REPETITIONS - found.repetitions)
    if not needed and found.small_margin and found.verdict == "PASS":
        needed = MIN_VALIDATION_REPETITIONS
    why = ("to reach 3 repetitions at the operating speed" if found.repetitions < 3 else
           "small margin: more repetitions narrow the tolerance bound")
    points = (PlannedPoint(found.speed_rpm, needed, "confirmation", None, why),) if needed \
        else ()
    return RegionPlan(
        key=region.key, name=region.name, status="validation", limit=limit,
        limit_name=limit_name, n_trials=found.repetitions,
        tested_speeds_rpm=(found.speed_rpm,), point_speed_rpm=None, bound_speed_rpm=None,
        bracketed=False, bracket_note="validated at the operating speed: no speed sweep",
        expected_bound_speed_rpm=None, window_rpm=(), confirmation_speed_rpm=found.speed_rpm,
        confirmation_basis="the application's operating speed",
        force_uncertainty=force_uncertainty,
        confirmation_pass_probability=None, points=points,
        note=("nothing to add: every repetition passes with margin" if not needed else why),
        actuator=region.actuator)
