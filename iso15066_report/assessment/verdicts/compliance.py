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

This module judges one body region (:func:`region_assessment`); its permissible speed is
:mod:`.region_speed`, one value against its limit :mod:`.limit_checks`, the campaign's verdict
and blockers :mod:`.overall`. The runner, :mod:`iso15066_report.assessment.campaign.pipeline`, runs all
of it for a campaign; the rules never import it.
"""

from __future__ import annotations

from typing import Sequence

from ...core.actuator.model import ActuatorParams, ControllerParams
from ..record import (FAIL, NOT_ASSESSED, PASS, ObserverComparison, RegionResult, TrialResult,
                      Verdict, TrialsReason, TrialsReasonCode)
from ...core.standard import speed_axis
from ...core.standard.iso import BodyRegion, EnergyModelSpeed, energy_model_speed
from ..impacts.limit_checks import combine
from .operating import operating_verdict
from ..bounds.region_speed import region_speeds
from ...defaults import DEFAULT_CONFIDENCE, DEFAULT_COVERAGE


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
    against; default the region's transient limit (:func:`~.limit_checks.speed_force_limit`
    gives the quasi-static one for skull, forehead and face). The fits take each trial's first
    impact (the one at the commanded speed); every impact, re-impacts included, is still
    checked against the limits in the trial verdicts. The permissible speed is the tolerance
    speed of :func:`~.speed_basis.choose_model` (:func:`~.region_speed.region_speeds`). The verdict is about ``operating_speed_rpm``
    [rpm] (:func:`~.operating.operating_verdict`): CHARACTERISED without one.
    ``unanalysed`` holds (file, speed [rpm]) of the region's trials listed in campaign.toml
    ``[trials]`` but not analysed (absent or rejected): they might have failed, so the
    permissible speed is capped below the lowest of their speeds and marked provisional
    (:func:`~.speed_basis.cap_at_missing_trials`).
    """
    fit_limit = region.transient_force_limit if speed_limit is None else speed_limit
    speeds = region_speeds(trials, unanalysed, region.name, limit=fit_limit, alpha=alpha,
                           coverage=coverage, confidence=confidence)
    trials_verdict, trials_reason = trials_verdict_reason(trials)
    verdict, verdict_reason, above = operating_verdict(
        trials, speeds.permissible, operating_speed_rpm, trials_verdict, trials_reason,
        unanalysed=unanalysed, present=speeds.established,
        unassessed=tuple((t.trial_id, t.speed_rpm) for t in trials if t.verdict == NOT_ASSESSED))
    chosen_fit = speeds.chosen_fit
    qs = [t.quasi_static_force for t in trials if t.quasi_static_force is not None]
    energy_model, energy_model_reflected = energy_model_speeds(region, actuator, controller,
                                                               fit_limit)
    return RegionResult(
        key=region.key,
        name=region.name,
        body_region=region,
        n_trials=len(trials),
        trial_ids=tuple(t.trial_id for t in trials),
        max_peak_force=max((t.peak_force for t in trials), default=0.0),
        max_quasi_static_force=max(qs) if qs else None,
        fits=speeds.fits,
        chosen_model=speeds.chosen,
        chosen_model_reasons=(speeds.reason,),
        allowed_speed=chosen_fit.allowed_speed,
        confidence_speed=chosen_fit.confidence_speed,
        conservative_speed=chosen_fit.conservative_speed,
        tolerance_speed=chosen_fit.tolerance_speed,
        permissible_speed=speeds.permissible,
        operating_speed_rpm=operating_speed_rpm,
        trials_verdict=trials_verdict,
        characterisation_trials=above,
        unanalysed_trials=tuple(sorted(unanalysed)),
        peak_fits=speeds.peak_fits,
        peak_chosen_model=speeds.peak_chosen,
        peak_chosen_model_reasons=(speeds.peak_reason,),
        first_impact_speed=speeds.first_speed,
        highest_peak_speed=speeds.peak_speed,
        response_reason=speeds.response_reason,
        speed_without_unanalysed=speeds.present if unanalysed else None,
        energy_model=energy_model,
        energy_model_reflected=energy_model_reflected,
        verdict=verdict,
        verdict_reason=verdict_reason,
        observers=comparison,
    )


def trials_verdict_reason(trials: Sequence[TrialResult]) -> tuple[Verdict, TrialsReason]:
    """The verdict of a region's trials, each at its own speed, and its reason.

    FAIL when any trial fails (the reason names the worst, the least margin [N]), PASS when
    at least one is assessed and all assessed pass, NOT ASSESSED otherwise; the reason counts
    the trials without an impact and those not assessed (a check could not be made).
    """
    assessed = [t for t in trials if t.verdict != NOT_ASSESSED]
    measured = [t for t in trials if t.peak_measured]
    verdict = combine([t.verdict for t in trials])
    failing = [t for t in trials if t.verdict == FAIL]
    code: TrialsReasonCode = ("trials_exceed" if verdict == FAIL else "trials_within"
                              if verdict == PASS else "not_fully_assessed" if measured
                              else "no_impact")
    counted = verdict != NOT_ASSESSED
    return verdict, TrialsReason(
        code, trials=len(trials), failing=len(failing), assessed=len(assessed),
        worst=min(failing, key=lambda t: t.margin).trial_id if failing else None,
        without_impact=len(trials) - len(measured) if counted else 0,
        not_assessed=len(measured) - len(assessed) if counted else 0)


def energy_model_speeds(region: BodyRegion, actuator: ActuatorParams,
                        controller: ControllerParams, force_limit: float
                        ) -> tuple[EnergyModelSpeed | None, EnergyModelSpeed | None]:
    """The energy model's permissible speed (Eq. 1-3) against ``force_limit`` [N], with the
    controller's virtual inertia [kg m^2] and with the reflected inertia alone; both None on a
    contact-speed axis (no actuator, no effective mass)."""
    if speed_axis.is_contact():
        return None, None
    j_hat = actuator.reflected_inertia
    return (energy_model_speed(region, controller.virtual_inertia(j_hat), actuator.lever_arm,
                               actuator.gear_ratio, force_limit=force_limit),
            energy_model_speed(region, j_hat, actuator.lever_arm, actuator.gear_ratio,
                               force_limit=force_limit))
