"""The next tests of a campaign: bracket the limit, shrink the bound, confirm.

:func:`plan_tests` turns an :class:`~iso15066_report.assessment.record.Analysis` into a
:class:`~iso15066_report.assessment.record.NextTests`. Per assessed body region, in the order a lab runs
them:

1. **Bracket.** The data bracket the limit crossing when a tested speed lies at or below the bound
   speed (the basis of the permissible speed) and one at or above the point estimate (where the
   fit reaches the limit). Otherwise: ``repetitions`` trials at 0.85 x the bound speed (rounded
   down) and/or at 1.15 x the point estimate (rounded up), so that the next fit interpolates.
2. **Design.** ``budget`` trials over a grid of 11 candidate speeds from 0.75 to 1.25 x the
   point estimate (where the straight line is trusted), in points of ``repetitions`` trials, chosen to maximise the bound speed predicted
   with today's coefficients and residual spread, the lower over both models
   (:func:`iso15066_report.assessment.plan.plan_design.optimal_design`: the bound reaches the limit later the
   smaller the leverage there, i.e. the smaller the variance of the inverse prediction).
3. **Confirmation.** ``confirmation_repetitions`` (>= 3) trials at the application's operating
   speed when the campaign gives one, else at today's bound speed rounded down; each must stay at
   or below the limit less the device's expanded uncertainty U (guarded acceptance)
   (:mod:`.plan_confirmation`).

A region whose trials fail at a tested speed at or below the fit's point estimate is
**capped** (the permissible speed lies below the failing speed, cap): tests above the
failing speed cannot raise it, so its plan is the midpoint between the cap and the failing speed
and the confirmation, and its notes say what must change to go higher (:mod:`.plan_capped`).

A region with trials listed in campaign.toml ``[trials]`` but not analysed (absent or rejected)
runs them **first** (purpose "missing"): its permissible speed is provisional and capped below
them until they are; the rest of its plan stands on the speed the analysed trials give.

A region whose data give no rising fit gets a **starting design** instead: 0.7, 1.0 and 1.3 x a
prior estimate of the crossing (the line through the origin of its data, else the energy model
Eq. 1-3 with the lower of the two inertias), ``repetitions`` trials each.

The plan ends with the ``iso15066-report simulate`` command that runs the campaign with the plan
on the virtual twin (the tested points plus the planned ones), so plan -> simulate -> analyze
rehearses it. For a campaign the twin made (its campaign.toml starts with the command), the
command keeps that command's seed, observers and options, so the tested trials come out
identical and only the planned ones are new.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from ...defaults import DEFAULT_BUDGET, DEFAULT_REPETITIONS, MIN_CONFIRMATION
from ...core.standard import speed_axis
from ..record import (Analysis, BracketReason, ConfirmationReason, LimitBasis, NextTests,
                      PlanNote, PlannedPoint, PointReason, PriorSource, RegionPlan, RegionResult)
from .plan_capped import capped_plan
from .plan_command import simulate_command
from .plan_confirmation import confirmation_set
from .plan_missing import missing_first
from ..bounds.speed_basis import lowest_failing_speed
from .plan_validation import validation_plan
from .plan_design import (
    BasisName,
    LineFit,
    candidate_grid,
    optimal_design,
    round_down,
    round_near,
    round_up,
    worst_crossing,
)

#: Bracket points: this fraction below the bound speed, above the point estimate.
BRACKET_BELOW, BRACKET_ABOVE = 0.85, 1.15
#: The design's candidate window, as fractions of the point estimate, and its candidate speeds.
WINDOW = (0.75, 1.25)
CANDIDATES = 11
#: Starting design, as fractions of the prior estimate of the crossing.
STARTING_DESIGN = (0.7, 1.0, 1.3)
#: The bound the plan shrinks: the one-sided regression tolerance bound.
BASIS: BasisName = "tolerance"


# --------------------------------------------------------------------------- what the record holds
# One place each for what the analysis decides (switch here when the analysis changes).


def fit_points(analysis: Analysis, region: RegionResult) -> tuple[np.ndarray, np.ndarray]:
    """[rpm], [N] the speeds and forces the region's fit stands on: each trial's first impact
    (:attr:`TrialResult.fit_force`)."""
    trials = [t for t in analysis.trials_in(region) if t.peak_measured]
    return (np.array([t.speed_rpm for t in trials], dtype=np.float64),
            np.array([t.fit_force for t in trials], dtype=np.float64))


def speed_limit(region: RegionResult) -> tuple[float, LimitBasis]:
    """[N] the limit the region's permissible speed is derived against (the head's quasi-static
    limit by default), and which limit it is."""
    if region.speed_force_limit is None:
        return region.transient_force_limit, "transient"
    return (region.speed_force_limit,
            "quasi-static" if region.speed_limit_basis == "quasi-static" else "transient")


def bound_speed(analysis: Analysis, region: RegionResult) -> float | None:
    """[rpm] today's basis of the permissible speed (None when there is none): the region's
    permissible speed, the tolerance bound's speed of the conservatively chosen model."""
    return region.permissible_speed.speed_rpm


