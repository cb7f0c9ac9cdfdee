"""A body region's verdict about the application's operating speed.

Characterisation finds the permissible speed: a campaign that brackets a limit has trials above
it by design. Validation asks whether the application, at the speed it will run, passes. So:

- with an operating speed v_op [rpm], the region is PASS only when v_op is at or below the
  region's permissible speed (the tolerance bound's speed) **and** every trial at or
  below v_op (the confirmation trials) passes; FAIL when a trial at or below v_op fails, or when
  v_op is above the permissible speed (the reason names both speeds). Trials above v_op are
  characterisation: shown and marked, they do not fail the verdict;
- PASS also needs confirmation trials **at** v_op (within :data:`CONFIRMATION_SPEED_TOLERANCE`),
  every one assessed and passing: trials at lower speeds confirm nothing
  about v_op, and a confirmation trial NOT ASSESSED might have failed. Otherwise the region is
  CHARACTERISED, not PASS (the campaign is INCOMPLETE, :data:`OPERATING_SPEED_NOT_CONFIRMED`);
- without an operating speed, or without a permissible speed to compare it with, the region is
  CHARACTERISED ("permissible up to X rpm"): neither PASS nor FAIL.

Examples
--------
>>> from iso15066_report.assessment.record import SpeedBound
>>> operating_verdict([], SpeedBound("bounded", 5000.0), None, "FAIL", None)[0]
'CHARACTERISED'
"""

from __future__ import annotations

import dataclasses
from typing import Sequence

from ..record import (FAIL, NOT_ASSESSED, PASS, RegionVerdict, SpeedBound, TrialResult,
                      TrialsReason, Verdict, VerdictReason)
from ..bounds.tested_cap import axis_speed

#: Blocker kind: an operating speed is given, but no assessed trial at or below it confirms it.
OPERATING_SPEED_NOT_CONFIRMED = "operating_speed_not_confirmed"
CHARACTERISED_REGION: RegionVerdict = "CHARACTERISED"
#: [-] a trial confirms the operating speed v_op when its commanded speed is within this
#: fraction of v_op (the contact-speed flag's 3 %, :mod:`.contact_speed`).
CONFIRMATION_SPEED_TOLERANCE = 0.03


def operating_verdict(
    trials: Sequence[TrialResult],
    permissible: SpeedBound,
    operating_speed_rpm: float | None,
    trials_verdict: Verdict,
    trials_reason: TrialsReason | None,
    *,
    unanalysed: Sequence[tuple[str, float]] = (),
    present: SpeedBound | None = None,
    unassessed: Sequence[tuple[str, float]] = (),
) -> tuple[RegionVerdict, VerdictReason, tuple[str, ...]]:
    """The region verdict, its reason and the characterisation trials (above v_op).

    Parameters
    ----------
    trials : sequence of TrialResult
        The region's trials.
    permissible : SpeedBound
        [rpm] the region's permissible speed.
    operating_speed_rpm : float or None
        [rpm] v_op, the application's operating motor speed for the region.
    trials_verdict : str
        The verdict of every trial at its own speed (the characterisation).
    trials_reason : TrialsReason or None
        Its reason.
    unanalysed : sequence of (str, float)
        (file, speed [rpm]) of the region's trials listed in campaign.toml ``[trials]`` but
        not analysed (absent or rejected); ``permissible`` is then capped below them
        (provisional) and ``present`` is the speed the analysed trials give. An operating speed
        above ``present`` FAILs as it would without them (the analysed data already put
        it above the permissible speed); one between ``permissible`` and ``present`` cannot be
        validated: CHARACTERISED, never PASS, until they are run.
    unassessed : sequence of (str, float)
        (trial, speed [rpm]) of the region's trials NOT ASSESSED (a check could not be made):
        they cap ``permissible`` as missing ones do, and ``present`` is then the
        speed the assessed trials give; an operating speed between the two is CHARACTERISED
        until they are repeated.
    """
    if trials_verdict == NOT_ASSESSED:
        return NOT_ASSESSED, VerdictReason("trials_not_assessed", trials=trials_reason), ()
    if operating_speed_rpm is None:
        return CHARACTERISED_REGION, VerdictReason("no_operating_speed", trials=trials_reason,
                                                   permissible=permissible), ()
    v_op = float(operating_speed_rpm)
    tolerance = CONFIRMATION_SPEED_TOLERANCE * v_op
    confirming = [t for t in trials if t.speed_rpm <= v_op + tolerance]  # a failure counts
    at_speed = [t for t in confirming if abs(t.speed_rpm - v_op) <= tolerance]
    above = tuple(t.trial_id for t in trials if t.speed_rpm > v_op + tolerance)
    v_axis = _driven_operating_speed(v_op, at_speed)
    base = VerdictReason("confirmed", permissible=permissible, operating_speed_rpm=v_op,
                         driven_rpm=v_axis, characterisation=len(above))
    failing = [t for t in confirming if t.verdict == FAIL]
    if failing:
        worst = min(failing, key=lambda t: t.margin)
        return FAIL, dataclasses.replace(
            base, code="confirmation_trials_fail", count=len(failing), of=len(confirming),
            worst=worst.trial_id, worst_speed_rpm=worst.speed_rpm), above
    exceeded = _above_permissible(base, present, unanalysed, unassessed)
    if exceeded is not None:
        return FAIL, exceeded, above
    if (unanalysed or unassessed) and (permissible.speed_rpm is None
                                      or v_axis > permissible.speed_rpm):
        return CHARACTERISED_REGION, dataclasses.replace(
            base, code="pending_trials", unanalysed=tuple(sorted(n for n, _ in unanalysed)),
            unassessed=tuple(sorted(n for n, _ in unassessed))), above
    verdict, reason = _confirmation(base, trials, confirming, at_speed)
    return verdict, reason, above


