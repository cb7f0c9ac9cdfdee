"""A body region's verdict about the application's operating speed (issue 16).

Characterisation finds the permissible speed: a campaign that brackets a limit has trials above
it by design. Validation asks whether the application, at the speed it will run, passes. So:

- with an operating speed v_op [rpm], the region is PASS only when v_op is at or below the
  region's permissible speed (the tolerance bound's speed, issue 9) **and** every trial at or
  below v_op (the confirmation trials) passes; FAIL when a trial at or below v_op fails, or when
  v_op is above the permissible speed (the reason names both speeds). Trials above v_op are
  characterisation: shown and marked, they do not fail the verdict;
- PASS also needs at least one assessed trial at or below v_op: a speed no trial confirms is
  CHARACTERISED, not PASS (the campaign is INCOMPLETE, :data:`OPERATING_SPEED_NOT_CONFIRMED`);
- without an operating speed, or without a permissible speed to compare it with, the region is
  CHARACTERISED ("permissible up to X rpm"): neither PASS nor FAIL.

Examples
--------
>>> from iso15066_report.record import SpeedBound
>>> operating_verdict([], SpeedBound("bounded", 5000.0), None, "FAIL", "")[0]
'CHARACTERISED'
"""

from __future__ import annotations

from typing import Sequence

from ..record import FAIL, NOT_ASSESSED, PASS, RegionVerdict, SpeedBound, TrialResult, Verdict

#: Blocker kind: an operating speed is given, but no assessed trial at or below it confirms it.
OPERATING_SPEED_NOT_CONFIRMED = "operating_speed_not_confirmed"
CHARACTERISED_REGION: RegionVerdict = "CHARACTERISED"


def _rpm(value: float) -> str:
    return f"{value:.0f} rpm"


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
        return "no transient contact permissible (the bound exceeds the limit at 0 rpm)"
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
    confirming = [t for t in trials if t.speed_rpm <= v_op]
    above = tuple(t.trial_id for t in trials if t.speed_rpm > v_op)
    marked = (f"; {len(above)} trials above it are characterisation, not failing the verdict"
              if above else "")
    failing = [t for t in confirming if t.verdict == FAIL]
    if failing:
        worst = min(failing, key=lambda t: t.margin)
        return FAIL, (f"{len(failing)} of {len(confirming)} trials at or below the operating "
                      f"speed {_rpm(v_op)} exceed a limit (worst: {worst.trial_id} at "
                      f"{_rpm(worst.speed_rpm)}){marked}"), above
    established = present if unanalysed and present is not None else permissible
    if established.speed_rpm is not None and v_op > established.speed_rpm:
        given = " the analysed trials give" if unanalysed else ""
        return FAIL, (f"the operating speed {_rpm(v_op)} is above the maximum permissible "
                      f"speed{given} {_rpm(established.speed_rpm)}{marked}"), above
    if unanalysed and (permissible.speed_rpm is None or v_op > permissible.speed_rpm):
        names = sorted(name for name, _ in unanalysed)
        capped = (f"the region is provisionally {up_to}, below the operating speed"
                  if permissible.speed_rpm is not None else
                  "no permissible speed is given for now")
        return CHARACTERISED_REGION, (
            f"the operating speed {_rpm(v_op)} cannot be validated: {', '.join(names)} "
            f"{'is' if len(names) == 1 else 'are'} listed in campaign.toml [trials] but not "
            f"analysed (absent or rejected) and might have failed, so {capped}; run the missing "
            f"trials{marked}"), above
    if permissible.speed_rpm is None:
        return CHARACTERISED_REGION, (
            f"the operating speed {_rpm(v_op)} cannot be validated: {up_to}{marked}"), above
    passed = [t for t in confirming if t.verdict == PASS]
    if not passed:
        return CHARACTERISED_REGION, (
            f"the operating speed {_rpm(v_op)} is at or below the maximum permissible speed "
            f"{_rpm(permissible.speed_rpm)}, but no assessed trial at or below it confirms it: "
            f"test at the operating speed{marked}"), above
    # The permissible speed above the highest assessed tested speed rests on the fit's
    # extrapolation ("confirm by a test at this speed"): an operating speed there is no more
    # confirmed than one below every tested speed.
    tested = max((t.speed_rpm for t in trials if t.verdict != NOT_ASSESSED), default=None)
    if tested is not None and v_op > tested:
        return CHARACTERISED_REGION, (
            f"the operating speed {_rpm(v_op)} is at or below the maximum permissible speed "
            f"{_rpm(permissible.speed_rpm)}, but above the highest assessed tested speed "
            f"{_rpm(tested)}: the fit is extrapolated there and no trial confirms it; test at "
            f"or above the operating speed{marked}"), above
    unmade = len(confirming) - len(passed)
    note = f"; {unmade} of them not assessed (a check could not be made)" if unmade else ""
    return PASS, (f"the operating speed {_rpm(v_op)} is at or below the maximum permissible "
                  f"speed {_rpm(permissible.speed_rpm)} and all {len(passed)} assessed trials at "
                  f"or below it pass{note}{marked}"), above