def levels(analysis: Analysis) -> tuple[float, float, float]:
    """alpha of the bands, coverage p and confidence 1 - alpha of the tolerance bound."""
    settings = analysis.parameters.settings
    return settings.alpha, settings.coverage, settings.confidence


def operating_speed(analysis: Analysis, key: str) -> float | None:
    """[rpm] the application's operating speed for region ``key`` (campaign.toml
    ``[application]``; None when not given)."""
    region = next((r for r in analysis.regions if r.key == key), None)
    return None if region is None else region.operating_speed_rpm


def force_uncertainty(analysis: Analysis, limit: float) -> float:
    """[N] what a confirmation trial's force must stay below ``limit`` by: the device's expanded
    uncertainty U (k = 2) at the limit under guarded acceptance (ILAC-G8), 0 under
    simple acceptance or when the device gives none. The analysis derives the permissible speed
    against ``limit - U`` (:func:`~.limit_checks.guarded_speed_limit`), so the design aims there."""
    from ..impacts.limit_checks import guarded_speed_limit  # the analysis's own guard band

    guarded, _ = guarded_speed_limit(limit, analysis.parameters.device,
                                     analysis.parameters.settings.decision_rule)
    return limit - guarded


# --------------------------------------------------------------------------- one region


def line_fits(region: RegionResult) -> list[LineFit]:
    """Today's fitted models whose force rises with speed and that the lack-of-fit test does not
    reject (the permissible speed comes from those); the design is judged over them."""
    out = []
    for fit in region.fits:
        rejected = fit.lack_of_fit is not None and fit.lack_of_fit.passed is False
        if (fit.status == "fitted" and fit.slope is not None and fit.slope > 0
                and fit.residual_std_error is not None and not rejected):
            out.append(LineFit(fit.model, fit.intercept or 0.0, fit.slope,
                               fit.residual_std_error))
    return out


#: [mm/s] ISO 10218-1's reduced speed for collaborative operation: the prior estimate of a
#: contact-speed campaign without a tested speed (no actuator, no energy model).
REDUCED_SPEED_MM_S = 250.0


def _prior_speed(region: RegionResult, x: np.ndarray, y: np.ndarray, limit: float
                 ) -> tuple[float, PriorSource]:
    """[rpm] a first guess of the crossing without a usable fit, and where it comes from."""
    if x.size and float(x @ y) > 0:
        slope = float(x @ y) / float(x @ x)
        return limit / slope, "origin_line"
    if region.energy_model is None or region.energy_model_reflected is None:
        # a contact-speed campaign: no actuator, no energy model; the highest speed tested,
        # else ISO 10218-1's reduced speed for collaborative operation
        if x.size:
            return float(np.max(x)), "highest_tested"
        return REDUCED_SPEED_MM_S, "reduced_speed"
    energy = min(region.energy_model.motor_speed_rpm, region.energy_model_reflected.motor_speed_rpm)
    return energy, "energy_model"


def _starting_design(region: RegionResult, common: dict, x: np.ndarray, y: np.ndarray,
                     limit: float, fitted: bool, point: float | None, bound: float | None,
                     target: float | None, repetitions: int) -> RegionPlan:
    """The plan of a region whose data give no rising fit (``fitted`` False) or no speed at the
    limit: :data:`STARTING_DESIGN` fractions of a prior estimate of the crossing
    (:func:`_prior_speed`), ``repetitions`` trials each, then plan again.

    ``x`` [rpm], ``y`` [N] the points so far, ``limit`` [N], ``point`` and ``bound`` [rpm]
    today's point estimate and bound speed (None when there is none), ``target`` [rpm] the
    operating speed."""
    prior, source = _prior_speed(region, x, y, limit)
    points = tuple(PlannedPoint(round_near(f * prior), repetitions, "bracket", None,
                                PointReason("prior_estimate", fraction=f, speed_rpm=prior))
                   for f in STARTING_DESIGN)
    why = BracketReason("no_speed_at_limit" if fitted else "no_rising_fit", speed_rpm=prior,
                        prior=source)
    return RegionPlan(
        **common, status="starting design", point_speed_rpm=point, bound_speed_rpm=bound,
        bracketed=False, bracket_reasons=(why,), expected_bound_speed_rpm=None, window_rpm=(),
        confirmation_speed_rpm=target, confirmation_reason=ConfirmationReason("after_a_fit"),
        confirmation_pass_probability=None, points=points, notes=(PlanNote("plan_again"),),
    )


