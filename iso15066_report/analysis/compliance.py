"""ISO/TS 15066 verdicts: per impact, per trial, per body region, and the permissible speed.

The rules:

- transient: the peak force of an impact must not exceed the region's transient force limit
  (twice the quasi-static limit, seed Table 1);
- quasi-static: the force more than 0.5 s after onset must not exceed the quasi-static limit;
- pressure: from a pressure map (smoothed peak), a measured peak pressure, or peak force /
  contact area, against the limits of the trial's Table A.2 location (the region's most
  conservative one when the trial names none), transient and quasi-static; without any
  pressure input the pressure checks are NOT ASSESSED and the campaign cannot PASS;
- every check under a decision rule of ILAC-G8:2019 (guarded acceptance by default: the
  device's expanded uncertainty U is a guard band; "not proven" counts as FAIL);
- a trial passes when all its impacts pass; a trial without any impact is NOT ASSESSED (no
  contact happened, so it demonstrates nothing) and stays out of the regression;
- a region is FAIL when any trial fails, PASS when at least one trial is assessed and all
  assessed trials pass, NOT ASSESSED otherwise; regions without trials are "not assessed",
  never "pass";
- the maximum permissible speed is the minimum over assessed regions of the conservative
  speed (upper prediction bound reaching the transient limit), with the point-estimate minimum
  beside it.

This module judges one body region (:func:`region_assessment`); one value against its limit
is :mod:`.limit_checks`, the campaign's verdict and blockers :mod:`.overall` (their public names
are importable from here too). The runner, :mod:`iso15066_report.analysis.pipeline`, runs all
of it for a campaign; the rules never import it.

Examples
--------
>>> c = force_check("transient force", 180.0, 220.0)
>>> c.verdict, c.margin, round(c.margin_percent, 2)
('PASS', 40.0, 18.18)
>>> force_check("transient force", 230.0, 220.0).verdict
'FAIL'
"""

from __future__ import annotations

import dataclasses
from typing import Sequence

from ..actuator.model import ActuatorParams, ControllerParams
from ..record import (
    FAIL, NOT_ASSESSED, PASS, ForceSpeedFit, ObserverComparison, RegionResult, TrialResult,
)
from ..standard import speed_axis
from ..standard.iso import BodyRegion, energy_model_speed
from .operating import operating_verdict
from .permissible import lower_of_responses
from .recording_coverage import cap_at_unassessed_trials
from .regression import choose_model, fit_both
from .speed_basis import (cap_at_failing_trials, cap_at_missing_trials, mark_unsupported,
                          refuting_failure_speed)
from ..defaults import DEFAULT_CONFIDENCE, DEFAULT_COVERAGE

# The public names of the split-off modules, importable from here as before.
from .limit_checks import (
    TRANSIENT_FORCE, QUASI_STATIC_FORCE, TRANSIENT_PRESSURE, QUASI_STATIC_PRESSURE, GUARDED,
    SIMPLE, DECISION_RULES, force_check, not_assessed_check, resolve_location, NO_PRESSURE,
    pressure_checks, combine, combine_checks, worst_check, HEAD_LIMITS, judged_area,
    speed_force_limit, guarded_speed_limit,
)
from .overall import (
    INPUT_BLOCKERS, NO_OPERATING_SPEED, rejected_input_blockers, missing_trial_blockers,
    overall_verdict, SPEED_NOT_DETERMINED, speed_not_determined_blockers,
    operating_speed_blockers, overall_result,
)


