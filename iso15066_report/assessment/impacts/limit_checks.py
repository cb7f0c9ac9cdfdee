"""One value against one limit: the check names, the decision rules of ILAC-G8:2019 (guarded
acceptance: the device's expanded uncertainty U is a guard band; "not proven" counts as FAIL),
force and pressure checks of a contact against its Table A.2 location, how verdicts combine,
which limit a region is judged at (head regions: quasi-static by default) and the limit the
permissible speed is derived against under guarded acceptance (L - U).

Examples
--------
>>> c = force_check("transient force", 180.0, 220.0)
>>> c.verdict, c.margin, round(c.margin_percent, 2)
('PASS', 40.0, 18.18)
"""

from __future__ import annotations

import dataclasses
from typing import Callable, Literal, Sequence

from ...defaults import HEAD_TRANSIENT_LIMIT
from ..record import (DeviceInfo, FAIL, NOT_ASSESSED, PASS, Check, CheckReason, ModelReason,
                      Verdict)
from ...core.standard.iso import BodyArea, BodyRegion


TRANSIENT_FORCE = "transient force"
QUASI_STATIC_FORCE = "quasi-static force"
TRANSIENT_PRESSURE = "transient pressure"
QUASI_STATIC_PRESSURE = "quasi-static pressure"


GUARDED = "guarded acceptance"
SIMPLE = "simple acceptance"
#: Decision rules of ILAC-G8:2019 the package applies (``[analysis] decision_rule``).
DECISION_RULES = (GUARDED, SIMPLE)


def force_check(name: str, value: float | None, limit: float, unit: str = "N",
                reasons: tuple[CheckReason, ...] = (), *, uncertainty: float = 0.0,
                rule: str = SIMPLE) -> Check:
    """A limit check under a decision rule of ILAC-G8:2019; margin in ``unit`` and %.

    - simple acceptance: PASS when ``value <= limit``; margin ``limit - value``;
    - guarded acceptance (guard band U, the expanded uncertainty with k = 2): PASS when
      ``value + U <= limit``, FAIL when ``value - U > limit``, and in between "not proven",
      treated as FAIL (the measurement cannot show conformity); margin ``limit - (value + U)``.

    ``value`` None (nothing to measure, e.g. contact ended before 0.5 s) passes with no margin
    and the ``reasons`` as the reason. A check "not proven" without other reasons gets the
    ``"not_proven"`` one.

    >>> c = force_check("transient force", 210.0, 220.0, uncertainty=15.0, rule=GUARDED)
    >>> c.verdict, c.decision, c.margin, [r.code for r in c.reasons]
    ('FAIL', 'not proven', -5.0, ['not_proven'])
    >>> force_check("transient force", 210.0, 220.0, uncertainty=15.0).verdict
    'PASS'
    """
    if rule not in DECISION_RULES:
        raise ValueError(f"unknown decision rule {rule!r}; known: {', '.join(DECISION_RULES)}")
    if uncertainty < 0 or uncertainty != uncertainty:
        raise ValueError(f"expanded uncertainty must be >= 0, got {uncertainty}")
    u = float(uncertainty) if uncertainty else None
    if value is None:
        return Check(name, PASS, None, limit, unit, None, None, reasons, u)
    guard = float(uncertainty) if rule == GUARDED else 0.0
    margin = limit - (value + guard)
    if value - guard > limit:
        verdict, decision = FAIL, "nonconforming"
    elif value + guard <= limit:
        verdict, decision = PASS, "conforming"
    else:  # limit - U < value <= limit + U under guarded acceptance
        verdict, decision = FAIL, "not proven"
        reasons = reasons or (CheckReason("not_proven", uncertainty=float(uncertainty),
                                          unit=unit),)
    return Check(name, verdict, float(value), float(limit), unit, float(margin),
                 100.0 * margin / limit, reasons, u, decision)


def not_assessed_check(name: str, limit: float | None, unit: str,
                       reasons: tuple[CheckReason, ...]) -> Check:
    """A check that could not be made (``reasons`` say why)."""
    return Check(name, NOT_ASSESSED, None, limit, unit, None, None, reasons)


def resolve_location(region: BodyRegion, location: int | str | None
                     ) -> tuple[BodyArea, Literal["named", "most_conservative"]]:
    """The Table A.2 location a trial is judged at, and why: ``"named"`` or
    ``"most_conservative"``.

    A trial that names its location (number or name) gets it; without one, the region's most
    conservative location (lowest pressure limit) is used and the report says so.

    >>> from iso15066_report.core.standard.iso import body_region
    >>> area, why = resolve_location(body_region("chest"), None)
    >>> area.name, why
    ('Sternum', 'most_conservative')
    """
    if location is None:
        return region.most_conservative_area(), "most_conservative"
    return region.area(location), "named"


NO_PRESSURE = (CheckReason("no_pressure_input"),)
#: The quasi-static check's reason when the contact lasted less than 0.5 s.
CONTACT_ENDED = (CheckReason("contact_ended"),)


def _no_uncertainty(value: float) -> float:
    return 0.0


