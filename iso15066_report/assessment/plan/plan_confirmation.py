"""The confirmation set of a region's next tests (:mod:`.plan`, step 3): where it runs, why,
and the probability that every one of its trials stays at or below the limit less the device's
expanded uncertainty U (guarded acceptance)."""

from __future__ import annotations

import math

import numpy as np

from ..record import (Analysis, ConfirmationReason, ConfirmationReasonCode, PlanNote,
                      PlannedPoint, PointReason, RegionResult)
from .plan_design import LineFit, round_down
from ..bounds.tolerance import design_inverse, leverage


def pass_probability(fit: LineFit, x: np.ndarray, speed: float, allowed: float,
                     trials: int) -> float | None:
    """[-] P(every one of ``trials`` new tests at ``speed`` stays at or below ``allowed`` [N]),
    with the normal prediction distribution of today's fit: mean b0 + b1 x, variance
    s^2 (1 + h(x)) (the trials taken as independent)."""
    from scipy import stats  # lazy: start-up time

    if np.unique(x).size < fit.parameters or not np.any(x):
        return None
    h = float(leverage(speed, design_inverse(x, fit.model)))
    spread = fit.residual_std * math.sqrt(1.0 + h)
    mean = fit.mean(speed)
    if spread == 0.0:
        return 1.0 if mean <= allowed else 0.0
    return float(stats.norm.cdf((allowed - mean) / spread)) ** trials


def confirmation_set(analysis: Analysis, region: RegionResult, chosen: LineFit, x: np.ndarray,
                     bound: float, target: float | None, confirmation_repetitions: int, u: float,
                     planned: list[PlannedPoint], limit: float
                     ) -> tuple[float, ConfirmationReason, float | None, tuple[PlanNote, ...]]:
    """Where the confirmation set runs, why, its pass probability and its notes (none or
    one); appends the confirmation point to ``planned`` unless it is done already (every trial
    there passes).

    Parameters
    ----------
    chosen : LineFit
        Today's fit of the chosen model.
    x : ndarray
        [rpm] the speeds the fit stands on.
    bound : float
        [rpm] today's bound speed (the basis of the permissible speed).
    target : float or None
        [rpm] the application's operating speed; None when the campaign gives none.
    u : float
        [N] the device's expanded uncertainty U at the limit (0 under simple acceptance).
    limit : float
        [N] the limit the region's permissible speed is derived against.
    """
    code: ConfirmationReasonCode
    if target is not None:
        confirm, code = target, "operating_speed"
    else:
        confirm, code = round_down(bound), "bound_rounded_down"
    notes: tuple[PlanNote, ...] = ()
    if target is not None and target > bound:
        notes = (PlanNote("operating_above_bound", speed_rpm=target, bound_rpm=bound),)
    probability = None
    basis = ConfirmationReason(code)
    done = [t for t in analysis.trials_in(region) if abs(t.speed_rpm - confirm) < 0.5]
    if confirm > 0 and len(done) >= confirmation_repetitions and all(
            t.verdict == "PASS" for t in done):
        basis = ConfirmationReason(code, done=len(done))
    elif confirm > 0:
        planned.append(PlannedPoint(
            confirm, confirmation_repetitions, "confirmation", chosen.mean(confirm),
            PointReason("confirmation")))
        probability = pass_probability(chosen, x, confirm, limit - u, confirmation_repetitions)
    else:
        notes = notes or (PlanNote("bound_at_zero"),)
    return confirm, basis, probability, notes