def _driven_operating_speed(v_op: float, at_speed: Sequence[TrialResult]) -> float:
    """[rpm] v_op on the fit's axis, the speed really driven.

    The permissible speed is on the axis of the lower of the commanded and the measured contact
    speed: v_op is compared on it too, scaled as its confirmation trials ``at_speed`` were
    driven (their setting is the application's); never above v_op.
    """
    driven = min((axis_speed(t) / t.speed_rpm for t in at_speed if t.speed_rpm), default=1.0)
    return v_op * min(driven, 1.0)


def _above_permissible(base: VerdictReason, present: SpeedBound | None,
                       unanalysed: Sequence[tuple[str, float]],
                       unassessed: Sequence[tuple[str, float]]) -> VerdictReason | None:
    """Why v_op [rpm] (as driven: ``base``) FAILs: it is above the permissible speed the
    analysed and assessed trials already give (``present`` while trials are pending); None
    when it is not, or when a pending trial may still settle a rejected tested speed."""
    assert base.permissible is not None and base.operating_speed_rpm is not None
    v_op, v_axis = base.operating_speed_rpm, base.driven_rpm or 0.0
    pending = bool(unanalysed or unassessed)
    established = present if pending and present is not None else base.permissible
    # A tested speed the one-sample bound rejected while one of its listed trials is missing
    # or not assessed is not settled against v_op: that trial may complete the set.
    missing_rpm = {speed for _, speed in (*unanalysed, *unassessed)}
    unsettled = any(speed in missing_rpm and speed <= v_op
                    for speed, _ in established.rejected_caps)
    if established.speed_rpm is not None and v_axis > established.speed_rpm and not unsettled:
        given = "analysed" if unanalysed else "assessed" if unassessed else ""
        return dataclasses.replace(base, code="above_permissible", given=given,
                                   speed_rpm=established.speed_rpm)
    return None


def _confirmation(base: VerdictReason, trials: Sequence[TrialResult],
                  confirming: Sequence[TrialResult],
                  at_speed: Sequence[TrialResult]) -> tuple[RegionVerdict, VerdictReason]:
    """PASS when v_op [rpm] (as driven: ``base``) is at or below the permissible speed and
    confirmed: trials at v_op, every one assessed and passing, within the tested speeds.
    CHARACTERISED, and why, otherwise (no permissible speed, no assessed trial at v_op, one of
    them not assessed, or v_op above the highest assessed tested speed)."""
    assert base.permissible is not None and base.operating_speed_rpm is not None
    if base.permissible.speed_rpm is None:
        return CHARACTERISED_REGION, dataclasses.replace(base, code="no_permissible_speed")
    base = dataclasses.replace(base, speed_rpm=base.permissible.speed_rpm)
    passed = [t for t in at_speed if t.verdict == PASS]
    if not passed:
        return CHARACTERISED_REGION, dataclasses.replace(base, code="not_confirmed_at_speed",
                                                         of=len(confirming))
    unmade = [t for t in at_speed if t.verdict != PASS]
    if unmade:
        return CHARACTERISED_REGION, dataclasses.replace(
            base, code="confirmation_not_assessed", count=len(unmade), of=len(at_speed),
            trial_ids=tuple(t.trial_id for t in unmade))
    # The permissible speed above the highest assessed tested speed rests on the fit's
    # extrapolation ("confirm by a test at this speed"): an operating speed there is no more
    # confirmed than one below every tested speed.
    tested = max((t.speed_rpm for t in trials if t.verdict != NOT_ASSESSED), default=None)
    if tested is not None and base.operating_speed_rpm > tested:
        return CHARACTERISED_REGION, dataclasses.replace(base, code="above_tested_speeds",
                                                         tested_rpm=tested)
    return PASS, dataclasses.replace(base, count=len(passed))