def _bracket_points(chosen: LineFit, tested: tuple[float, ...], point: float, bound: float,
                    repetitions: int) -> tuple[list[PlannedPoint], list[BracketReason]]:
    """Step 1, bracket: the points that make the tested speeds [rpm] bracket the crossing (one
    at or below the bound speed ``bound``, one at or above the point estimate ``point``, both
    [rpm]), and what each one was missing (empty when the data bracket it already)."""
    planned: list[PlannedPoint] = []
    missing = []
    if not (bool(tested) and tested[0] <= bound):
        speed = round_down(BRACKET_BELOW * bound) if bound > 0 else round_down(0.5 * point)
        planned.append(PlannedPoint(speed, repetitions, "bracket", chosen.mean(speed),
                                    PointReason("below_bound_speed", speed_rpm=bound)))
        missing.append(BracketReason("none_at_or_below_bound", speed_rpm=bound))
    if not (bool(tested) and tested[-1] >= point):
        speed = round_up(BRACKET_ABOVE * point)
        planned.append(PlannedPoint(speed, repetitions, "bracket", chosen.mean(speed),
                                    PointReason("above_point_estimate", speed_rpm=point)))
        missing.append(BracketReason("none_at_or_above_point", speed_rpm=point))
    return planned, missing


def plan_region(analysis: Analysis, region: RegionResult, *, budget: int, repetitions: int,
                confirmation_repetitions: int) -> RegionPlan:
    """The next tests of one region (see the module docstring)."""
    if region.unanalysed_trials:  # those first, then the plan of the analysed trials' speed
        present = region.speed_without_unanalysed or region.permissible_speed
        later = plan_region(analysis, dataclasses.replace(
            region, permissible_speed=present, unanalysed_trials=()), budget=budget,
            repetitions=repetitions, confirmation_repetitions=confirmation_repetitions)
        return missing_first(analysis, region, later, confirmation_repetitions)
    if region.validation is not None:
        limit, limit_basis = speed_limit(region)
        return validation_plan(region, limit, limit_basis, force_uncertainty(analysis, limit))
    alpha, coverage, confidence = levels(analysis)
    limit, limit_basis = speed_limit(region)
    x, y = fit_points(analysis, region)
    tested = tuple(sorted({float(v) for v in x}))
    fits = line_fits(region)
    chosen = next((f for f in fits if f.model == region.chosen_model), None)
    u = force_uncertainty(analysis, limit)
    target = region.operating_speed_rpm  # [application], this region's (and actuator's)
    common = dict(key=region.key, name=region.name, limit=limit, limit_basis=limit_basis,
                  n_trials=int(x.size), tested_speeds_rpm=tested, force_uncertainty=u,
                  actuator=region.actuator)
    point = region.allowed_speed.speed_rpm
    bound = bound_speed(analysis, region)
    if chosen is None or point is None or bound is None:
        return _starting_design(region, common, x, y, limit, chosen is not None, point, bound,
                                target, repetitions)
    failing = lowest_failing_speed(
        [t for t in analysis.trials_in(region) if t.verdict != "NOT ASSESSED"])
    if failing is not None and region.allowed_speed.unsupported:  # the fit is refuted
        return capped_plan(analysis, region, common, chosen, x, point, bound, failing,
                           target, repetitions, confirmation_repetitions, u)
    planned, missing = _bracket_points(chosen, tested, point, bound, repetitions)
    fixed = [float(v) for v in x] + [p.speed_rpm for p in planned for _ in range(p.repetitions)]
    window = (round_near(WINDOW[0] * point), round_near(WINDOW[1] * point))
    design, expected = optimal_design(
        fits, fixed, candidate_grid(*window, CANDIDATES), budget, repetitions, limit - u,
        alpha=alpha, coverage=coverage, confidence=confidence, basis=BASIS)
    for speed, count in design:
        planned.append(PlannedPoint(speed, count, "design", chosen.mean(speed),
                                    PointReason("design")))
    if expected is None:
        expected = worst_crossing(fits, fixed, limit - u, alpha=alpha, coverage=coverage,
                                  confidence=confidence, basis=BASIS)
    confirm, basis, probability, notes = confirmation_set(
        analysis, region, chosen, x, bound, target, confirmation_repetitions, u, planned, limit)
    return RegionPlan(
        **common, status="planned", point_speed_rpm=point, bound_speed_rpm=bound,
        bracketed=not missing,
        bracket_reasons=tuple(missing) or (BracketReason("bracketed"),),
        expected_bound_speed_rpm=expected,
        window_rpm=window, confirmation_speed_rpm=confirm if confirm > 0 else None,
        confirmation_reason=basis, confirmation_pass_probability=probability,
        points=tuple(planned), notes=notes,
    )


