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
>>> operating_verdict([], SpeedBound("bounded", 5000.0), None, "FAIL", "")[0]
'CHARACTERISED'
"""

from __future__ import annotations

from typing import Sequence

from ...core.standard import speed_axis
from ..record import FAIL, NOT_ASSESSED, PASS, RegionVerdict, SpeedBound, TrialResult, Verdict
from ..bounds.tested_cap import axis_speed

#: Blocker kind: an operating speed is given, but no assessed trial at or below it confirms it.
OPERATING_SPEED_NOT_CONFIRMED = "operating_speed_not_confirmed"
CHARACTERISED_REGION: RegionVerdict = "CHARACTERISED"
#: [-] a trial confirms the operating speed v_op when its commanded speed is within this
#: fraction of v_op (the contact-speed flag's 3 %, :mod:`.contact_speed`).
CONFIRMATION_SPEED_TOLERANCE = 0.03


def _rpm(value: float) -> str:
    return speed_axis.speed_text(value)


def permissible_words(permissible: SpeedBound) -> str:
    """``"permissible up to 3498 rpm"``, or why there is no such speed.

    >>> permissible_words(SpeedBound("bounded", 3497.6))
    'permissible up to 3498 rpm'
    >>> permissible_words(SpeedBound("not determined", None))
    'maximum permissible speed not determined'
    """
    if permissible.speed_rpm is None:
        return f"maximum permissible speed {permissible.status}"
    if permissible.status == "exceeded at zero speed":
        return ("no transient contact permissible (the bound exceeds the limit at "
                f"0 {speed_axis.unit()})")
    return f"permissible up to {_rpm(permissible.speed_rpm)}"


def operating_verdict(
    trials: Sequence[TrialResult],
    permissible: SpeedBound,
    operating_speed_rpm: float | None,
    trials_verdict: Verdict,
    trials_reason: str,
    *,
    unanalysed: Sequence[tuple[str, float]] = (),
    present: SpeedBound | None = None,
    unassessed: Sequence[tuple[str, float]] = (),
) -> tuple[RegionVerdict, str, tuple[str, ...]]:
    """The region verdict, its reason and the characterisation trials (above v_op).

    Parameters
    ----------
    trials : sequence of TrialResult
        The region's trials.
    permissible : SpeedBound
        [rpm] the region's permissible speed.
    operating_speed_rpm : float or None
        [rpm] v_op, the application's operating motor speed for the region.
    trials_verdict, trials_reason : str
        The verdict of every trial at its own speed and its reason (the characterisation).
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
        return NOT_ASSESSED, trials_reason, ()
    up_to = permissible_words(permissible)
    if operating_speed_rpm is None:
        return CHARACTERISED_REGION, (
            f"characterised, not validated: {up_to}; give the application's operating speed "
            f"(campaign.toml [application]) for a verdict; the trials at their own speeds: "
            f"{trials_reason}"), ()
    v_op = float(operating_speed_rpm)
    tolerance = CONFIRMATION_SPEED_TOLERANCE * v_op
    confirming = [t for t in trials if t.speed_rpm <= v_op + tolerance]  # a failure counts
    at_speed = [t for t in confirming if abs(t.speed_rpm - v_op) <= tolerance]
    above = tuple(t.trial_id for t in trials if t.speed_rpm > v_op + tolerance)
    marked = (f"; {len(above)} trials above it are characterisation, not failing the verdict"
              if above else "")
    v_axis = _driven_operating_speed(v_op, at_speed)
    failing = [t for t in confirming if t.verdict == FAIL]
    if failing:
        worst = min(failing, key=lambda t: t.margin)
        return FAIL, (f"{len(failing)} of {len(confirming)} trials at or below the operating "
                      f"speed {_rpm(v_op)} exceed a limit (worst: {worst.trial_id} at "
                      f"{_rpm(worst.speed_rpm)}){marked}"), above
    exceeded = _above_permissible(v_op, v_axis, permissible, present, unanalysed, unassessed)
    if exceeded is not None:
        return FAIL, exceeded + marked, above
    if (unanalysed or unassessed) and (permissible.speed_rpm is None
                                      or v_axis > permissible.speed_rpm):
        return CHARACTERISED_REGION, _pending_reason(v_op, permissible, unanalysed,
                                                     unassessed) + marked, above
    verdict, reason = _confirmation(v_op, v_axis, permissible, trials, confirming, at_speed)
    return verdict, reason + marked, above


def _driven_operating_speed(v_op: float, at_speed: Sequence[TrialResult]) -> float:
    """[rpm] v_op on the fit's axis, the speed really driven.

    The permissible speed is on the axis of the lower of the commanded and the measured contact
    speed: v_op is compared on it too, scaled as its confirmation trials ``at_speed`` were
    driven (their setting is the application's); never above v_op.
    """
    driven = min((axis_speed(t) / t.speed_rpm for t in at_speed if t.speed_rpm), default=1.0)
    return v_op * min(driven, 1.0)


def _as_driven(v_op: float, v_axis: float) -> str:
    """The words for v_op driven slower at contact (``v_axis`` [rpm]), empty otherwise."""
    return (f" (driven at {_rpm(v_axis)} at contact, as its trials were)"
            if round(v_axis) < round(v_op) else "")