def region_assessment(
    region: BodyRegion,
    trials: Sequence[TrialResult],
    comparison: ObserverComparison,
    *,
    actuator: ActuatorParams,
    controller: ControllerParams,
    alpha: float,
    speed_limit: float | None = None,
    coverage: float = DEFAULT_COVERAGE,
    confidence: float = DEFAULT_CONFIDENCE,
    operating_speed_rpm: float | None = None,
    unanalysed: Sequence[tuple[str, float]] = (),
) -> RegionResult:
    """Fits, speeds, energy model and verdict of one body region from its trial rows.

    ``speed_limit`` [N] is the force the permissible speeds (fits, energy model) are derived
    against; default the region's transient limit (:func:`speed_force_limit` gives the
    quasi-static one for skull, forehead and face). The fits take each trial's first impact
    (the one at the commanded speed); every impact, re-impacts included, is still
    checked against the limits in the trial verdicts. The permissible speed is the tolerance
    speed of :func:`~.speed_basis.choose_model`. The verdict is about ``operating_speed_rpm``
    [rpm] (:func:`~.operating.operating_verdict`): CHARACTERISED without one.
    ``unanalysed`` holds (file, speed [rpm]) of the region's trials listed in campaign.toml
    ``[trials]`` but not analysed (absent or rejected): they might have failed, so the
    permissible speed is capped below the lowest of their speeds and marked provisional
    (:func:`~.speed_basis.cap_at_missing_trials`).
    """
    fit_limit = region.transient_force_limit if speed_limit is None else speed_limit
    assessed = [t for t in trials if t.verdict != NOT_ASSESSED]
    measured = [t for t in trials if t.peak_measured]  # the fit's data
    # x: per trial the lower of the commanded and the measured contact speed (where
    # the encoder ran slower, the force belongs to the lower speed, which steepens the
    # line); the commanded speed for a trial without an encoder (device-only)
    speeds = [t.fit_speed_rpm for t in measured]
    levels = dict(limit=fit_limit, alpha=alpha, coverage=coverage, confidence=confidence,
                  groups=[t.speed_rpm for t in measured])  # repetitions: the tested speeds
    fits: tuple[ForceSpeedFit, ForceSpeedFit] = fit_both(
        speeds, [t.fit_force for t in measured], **levels)
    peak_fits = fit_both(speeds, [t.peak_force for t in measured], **levels)
    chosen, first_speed, reason = choose_model(*fits)
    peak_chosen, peak_speed, peak_reason = choose_model(*peak_fits)
    permissible, response_reason = lower_of_responses(first_speed, peak_speed, peak_fits,
                                                      assessed, fit_limit, coverage, confidence)
    # The data refute the lines when trials fail below their bound (the quasi-static force or
    # the pressure fails first; failures above the bound it explains).
    failing_rpm = refuting_failure_speed(first_speed, assessed)
    caps = dict(limit=fit_limit, coverage=coverage, confidence=confidence)
    # Never at or above a tested speed where a trial fails (quasi-static, pressure, ...).
    permissible = cap_at_failing_trials(permissible, assessed, **caps)
    # What the assessed trials give: an operating speed above it fails whatever the trials
    # not assessed or not analysed would show; one below it waits for them.
    established = permissible
    # Nor at or above a tested speed with a trial NOT ASSESSED: it might have failed, as a
    # missing one might.
    permissible = cap_at_unassessed_trials(permissible, trials, **caps)
    # Nor at or above a listed speed whose trial was not analysed: it might have failed.
    present = permissible
    permissible = cap_at_missing_trials(present, assessed, unanalysed, **caps)
    # The fit's other speeds stay as fitted but say where the data refute them.
    fits = tuple(_mark_fit(f, failing_rpm, region.name) for f in fits)  # type: ignore[assignment]
    chosen_fit = fits[0] if chosen == "intercept" else fits[1]
    verdict = combine([t.verdict for t in trials])
    failing = [t for t in trials if t.verdict == FAIL]
    if verdict == FAIL:
        verdict_reason = (f"{len(failing)} of {len(trials)} trials exceed a limit "
                          f"(worst: {min(failing, key=lambda t: t.margin).trial_id})")
    elif verdict == PASS:
        verdict_reason = f"all {len(assessed)} assessed trials are within the limits"
    elif not measured:
        verdict_reason = "no trial of this region has an impact"
    else:
        verdict_reason = "no trial of this region could be fully assessed"
    no_impact = len(trials) - len(measured)
    unmeasured = len(measured) - len(assessed)
    if verdict != NOT_ASSESSED and no_impact:
        verdict_reason += f"; {no_impact} trials without an impact"
    if verdict != NOT_ASSESSED and unmeasured:
        verdict_reason += f"; {unmeasured} trials not assessed (a check could not be made)"
    trials_verdict = verdict
    verdict, verdict_reason, above = operating_verdict(
        trials, permissible, operating_speed_rpm, trials_verdict, verdict_reason,
        unanalysed=unanalysed, present=established,
        unassessed=tuple((t.trial_id, t.speed_rpm) for t in trials if t.verdict == NOT_ASSESSED))
    j_hat = actuator.reflected_inertia
    qs = [t.quasi_static_force for t in trials if t.quasi_static_force is not None]
    return RegionResult(
        key=region.key,
        name=region.name,
        quasi_static_force_limit=region.quasi_static_force_limit,
        transient_force_limit=region.transient_force_limit,
        spring_constant=region.spring_constant,
        human_mass=region.human_mass,
        transient_contact_advised_against=region.transient_contact_advised_against,
        n_trials=len(trials),
        trial_ids=tuple(t.trial_id for t in trials),
        max_peak_force=max((t.peak_force for t in trials), default=0.0),
        max_quasi_static_force=max(qs) if qs else None,
        fits=fits,
        chosen_model=chosen,
        chosen_model_reason=reason,
        allowed_speed=chosen_fit.allowed_speed,
        confidence_speed=chosen_fit.confidence_speed,
        conservative_speed=chosen_fit.conservative_speed,
        tolerance_speed=chosen_fit.tolerance_speed,
        permissible_speed=permissible,
        operating_speed_rpm=operating_speed_rpm,
        trials_verdict=trials_verdict,
        characterisation_trials=above,
        unanalysed_trials=tuple(sorted(unanalysed)),
        peak_fits=peak_fits,
        peak_chosen_model=peak_chosen,
        peak_chosen_model_reason=peak_reason,
        first_impact_speed=first_speed,
        highest_peak_speed=peak_speed,
        response_reason=response_reason,
        speed_without_unanalysed=present if unanalysed else None,
        # no actuator on a contact-speed axis: no effective mass, no energy-model speed
        energy_model=None if speed_axis.is_contact() else energy_model_speed(
            region, controller.virtual_inertia(j_hat), actuator.lever_arm,
            actuator.gear_ratio, force_limit=fit_limit),
        energy_model_reflected=None if speed_axis.is_contact() else energy_model_speed(
            region, j_hat, actuator.lever_arm, actuator.gear_ratio, force_limit=fit_limit),
        verdict=verdict,
        verdict_reason=verdict_reason,
        observers=comparison,
    )


def _mark_fit(fit: ForceSpeedFit, failing_rpm: float | None, region_name: str) -> ForceSpeedFit:
    """``fit`` with its speeds marked unsupported at or above ``failing_rpm`` [rpm]."""
    if failing_rpm is None:
        return fit
    return dataclasses.replace(fit, **{name: mark_unsupported(getattr(fit, name), failing_rpm,
                                                              region_name)
                           for name in ("allowed_speed", "confidence_speed",
                                        "conservative_speed", "tolerance_speed")})