def pressure_checks(area: BodyArea, peak_pressure: float | None,
                    quasi_static_pressure: float | None, *,
                    source: tuple[CheckReason, ...] = (),
                    quasi_static_reasons: tuple[CheckReason, ...] = (),
                    quasi_static_measured: bool = True,
                    uncertainty: Callable[[float], float] = _no_uncertainty,
                    rule: str = SIMPLE) -> tuple[Check, Check]:
    """Transient and quasi-static pressure checks [Pa] at one Table A.2 location.

    Parameters
    ----------
    area : BodyArea
        The location (its quasi-static and transient pressure limits).
    peak_pressure : float or None
        [Pa] the trial's peak pressure; None when the trial has no pressure input: both
        checks are NOT ASSESSED (never a pass).
    quasi_static_pressure : float or None
        [Pa] pressure more than 0.5 s after onset; None when the contact ended sooner.
    source : tuple of CheckReason
        Where the pressure comes from (the checks' reasons).
    quasi_static_reasons : tuple of CheckReason
        Why the quasi-static pressure is not measured (with ``quasi_static_measured`` False).
    quasi_static_measured : bool
        False when the force record ends in contact before 0.5 s: the quasi-static check is
        NOT ASSESSED.
    uncertainty : callable
        [Pa] -> [Pa] expanded uncertainty U (k = 2) of a pressure reading.
    rule : str
        Decision rule (see :func:`force_check`).

    >>> from iso15066_report.core.standard.iso import body_region
    >>> sternum = body_region("chest").area(8)
    >>> area = (CheckReason("force_over_contact_area"),)
    >>> t, q = pressure_checks(sternum, 2.0e6, None, source=area)
    >>> t.verdict, t.limit, t.reasons == area, q.verdict, [r.code for r in q.reasons]
    ('PASS', 2400000.0, True, 'PASS', ['contact_ended'])
    >>> pressure_checks(sternum, None, None)[0].verdict
    'NOT ASSESSED'
    """
    if peak_pressure is None:
        return (not_assessed_check(TRANSIENT_PRESSURE, area.transient_pressure_limit, "Pa",
                                   NO_PRESSURE),
                not_assessed_check(QUASI_STATIC_PRESSURE, area.quasi_static_pressure_limit, "Pa",
                                   NO_PRESSURE))
    transient = force_check(TRANSIENT_PRESSURE, peak_pressure, area.transient_pressure_limit,
                            "Pa", source, uncertainty=uncertainty(peak_pressure), rule=rule)
    if quasi_static_pressure is None and not quasi_static_measured:
        quasi = not_assessed_check(QUASI_STATIC_PRESSURE, area.quasi_static_pressure_limit, "Pa",
                                   quasi_static_reasons)
    elif quasi_static_pressure is None:
        quasi = force_check(QUASI_STATIC_PRESSURE, None, area.quasi_static_pressure_limit, "Pa",
                            CONTACT_ENDED)
    else:
        quasi = force_check(QUASI_STATIC_PRESSURE, quasi_static_pressure,
                            area.quasi_static_pressure_limit, "Pa", source,
                            uncertainty=uncertainty(quasi_static_pressure), rule=rule)
    return transient, quasi


def combine(verdicts: Sequence[Verdict]) -> Verdict:
    """FAIL if any FAIL; PASS if any PASS (and none FAIL); NOT ASSESSED otherwise.

    >>> combine(["PASS", "NOT ASSESSED"]), combine(["PASS", "FAIL"]), combine([])
    ('PASS', 'FAIL', 'NOT ASSESSED')
    """
    if FAIL in verdicts:
        return FAIL
    if PASS in verdicts:
        return PASS
    return NOT_ASSESSED


def combine_checks(verdicts: Sequence[Verdict]) -> Verdict:
    """The verdict of one impact from its checks, or of one trial from its impacts: FAIL if any
    FAIL, PASS only when every one is PASS, NOT ASSESSED otherwise (a check that could not be
    made is never counted as a pass; compare :func:`combine`, for regions, where trials without
    an impact are left out).

    >>> combine_checks(["PASS", "NOT ASSESSED"]), combine_checks(["NOT ASSESSED", "FAIL"])
    ('NOT ASSESSED', 'FAIL')
    >>> combine_checks(["PASS", "PASS"]), combine_checks([])
    ('PASS', 'NOT ASSESSED')
    """
    if FAIL in verdicts:
        return FAIL
    if verdicts and all(v == PASS for v in verdicts):
        return PASS
    return NOT_ASSESSED


def worst_check(checks: Sequence[Check], name: str, limit: float | None, unit: str) -> Check:
    """The check with the smallest margin (a FAIL first), else a NOT ASSESSED one (a check that
    could not be made is worse than any pass), else a None-valued one when all are None."""
    valued = [c for c in checks if c.value is not None]
    worst = (min(valued, key=lambda c: c.margin if c.margin is not None else float("inf"))
             if valued else None)
    if worst is not None and worst.verdict == FAIL:
        return worst
    unmade = [c for c in checks if c.verdict == NOT_ASSESSED]
    if unmade:
        return unmade[0]
    if worst is not None:
        return worst
    if checks:
        return checks[0]
    return not_assessed_check(name, limit, unit, (CheckReason("no_impact"),))


