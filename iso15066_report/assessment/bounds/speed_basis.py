"""Which fit the maximum permissible speed of a body region stands on, and why.

The choice is conservative: both straight lines are fitted (with intercept and through the
origin, Eq. 27), no pre-test picks the less conservative one, and the speed is the lower of the
two models' tolerance speeds among the models the lack-of-fit test does not reject. A model the
test cannot be run on (no repeated speed) is kept: keeping more candidates can only lower the
minimum. When both models fail lack of fit, no straight line describes the data and the speed
is "not determined": the report says so instead of printing a number from a wrong model.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Sequence

from ..record import (EXTRAPOLATED, FAIL, NOT_DETERMINED_BASIS, REFUTED_BY_FAILING_TRIALS,
                      ForceSpeedFit, ModelName, ModelReason, SpeedBound, SpeedReason,
                      TrialResult)
from .tested_cap import axis_speed, cap_at_tested_speed
from ...defaults import DEFAULT_CONFIDENCE, DEFAULT_COVERAGE

def _order(bound: SpeedBound) -> float:
    """Sort key of a speed for the conservative choice: the number, infinity for a bound that
    never reaches the limit ("not bounded")."""
    return bound.speed_rpm if bound.speed_rpm is not None else math.inf


def choose_model(intercept_fit: ForceSpeedFit,
                 origin_fit: ForceSpeedFit) -> tuple[ModelName, SpeedBound, ModelReason]:
    """The model the region's permissible speed comes from, that speed, and why (a
    :class:`~iso15066_report.assessment.record.ModelReason`; the report words it from the fits).

    The models are nested: F = b1 x is F = b0 + b1 x with b0 = 0. When the general line (with
    intercept) fails the lack-of-fit test, no straight line describes the data and the
    restricted one cannot either (its F statistic spreads the same misfit over two more
    degrees of freedom, so it can pass where the general line fails: in simulation 0.3-4.3 %
    of such campaigns, non-conservative in most of them): the speed is "not determined",
    whatever the origin line gives. Otherwise, conservative: of the models
    not contradicted by the test (failed: left out; not testable: kept), the one whose
    tolerance speed is lower (a bound that never reaches the limit counts as infinite).
    """
    fits = [f for f in (intercept_fit, origin_fit) if f.status == "fitted"]
    if not fits:
        return "origin", origin_fit.tolerance_speed, ModelReason("too_few_speeds_for_fit",
                                                                 model="origin")
    general_fails = (intercept_fit.status == "fitted" and intercept_fit.lack_of_fit is not None
                     and intercept_fit.lack_of_fit.passed is False)
    candidates = [] if general_fails else [
        f for f in fits if f.lack_of_fit is None or f.lack_of_fit.passed is not False]
    if not candidates:
        lower = min(fits, key=lambda f: _order(f.tolerance_speed))
        lof = intercept_fit.lack_of_fit
        why = SpeedReason("lack_of_fit_failed", alpha=lower.alpha,
                          p_value=lof.p_value if lof else None)
        return lower.model, SpeedBound("not determined", None, (why,),
                                       basis=NOT_DETERMINED_BASIS), ModelReason(
            "no_line_fits", model=lower.model)
    chosen = min(candidates, key=lambda f: _order(f.tolerance_speed))
    if len(candidates) == 2:
        return chosen.model, chosen.tolerance_speed, ModelReason("lower_of_two_models",
                                                                 model=chosen.model)
    left_out = next(f for f in fits if f not in candidates)
    return chosen.model, chosen.tolerance_speed, ModelReason(
        "only_model_not_contradicted", model=chosen.model, left_out=left_out.model)


def cap_at_failing_trials(permissible: SpeedBound, trials: Sequence[TrialResult],
                          limit: float, coverage: float = DEFAULT_COVERAGE,
                          confidence: float = DEFAULT_CONFIDENCE) -> SpeedBound:
    """The permissible speed no higher than the data allows: never at or above a tested speed
    where an assessed trial fails.

    A trial can fail below the lines' bound: on the quasi-static force, on pressure, or on a
    re-impact at a tested speed. Then the line's number is not supported by the data: the
    permissible speed becomes the highest tested speed below the lowest failing one where every
    trial passes and the one-sample tolerance bound of the highest peaks is at or under
    ``limit`` [N] (:func:`~.tested_cap.cap_at_tested_speed`), or "not
    determined" when there is none. Conservative; a ``"failing_trial_cap"`` reason says why.

    Examples
    --------
    Only a row's ``speed_rpm``, ``verdict``, ``margin``, ``trial_id`` and ``peak_force`` are
    read:

    >>> from types import SimpleNamespace
    >>> def row(speed, verdict, force=100.0):
    ...     return SimpleNamespace(speed_rpm=speed, verdict=verdict, margin=-1.0,
    ...                            trial_id=f"skull_{speed:g}", peak_force=force)
    >>> rows = [row(300.0, "PASS", 90.0), row(300.0, "PASS", 91.0), row(420.0, "PASS", 110.0),
    ...         row(420.0, "PASS", 111.0), row(500.0, "FAIL", 140.0)]
    >>> capped = cap_at_failing_trials(SpeedBound("bounded", 631.0), rows, 125.0)
    >>> capped.status, capped.speed_rpm, capped.basis
    ('bounded', 420.0, 'capped_at_tested_speed')
    >>> cap_at_failing_trials(SpeedBound("bounded", 631.0),
    ...     [row(500.0, "FAIL"), row(700.0, "FAIL")], 125.0).status
    'not determined'
    >>> cap_at_failing_trials(SpeedBound("bounded", 450.0), [row(500.0, "FAIL")], 125.0).speed_rpm
    450.0
    """
    lowest_fail = refuting_failure_speed(permissible, trials)
    if lowest_fail is None or permissible.speed_rpm is None:
        return permissible
    failing = [t for t in trials if t.verdict == FAIL]
    worst = min((t for t in failing if t.speed_rpm == lowest_fail), key=lambda t: t.margin)
    cap = cap_at_tested_speed(lowest_fail, trials, limit, coverage, confidence,
                           reason="failing_trial")
    cap = dataclasses.replace(cap, response=permissible.response)
    why = SpeedReason("failing_trial_cap", speed_rpm=lowest_fail, names=(worst.trial_id,),
                      line_speed_rpm=permissible.speed_rpm, cap=cap)
    return dataclasses.replace(cap, reasons=(why,))


def cap_at_missing_trials(permissible: SpeedBound, trials: Sequence[TrialResult],
                          missing: Sequence[tuple[str, float]], limit: float = math.inf,
                          coverage: float = DEFAULT_COVERAGE,
                          confidence: float = DEFAULT_CONFIDENCE) -> SpeedBound:
    """The permissible speed when trials listed in campaign.toml ``[trials]`` were not analysed
    (the file absent or rejected): ``missing`` holds their (file, speed [rpm]).

    A trial that was not analysed might have failed. It is treated as a failing trial is by
    :func:`cap_at_failing_trials`: when the lowest missing speed v_m lies at or below the
    speed, the speed is capped at the highest tested speed below v_m where every assessed
    trial passes and the one-sample tolerance bound of the highest peaks is at or under
    ``limit`` [N] (at those speeds every listed trial is present), or "not determined" when
    there is none. Below v_m the speed is not capped (a failure there would not refute it),
    but the fit stands on fewer trials than listed. Either way the result is marked
    :attr:`~SpeedBound.provisional`: a ``"missing_trial_cap"`` or ``"missing_trials"`` reason
    names the files and the speed the trials present give (which running them may give back,
    when they pass).

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> rows = [SimpleNamespace(speed_rpm=s, verdict="PASS", peak_force=f)
    ...         for s, f in ((300.0, 80.0), (300.0, 81.0), (400.0, 100.0), (400.0, 102.0))]
    >>> capped = cap_at_missing_trials(SpeedBound("bounded", 400.0), rows, [("r2.mcap", 400.0)])
    >>> capped.speed_rpm, capped.provisional
    (300.0, True)
    >>> cap_at_missing_trials(SpeedBound("bounded", 350.0), rows, [("r.mcap", 500.0)]).speed_rpm
    350.0
    >>> cap_at_missing_trials(SpeedBound("bounded", 400.0), rows, [("r.mcap", 300.0)]).status
    'not determined'
    >>> cap_at_missing_trials(SpeedBound("bounded", 400.0), rows, []).provisional
    False
    """
    if not missing:
        return permissible
    names = tuple(sorted(name for name, _ in missing))
    lowest = min(speed for _, speed in missing)
    at_lowest = tuple(sorted(name for name, speed in missing if speed == lowest))
    if permissible.speed_rpm is None or permissible.speed_rpm < lowest:
        return provisional(permissible, SpeedReason(
            "missing_trials", names=names, line_speed_rpm=permissible.speed_rpm,
            status="" if permissible.speed_rpm is not None else permissible.status))
    cap = cap_at_tested_speed(lowest, trials, limit, coverage, confidence, reason="missing_trial")
    cap = dataclasses.replace(cap, response=permissible.response, provisional=True)
    why = SpeedReason("missing_trial_cap", speed_rpm=lowest, names=names,
                      names_at_speed=at_lowest, line_speed_rpm=permissible.speed_rpm, cap=cap)
    # after why the trials present give that speed (e.g. failing trials' cap)
    return dataclasses.replace(cap, reasons=(*permissible.reasons, why))


def provisional(bound: SpeedBound, why: SpeedReason) -> SpeedBound:
    """``bound`` marked :attr:`~SpeedBound.provisional`, ``why`` added to its reasons (once).

    >>> b = provisional(SpeedBound("bounded", 3408.0), SpeedReason("pressure_not_assessed"))
    >>> b.provisional, b.speed_rpm, [r.code for r in b.reasons]
    (True, 3408.0, ['pressure_not_assessed'])
    >>> len(provisional(b, SpeedReason("pressure_not_assessed")).reasons)
    1
    """
    reasons = bound.reasons if why in bound.reasons else (*bound.reasons, why)
    return dataclasses.replace(bound, reasons=reasons, provisional=True)


def lowest_failing_speed(trials: Sequence[TrialResult]) -> float | None:
    """[rpm] the lowest tested speed at which an assessed trial fails, or None.

    >>> from types import SimpleNamespace
    >>> lowest_failing_speed([SimpleNamespace(speed_rpm=s, verdict=v) for s, v in
    ...                       ((300.0, "PASS"), (700.0, "FAIL"), (500.0, "FAIL"))])
    500.0
    """
    failing = [t.speed_rpm for t in trials if t.verdict == FAIL]
    return float(min(failing)) if failing else None


def refuting_failure_speed(permissible: SpeedBound,
                           trials: Sequence[TrialResult]) -> float | None:
    """[rpm] the lowest tested speed where a trial fails, when it lies at or below the
    ``permissible`` (tolerance) bound: the data refute the first-impact fit there (a re-impact,
    the quasi-static force or the pressure fails first). None when no trial fails or every
    failure lies above the bound (the fit explains it).

    >>> from types import SimpleNamespace
    >>> rows = [SimpleNamespace(speed_rpm=s, verdict=v) for s, v in ((400.0, "PASS"),
    ...                                                              (500.0, "FAIL"))]
    >>> refuting_failure_speed(SpeedBound("bounded", 645.0), rows)
    500.0
    >>> refuting_failure_speed(SpeedBound("bounded", 450.0), rows) is None
    True
    """
    lowest = lowest_failing_speed(trials)
    if lowest is None or permissible.speed_rpm is None:
        return None
    # compared on the fit's axis: a failing trial driven below its commanded speed refutes a
    # line speed between the two
    driven = min([lowest, *(axis_speed(t) for t in trials
                            if t.verdict == FAIL and t.speed_rpm == lowest)])
    if permissible.speed_rpm < driven:
        return None
    return lowest


def mark_unsupported(bound: SpeedBound, failing_rpm: float | None,
                     region_name: str = "") -> SpeedBound:
    """``bound`` marked :attr:`~SpeedBound.unsupported` when it lies at or above
    ``failing_rpm`` [rpm], the lowest tested speed where a trial fails.

    A point estimate or prediction bound of the first-impact fit can lie above a tested speed
    where trials already fail (on a re-impact, the quasi-static force or pressure): printed
    bare with "confirm by a test at this speed" it would invite a test the data have already
    failed. A ``"refuted_by_failing_trials"`` reason says why it is not supported (an
    ``"extrapolated"`` one, which would ask for that test, is dropped); the number stays (it is
    the fit's).

    >>> b = mark_unsupported(SpeedBound("bounded", 673.0, (SpeedReason(
    ...     "extrapolated", speed_rpm=500.0, side="above"),), extrapolated=True), 500.0, "Skull")
    >>> b.unsupported, [(r.code, r.speed_rpm, r.region) for r in b.reasons]
    (True, [('refuted_by_failing_trials', 500.0, 'Skull')])
    >>> mark_unsupported(SpeedBound("bounded", 450.0), 500.0).unsupported
    False
    """
    if (bound.unsupported or failing_rpm is None or bound.speed_rpm is None
            or bound.speed_rpm < failing_rpm):
        return bound
    why = SpeedReason(REFUTED_BY_FAILING_TRIALS, speed_rpm=failing_rpm, region=region_name)
    # An "extrapolated: confirm by a test" reason would contradict it: dropped.
    kept = tuple(r for r in bound.reasons if r.code != EXTRAPOLATED)
    return dataclasses.replace(bound, reasons=(*kept, why), unsupported=True)
