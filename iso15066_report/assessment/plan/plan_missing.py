"""The next tests of a region whose listed trials were not all analysed (:mod:`.plan`): those
trials first, at the speeds campaign.toml ``[trials]`` lists them, then the plan of the speed
the analysed trials give. Until they are run the region's permissible speed is provisional,
capped below them (:func:`~.speed_basis.cap_at_missing_trials`).
"""

from __future__ import annotations

import dataclasses

from ..record import Analysis, PlanNote, PlannedPoint, PointReason, RegionPlan, RegionResult


def missing_first(analysis: Analysis, region: RegionResult, later: RegionPlan,
                  confirmation_repetitions: int) -> RegionPlan:
    """``later`` (the plan of ``region`` as if its permissible speed were the analysed trials'
    :attr:`~RegionResult.speed_without_unanalysed`) with the region's trials not analysed
    first (purpose "missing", one point per listed speed); a confirmation set at a speed that
    those trials complete (with the passing ones there) is not planned a second time."""
    present = region.speed_without_unanalysed or region.permissible_speed
    fit = region.fit(region.chosen_model)
    by_speed: dict[float, list[str]] = {}
    for name, rpm in region.unanalysed_trials:
        by_speed.setdefault(rpm, []).append(name)
    first = tuple(PlannedPoint(
        rpm, len(names), "missing",
        None if fit.slope is None else (fit.intercept or 0.0) + fit.slope * rpm,
        PointReason("not_analysed", trials=tuple(names)))
        for rpm, names in sorted(by_speed.items()))
    trials = analysis.trials_in(region)

    def completed(point: PlannedPoint) -> bool:
        passing = [t for t in trials
                   if abs(t.speed_rpm - point.speed_rpm) < 0.5 and t.verdict == "PASS"]
        return (point.purpose == "confirmation" and point.speed_rpm in by_speed
                and len(passing) + len(by_speed[point.speed_rpm]) >= confirmation_repetitions)

    why = PlanNote("missing_first", speed_rpm=present.speed_rpm,
                   count=sum(p.repetitions for p in first),
                   status=None if present.speed_rpm is not None else present.status)
    return dataclasses.replace(later, points=first + tuple(p for p in later.points
                                                           if not completed(p)),
                               notes=(why, *later.notes))