def plan_tests(
    analysis: Analysis,
    *,
    folder: str | Path | None = None,
    name: str | None = None,
    budget: int = DEFAULT_BUDGET,
    repetitions: int = DEFAULT_REPETITIONS,
    confirmation_repetitions: int = MIN_CONFIRMATION,
    simulate_into: str | None = None,
    planned_only: bool = False,
    twin: str | None = None,
) -> NextTests:
    """The next tests of every region of ``analysis`` and the twin command that runs them.

    Parameters
    ----------
    analysis : Analysis
    folder : str or Path, optional
        Where the campaign is (its campaign.toml's first lines give the twin's command).
    name : str, optional
        The campaign folder as the command names it; default the analysis's folder name.
    budget : int
        Design trials per region (>= 0).
    repetitions : int
        Trials per bracket and design point (>= 1).
    confirmation_repetitions : int
        Trials of the confirmation set (>= 3).
    simulate_into : str, optional
        Folder the command writes; default ``<folder>_next``.
    planned_only : bool
        The command simulates the planned points only (a new campaign of the next tests), not
        the tested ones as well.
    twin : str, optional
        A calibrated twin's file (``calibrate``'s twin.toml): the command rehearses on it.
    """
    if budget < 0 or repetitions < 1:
        raise ValueError(f"budget must be >= 0 and repetitions >= 1, got {budget}, {repetitions}")
    if confirmation_repetitions < MIN_CONFIRMATION:
        raise ValueError(f"the confirmation set needs at least {MIN_CONFIRMATION} trials, got "
                         f"{confirmation_repetitions}")
    where = name if name is not None else analysis.campaign.folder
    regions = tuple(plan_region(analysis, r, budget=budget, repetitions=repetitions,
                                confirmation_repetitions=confirmation_repetitions)
                    for r in analysis.regions)
    base = None if folder is None else Path(folder)
    if analysis.speed_axis == speed_axis.CONTACT_SPEED_MM_S:
        command = ""  # the twin is an actuator rig: it cannot rehearse a robot arm's contacts
    elif len(analysis.actuators) > 1:  # one twin command per actuator: never one pooled campaign
        commands = []
        for actuator in analysis.actuators:
            mine = [i for i, r in enumerate(analysis.regions) if r.actuator == actuator.name]
            plans = tuple(regions[i] for i in mine)
            if not any(p.points for p in plans):
                continue
            sub = dataclasses.replace(
                analysis, regions=tuple(analysis.regions[i] for i in mine),
                trials=tuple(t for t in analysis.trials if t.actuator == actuator.name))
            commands.append(simulate_command(
                sub, plans, base, where, f"{simulate_into or where + '_next'}_{actuator.name}",
                planned_only=planned_only, actuator_name=actuator.name))
        command = "\n".join(commands)
    else:
        command = (simulate_command(analysis, regions, base, where,
                                    simulate_into or f"{where}_next", planned_only=planned_only)
                   if any(r.points for r in regions) else "")
    if twin is not None and command:  # the last --twin wins over one the campaign's command had
        import shlex

        command = "\n".join(f"{line} --twin {shlex.quote(twin)}" for line in command.splitlines())
    alpha, coverage, confidence = levels(analysis)
    return NextTests(budget=budget, repetitions=repetitions,
                    confirmation_repetitions=confirmation_repetitions,
                    basis=BASIS, alpha=alpha, coverage=coverage, confidence=confidence,
                    criterion="c_optimal", window=WINDOW, candidates=CANDIDATES,
                    regions=regions, simulate_command=command, twin_file=twin or "")