HEAD_LIMITS = ("quasi-static", "transient")


def judged_area(region: BodyRegion, area: BodyArea,
                head_transient_limit: str = HEAD_TRANSIENT_LIMIT
                ) -> tuple[BodyArea, tuple[CheckReason, ...]]:
    """The location whose limits a trial's checks use, and the reason when they differ from
    Table A.2 (``"head_quasi_static_limit"``; none otherwise).

    For the regions where ISO/TS 15066 does not permit transient contact (skull and forehead,
    face) under the default ``head_transient_limit = "quasi-static"``, a contact is judged
    against the quasi-static force and pressure limits (no transient multiplier): the same limit
    the region's permissible speed is derived against (:func:`speed_force_limit`), so no trial
    passes at a force the permissible speed would not allow. Conservative; the reason says so.

    >>> from iso15066_report.core.standard.iso import body_region
    >>> skull = body_region("skull")
    >>> area, reasons = judged_area(skull, skull.areas[0])
    >>> area.transient_force_limit, area.transient_pressure_limit == area.quasi_static_pressure_limit
    (130.0, True)
    >>> judged_area(skull, skull.areas[0], "transient")[0].transient_force_limit
    260.0
    >>> chest = body_region("chest")
    >>> judged_area(chest, chest.areas[0])[0].transient_force_limit, judged_area(chest, chest.areas[0])[1]
    (280.0, ())
    """
    if head_transient_limit not in HEAD_LIMITS:
        raise ValueError(f"head_transient_limit must be one of {HEAD_LIMITS}, got "
                         f"{head_transient_limit!r}")
    if not (region.transient_contact_advised_against and head_transient_limit == "quasi-static"):
        return area, ()
    judged = dataclasses.replace(area, transient_force_limit=area.quasi_static_force_limit,
                                 transient_pressure_limit=area.quasi_static_pressure_limit)
    return judged, (CheckReason("head_quasi_static_limit"),)


def speed_force_limit(region: BodyRegion, head_transient_limit: str = HEAD_TRANSIENT_LIMIT
                      ) -> tuple[float, str]:
    """[N] the force limit a region's permissible speed is derived against, and its basis.

    The transient limit, except for the regions where ISO/TS 15066 does not permit transient
    contact (skull and forehead, face): there the quasi-static limit by default
    (``[analysis] head_transient_limit = "quasi-static"``), the transient one only when asked.

    >>> from iso15066_report.core.standard.iso import body_region
    >>> speed_force_limit(body_region("skull")), speed_force_limit(body_region("chest"))
    ((130.0, 'quasi-static'), (280.0, 'transient'))
    >>> speed_force_limit(body_region("face"), "transient")
    (130.0, 'transient')
    """
    if head_transient_limit not in HEAD_LIMITS:
        raise ValueError(f"head_transient_limit must be one of {HEAD_LIMITS}, got "
                         f"{head_transient_limit!r}")
    if region.transient_contact_advised_against and head_transient_limit == "quasi-static":
        return region.quasi_static_force_limit, "quasi-static"
    return region.transient_force_limit, "transient"


def guarded_speed_limit(limit: float, device: "DeviceInfo",
                        rule: str) -> tuple[float, ModelReason | None]:
    """[N] the force a permissible speed is derived against under the decision rule, and the
    ``"guarded_acceptance"`` reason saying so (None when it is ``limit`` itself).

    Under guarded acceptance (ILAC-G8:2019) a reading F conforms only when F + U(F) <= L, so a
    speed whose upper bound reaches L itself would give readings that are "not proven" (FAIL):
    the bound must reach the largest conforming reading instead, L - U for an absolute U and
    L / (1 + p / 100) for U = p % of the reading (the conservative side). Simple acceptance
    and a device without U keep ``limit``.

    >>> from iso15066_report.assessment.record import DeviceInfo
    >>> guarded_speed_limit(280.0, DeviceInfo(force_uncertainty_N=5.0), GUARDED)[0]
    275.0
    >>> round(guarded_speed_limit(220.0, DeviceInfo(force_uncertainty_percent=10.0), GUARDED)[0], 3)
    200.0
    >>> guarded_speed_limit(280.0, DeviceInfo(force_uncertainty_N=5.0), SIMPLE)
    (280.0, None)
    """
    if rule != GUARDED:
        return limit, None
    absolute = percent = None
    if device.force_uncertainty_N is not None and device.force_uncertainty_N > 0:
        guarded = limit - device.force_uncertainty_N
        absolute = device.force_uncertainty_N
    elif device.force_uncertainty_percent is not None and device.force_uncertainty_percent > 0:
        guarded = limit / (1.0 + device.force_uncertainty_percent / 100.0)
        percent = device.force_uncertainty_percent
    else:
        return limit, None
    guarded = max(guarded, 0.0)
    return guarded, ModelReason("guarded_acceptance", force=guarded, limit=limit,
                                uncertainty=absolute, uncertainty_percent=percent)
