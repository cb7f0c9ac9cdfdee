"""Validation: a contact point measured at its operating speed only, repetitions.

A lab validates an application by measuring each contact point at least three times at the
setting in use. No speed sweep, so no fit and no permissible speed: the verdict stands on the
repetitions themselves.

- A region is a validation when it has an operating speed and every one of its trials was
  run at that speed (:func:`is_validation`); trials at other speeds make it a characterisation
  (the fit, the permissible speed, the operating speed validated against it: :mod:`.operating`).
- PASS when every impact of every repetition (first impact and re-impacts) and the pressure
  pass the decision rule (the trial verdicts: value + U <= limit under guarded acceptance);
  FAIL when one fails; INCOMPLETE with fewer than :data:`MIN_VALIDATION_REPETITIONS` assessed
  repetitions.
- Beside it, the statistical margin: the one-sided (p, 1 - alpha) tolerance bound of the
  repetitions' highest peaks (one-sample, noncentral t; n = 3, 95 % / 90 %: k = 5.311,
  :func:`.tolerance.one_sample_tolerance_factor`) against the limit the peaks are judged at
  (less U under guarded acceptance). A bound above it is flagged "passes, small margin: run
  more repetitions"; under ``[analysis] validation_rule = "tolerance bound"`` it decides: a
  bound above the limit is not shown to conform, counted as FAIL (as guarded acceptance counts
  "not proven").
"""

from __future__ import annotations

import dataclasses
import math
from typing import Sequence

from ...defaults import DEFAULT_CONFIDENCE, DEFAULT_COVERAGE, VALIDATION_RULE
from ..record import (FAIL, NOT_ASSESSED, PASS, Blocker, CampaignKindReason, RegionResult,
                      TrialResult, ValidationReason, ValidationResult, VerdictReason)
from ..bounds.tolerance import one_sample_tolerance_bound, one_sample_tolerance_factor

#: Repetitions at the operating speed a validation needs.
MIN_VALIDATION_REPETITIONS = 3
#: Blocker kind: a validation with fewer than 3 assessed repetitions.
TOO_FEW_REPETITIONS = "validation_repetitions"
EACH_REPETITION = "each repetition"
TOLERANCE_BOUND = "tolerance bound"


def at_speed(trial_speed_rpm: float, operating_speed_rpm: float) -> bool:
    """The trial was run at the operating speed (equal to 1e-6 relative: the same setting)."""
    return math.isclose(trial_speed_rpm, operating_speed_rpm, rel_tol=1e-6)


def is_validation(trials: Sequence[TrialResult], operating_speed_rpm: float | None) -> bool:
    """Every trial of the region was run at its operating speed (None: no operating speed)."""
    return (operating_speed_rpm is not None and bool(trials)
            and all(at_speed(t.speed_rpm, operating_speed_rpm) for t in trials))


def validation_result(trials: Sequence[TrialResult], operating_speed_rpm: float, limit: float,
                      *, rule: str = VALIDATION_RULE, coverage: float = DEFAULT_COVERAGE,
                      confidence: float = DEFAULT_CONFIDENCE) -> ValidationResult:
    """The validation of one contact point from its repetitions at ``operating_speed_rpm``.

    ``limit`` [N]: the force the highest peaks' tolerance bound is compared with (the limit the
    permissible speed would be derived against, less U under guarded acceptance).
    """
    assessed = [t for t in trials if t.verdict != NOT_ASSESSED]
    peaks = tuple(float(t.peak_force) for t in assessed)
    n = len(peaks)
    factor = bound = margin = None
    if n >= 2:
        factor = one_sample_tolerance_factor(n, coverage, confidence)
        bound = one_sample_tolerance_bound(peaks, coverage, confidence)
        margin = limit - bound
    small = margin is not None and margin < 0.0
    failing = [t for t in assessed if t.verdict == FAIL]
    counts = dict(needed=MIN_VALIDATION_REPETITIONS, not_assessed=len(trials) - n)
    if failing:
        worst = min(failing, key=lambda t: t.margin)
        verdict, reason = FAIL, ValidationReason("repetitions_fail", failing=len(failing),
                                                 worst=worst.trial_id, **counts)
    elif n < MIN_VALIDATION_REPETITIONS:
        verdict, reason = "INCOMPLETE", ValidationReason("too_few_repetitions", **counts)
    elif rule == TOLERANCE_BOUND and small:
        verdict, reason = FAIL, ValidationReason("tolerance_bound_above_limit", **counts)
    else:
        verdict, reason = PASS, ValidationReason("validated", **counts)
    return ValidationResult(
        rule=rule, speed_rpm=float(operating_speed_rpm), repetitions=n,  # type: ignore[arg-type]
        trial_ids=tuple(t.trial_id for t in assessed), highest_peaks=peaks, limit=float(limit),
        coverage=coverage, confidence=confidence, factor=factor, bound=bound, margin=margin,
        small_margin=small, verdict=verdict, reason=reason)  # type: ignore[arg-type]


def validate_region(result: RegionResult, trials: Sequence[TrialResult], limit: float, *,
                    rule: str, coverage: float, confidence: float) -> RegionResult:
    """``result`` as a validation when :func:`is_validation` holds, else as a characterisation
    (with the reason either way); a NOT ASSESSED region stays so."""
    v_op = result.operating_speed_rpm
    if not is_validation(trials, v_op) or result.verdict == NOT_ASSESSED:
        speeds = sorted({round(t.speed_rpm, 6) for t in trials})
        why = (CampaignKindReason("speed_sweep", v_op, speeds=len(speeds)) if len(speeds) > 1
               else CampaignKindReason("single_speed", v_op, speed_rpm=speeds[0]) if speeds
               else CampaignKindReason("no_trial", v_op))
        return dataclasses.replace(result, campaign_kind="characterisation",
                                   campaign_kind_reason=why)
    assert v_op is not None
    found = validation_result(trials, v_op, limit, rule=rule, coverage=coverage,
                              confidence=confidence)
    why = CampaignKindReason("validation", v_op, repetitions=len(trials))
    return dataclasses.replace(result, campaign_kind="validation", campaign_kind_reason=why,
                               validation=found, verdict=found.verdict,
                               verdict_reason=VerdictReason("validation"))


def validation_blockers(regions: Sequence[RegionResult]) -> tuple[Blocker, ...]:
    """One blocker per validation with too few repetitions (INCOMPLETE, never PASS)."""
    return tuple(Blocker(TOO_FEW_REPETITIONS, regions=(r.name,), validation=r.validation)
                 for r in regions if r.validation is not None
                 and r.validation.verdict == "INCOMPLETE")
