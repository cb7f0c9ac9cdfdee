"""A body region's permissible speed from its trials.

Both lines (with intercept and through the origin) are fitted to the first-impact force and to
the highest peak force of each trial against the speed really driven; each response chooses its
model (:func:`~.speed_basis.choose_model`), the lower of the two responses is the permissible
speed (:func:`~.permissible.lower_of_responses`), capped below every tested speed where a trial
fails, is NOT ASSESSED or was listed but not analysed (it might have failed). The fits' own
speeds stay as fitted but are marked where failing trials refute them.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Sequence

from ..record import (NOT_ASSESSED, ForceSpeedFit, ModelName, ModelReason, ResponseReason,
                      SpeedBound, TrialResult)
from .permissible import lower_of_responses
from .recording_coverage import cap_at_unassessed_trials
from .regression import fit_both
from .speed_basis import choose_model
from .speed_basis import (cap_at_failing_trials, cap_at_missing_trials, mark_unsupported,
                          refuting_failure_speed)


@dataclass(frozen=True)
class RegionSpeeds:
    """A region's fits and permissible speed (:func:`region_speeds`).

    Attributes
    ----------
    fits, peak_fits : (ForceSpeedFit, ForceSpeedFit)
        The intercept and the through-origin fit of the first-impact force and of the highest
        peak force [N] against the speed [rpm]; ``fits`` marked where failing trials refute
        them.
    chosen, peak_chosen : ModelName
        The model each response's speed comes from.
    reason, peak_reason : ModelReason
        Why each response's model was chosen.
    first_speed, peak_speed : SpeedBound
        [rpm] the tolerance speed of each response's chosen model.
    response_reason : ResponseReason
        Why the permissible speed comes from the response it comes from.
    permissible : SpeedBound
        [rpm] the lower response, capped at the failing, not-assessed and unanalysed trials.
    established : SpeedBound
        [rpm] what the assessed trials give (capped at the failing trials only).
    present : SpeedBound
        [rpm] what the analysed trials give (capped at the failing and not-assessed trials).
    """

    fits: tuple[ForceSpeedFit, ForceSpeedFit]
    peak_fits: tuple[ForceSpeedFit, ForceSpeedFit]
    chosen: ModelName
    reason: ModelReason
    peak_chosen: ModelName
    peak_reason: ModelReason
    first_speed: SpeedBound
    peak_speed: SpeedBound
    response_reason: ResponseReason
    permissible: SpeedBound
    established: SpeedBound
    present: SpeedBound

    @property
    def chosen_fit(self) -> ForceSpeedFit:
        """The first-impact fit of the chosen model."""
        return self.fits[0] if self.chosen == "intercept" else self.fits[1]


def region_speeds(trials: Sequence[TrialResult], unanalysed: Sequence[tuple[str, float]],
                  region_name: str, *, limit: float, alpha: float, coverage: float,
                  confidence: float) -> RegionSpeeds:
    """Fits, chosen models and capped permissible speed of one region's trials.

    Parameters
    ----------
    trials : sequence of TrialResult
        The region's trials; those with a measured peak are the fits' data, the assessed ones
        decide the response and the caps.
    unanalysed : sequence of (str, float)
        (file, speed [rpm]) of the region's listed trials not analysed (absent or rejected).
    region_name : str
        The region's printed name (in the notes of refuted speeds).
    limit : float
        [N] the force the speeds are derived against.
    alpha, coverage, confidence : float
        [-] the fits' significance level and the tolerance bound's coverage and confidence.
    """
    assessed = [t for t in trials if t.verdict != NOT_ASSESSED]
    measured = [t for t in trials if t.peak_measured]  # the fit's data
    # x: per trial the lower of the commanded and the measured contact speed (where
    # the encoder ran slower, the force belongs to the lower speed, which steepens the
    # line); the commanded speed for a trial without an encoder (device-only)
    speeds = [t.fit_speed_rpm for t in measured]
    levels = dict(limit=limit, alpha=alpha, coverage=coverage, confidence=confidence,
                  groups=[t.speed_rpm for t in measured])  # repetitions: the tested speeds
    fits: tuple[ForceSpeedFit, ForceSpeedFit] = fit_both(
        speeds, [t.fit_force for t in measured], **levels)
    peak_fits = fit_both(speeds, [t.peak_force for t in measured], **levels)
    chosen, first_speed, reason = choose_model(*fits)
    peak_chosen, peak_speed, peak_reason = choose_model(*peak_fits)
    permissible, response_reason = lower_of_responses(first_speed, peak_speed, peak_fits,
                                                      assessed, limit, coverage, confidence)
    # The data refute the lines when trials fail below their bound (the quasi-static force or
    # the pressure fails first; failures above the bound it explains).
    failing_rpm = refuting_failure_speed(first_speed, assessed)
    caps = dict(limit=limit, coverage=coverage, confidence=confidence)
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
    fits = tuple(_mark_fit(f, failing_rpm, region_name) for f in fits)  # type: ignore[assignment]
    return RegionSpeeds(fits=fits, peak_fits=peak_fits, chosen=chosen, reason=reason,
                        peak_chosen=peak_chosen, peak_reason=peak_reason,
                        first_speed=first_speed, peak_speed=peak_speed,
                        response_reason=response_reason, permissible=permissible,
                        established=established, present=present)


def _mark_fit(fit: ForceSpeedFit, failing_rpm: float | None, region_name: str) -> ForceSpeedFit:
    """``fit`` with its speeds marked unsupported at or above ``failing_rpm`` [rpm]."""
    if failing_rpm is None:
        return fit
    return dataclasses.replace(fit, **{name: mark_unsupported(getattr(fit, name), failing_rpm,
                                                              region_name)
                           for name in ("allowed_speed", "confidence_speed",
                                        "conservative_speed", "tolerance_speed")})