def _above_permissible(v_op: float, v_axis: float, permissible: SpeedBound,
                       present: SpeedBound | None, unanalysed: Sequence[tuple[str, float]],
                       unassessed: Sequence[tuple[str, float]]) -> str | None:
    """Why v_op [rpm] (``v_axis`` [rpm] as driven) FAILs: it is above the permissible speed
    the analysed and assessed trials already give (``present`` while trials are pending);
    None when it is not, or when a pending trial may still settle a rejected tested speed."""
    pending = bool(unanalysed or unassessed)
    established = present if pending and present is not None else permissible
    # A tested speed the one-sample bound rejected while one of its listed trials is missing
    # or not assessed is not settled against v_op: that trial may complete the set.
    missing_rpm = {speed for _, speed in (*unanalysed, *unassessed)}
    unsettled = any(speed in missing_rpm and speed <= v_op
                    for speed, _ in established.rejected_caps)
    if established.speed_rpm is not None and v_axis > established.speed_rpm and not unsettled:
        given = (" the analysed trials give" if unanalysed else
                 " the assessed trials give" if unassessed else "")
        return (f"the operating speed {_rpm(v_op)}{_as_driven(v_op, v_axis)} is above the "
                f"maximum permissible speed{given} {_rpm(established.speed_rpm)}")
    return None


def _pending_reason(v_op: float, permissible: SpeedBound,
                    unanalysed: Sequence[tuple[str, float]],
                    unassessed: Sequence[tuple[str, float]]) -> str:
    """Why v_op [rpm] cannot be validated while the trials listed but not analysed, or not
    assessed, are pending: they might have failed, and cap the permissible speed below v_op
    (or leave none)."""
    capped = (f"the region is provisionally {permissible_words(permissible)}, below the "
              "operating speed" if permissible.speed_rpm is not None else
              "no permissible speed is given for now")
    why = []
    if unanalysed:
        names = sorted(name for name, _ in unanalysed)
        why.append(f"{', '.join(names)} {'is' if len(names) == 1 else 'are'} listed in "
                   "campaign.toml [trials] but not analysed (absent or rejected)")
    if unassessed:
        names = sorted(name for name, _ in unassessed)
        why.append(f"{', '.join(names)} {'is' if len(names) == 1 else 'are'} not assessed "
                   "(a check could not be made)")
    todo = ("run the missing trials" if not unassessed else "repeat the trials not assessed"
            if not unanalysed else "run the missing trials and repeat those not assessed")
    return (f"the operating speed {_rpm(v_op)} cannot be validated: {' and '.join(why)} and "
            f"might have failed, so {capped}; {todo}")


def _confirmation(v_op: float, v_axis: float, permissible: SpeedBound,
                  trials: Sequence[TrialResult], confirming: Sequence[TrialResult],
                  at_speed: Sequence[TrialResult]) -> tuple[RegionVerdict, str]:
    """PASS when v_op [rpm] (``v_axis`` [rpm] as driven) is at or below the permissible speed
    and confirmed: trials at v_op, every one assessed and passing, within the tested speeds.
    CHARACTERISED, and why, otherwise (no permissible speed, no assessed trial at v_op, one of
    them not assessed, or v_op above the highest assessed tested speed)."""
    if permissible.speed_rpm is None:
        return CHARACTERISED_REGION, (
            f"the operating speed {_rpm(v_op)} cannot be validated: "
            f"{permissible_words(permissible)}")
    as_driven = _as_driven(v_op, v_axis)
    passed = [t for t in at_speed if t.verdict == PASS]
    if not passed:
        lower = (f" (the {len(confirming)} trials below it do not confirm it)"
                 if confirming else "")
        return CHARACTERISED_REGION, (
            f"the operating speed {_rpm(v_op)}{as_driven} is at or below the maximum permissible "
            f"speed {_rpm(permissible.speed_rpm)}, but no assessed trial at the operating speed "
            f"confirms it{lower}: test at the operating speed")
    unmade = [t for t in at_speed if t.verdict != PASS]
    if unmade:
        return CHARACTERISED_REGION, (
            f"the operating speed {_rpm(v_op)} is at or below the maximum permissible speed "
            f"{_rpm(permissible.speed_rpm)}, but {len(unmade)} of the {len(at_speed)} "
            f"confirmation trials at it are not assessed ({', '.join(t.trial_id for t in unmade)})"
            f": a check could not be made, so they might have failed; repeat them")
    # The permissible speed above the highest assessed tested speed rests on the fit's
    # extrapolation ("confirm by a test at this speed"): an operating speed there is no more
    # confirmed than one below every tested speed.
    tested = max((t.speed_rpm for t in trials if t.verdict != NOT_ASSESSED), default=None)
    if tested is not None and v_op > tested:
        return CHARACTERISED_REGION, (
            f"the operating speed {_rpm(v_op)} is at or below the maximum permissible speed "
            f"{_rpm(permissible.speed_rpm)}, but above the highest assessed tested speed "
            f"{_rpm(tested)}: the fit is extrapolated there and no trial confirms it; test at "
            f"or above the operating speed")
    return PASS, (f"the operating speed {_rpm(v_op)}{as_driven} is at or below the maximum "
                  f"permissible speed {_rpm(permissible.speed_rpm)} and all {len(passed)} "
                  f"trials at it pass")
