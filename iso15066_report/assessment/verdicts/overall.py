"""The campaign's verdict: the maximum permissible speed (the minimum over the assessed regions,
with the point-estimate minimum beside it), every reason the campaign is not a plain PASS as a
:class:`~iso15066_report.assessment.record.Blocker` (rejected input, missing trial, speed not determined,
no operating speed, ...), and :func:`overall_verdict` from region verdicts and blockers.
"""

from __future__ import annotations

from typing import Sequence

from ...core.actuator.model import ActuatorParams
from ..record import (
    ActuatorAssessment, CHARACTERISED, FAIL, INCOMPLETE, Blocker, NOT_ASSESSED, NOT_PERMISSIBLE, PASS,
    EXTRAPOLATED, REFUTED_BY_FAILING_TRIALS, OverallResult, OverallVerdict,
    RegionResult, RejectedInput, SpeedBound, SpeedReason, TrialResult, Verdict,
)
from ...core.standard import speed_axis
from ...core.standard.iso import BODY_REGIONS, RAD_PER_S_PER_RPM
from .operating import CHARACTERISED_REGION, OPERATING_SPEED_NOT_CONFIRMED
from ..bounds.provisional import label_maximum
from ..bounds.regression import extrapolation_reason


def _minimum(regions: Sequence[RegionResult], attribute: str
             ) -> tuple[float | None, str | None]:
    best: tuple[float | None, str | None] = (None, None)
    for region in regions:
        bound: SpeedBound = getattr(region, attribute)
        if bound.speed_rpm is not None and (best[0] is None or bound.speed_rpm < best[0]):
            best = (bound.speed_rpm, region.key)
    return best


def _extrapolation(regions: Sequence[RegionResult], key: str | None, attribute: str,
                   trials: Sequence[TrialResult]) -> tuple[bool, tuple[SpeedReason, ...]]:
    """Whether region ``key``'s speed ``attribute`` is extrapolated, and the reason naming the
    region and the tested speed it lies beyond (from the region's assessed ``trials``; without
    them, the bound's own ``"extrapolated"`` reason, or all its reasons when it has none)."""
    region = next((r for r in regions if r.key == key), None)
    if region is None:
        return False, ()
    bound: SpeedBound = getattr(region, attribute)
    if not bound.extrapolated:
        return False, ()
    tested = [t.speed_rpm for t in trials if t.body_region == key and t.peak_measured]
    if tested and bound.speed_rpm is not None:
        reason = extrapolation_reason(bound.speed_rpm, min(tested), max(tested), region.name)
        if reason is not None:
            return True, (reason,)
    own = tuple(r for r in bound.reasons if r.code == EXTRAPOLATED)
    return True, own[:1] or bound.reasons


#: Blocker kinds that mean an input of the campaign could not be used (exit code 2).
INPUT_BLOCKERS = frozenset({"rejected_input", "missing_trial"})
#: The blocker kind of a campaign without an operating speed: characterised, not validated.
NO_OPERATING_SPEED = "no_operating_speed"


def rejected_input_blockers(rejected: Sequence[RejectedInput]) -> tuple[Blocker, ...]:
    """One ``rejected_input`` blocker per rejected file: a trial that could not be read might
    have failed, so the campaign cannot PASS.

    It names the file and carries the reader's reason.

    >>> blocker = rejected_input_blockers([RejectedInput("b.csv", "NaN in force")])[0]
    >>> blocker.files, blocker.details
    (('b.csv',), ('NaN in force',))
    """
    return tuple(Blocker("rejected_input", files=(r.path,), details=(r.reason,))
                 for r in rejected)


def missing_trial_blockers(missing: Sequence[str]) -> tuple[Blocker, ...]:
    """One ``missing_trial`` blocker per ``[trials]`` entry of campaign.toml whose file is
    absent: a listed trial that was not analysed might have failed.

    >>> missing_trial_blockers(["chest_r2.csv"])[0].files
    ('chest_r2.csv',)
    """
    return tuple(Blocker("missing_trial", files=(name,)) for name in missing)


def overall_verdict(region_verdicts: Sequence[Verdict],
                    blockers: Sequence[Blocker] = ()) -> OverallVerdict:
    """The campaign verdict from the region verdicts and the reasons it is not a plain PASS.

    NOT ASSESSED when no region is assessed; NOT PERMISSIBLE when a region is (an operating
    speed on a head contact point, :mod:`.head_contact`); FAIL when an assessed region fails;
    INCOMPLETE when
    any blocker other than the missing operating speed remains (a PASS needs every check made
    on every input); CHARACTERISED when the only blocker is the missing operating speed; PASS
    otherwise.

    >>> overall_verdict(["PASS", "NOT ASSESSED"])
    'PASS'
    >>> overall_verdict(["PASS"], [Blocker("rejected_input")])
    'INCOMPLETE'
    >>> overall_verdict(["FAIL"], [Blocker("rejected_input")])
    'FAIL'
    >>> overall_verdict(["PASS"], [Blocker(NO_OPERATING_SPEED)])
    'CHARACTERISED'
    >>> overall_verdict(["FAIL", "NOT PERMISSIBLE"])
    'NOT PERMISSIBLE'
    >>> overall_verdict(["NOT ASSESSED"]), overall_verdict([])
    ('NOT ASSESSED', 'NOT ASSESSED')
    """
    assessed = [v for v in region_verdicts if v != NOT_ASSESSED]
    if not assessed:
        return NOT_ASSESSED
    if NOT_PERMISSIBLE in assessed:
        return NOT_PERMISSIBLE
    if FAIL in assessed:
        return FAIL
    kinds = {b.kind for b in blockers}
    if kinds - {NO_OPERATING_SPEED} or INCOMPLETE in assessed:
        return INCOMPLETE
    if kinds:
        return CHARACTERISED
    return PASS


#: The blocker kind of an assessed region without a permissible speed (exit code 4).
SPEED_NOT_DETERMINED = "speed_not_determined"


def speed_not_determined_blockers(regions: Sequence[RegionResult]) -> tuple[Blocker, ...]:
    """One ``speed_not_determined`` blocker per assessed region whose permissible speed is not
    a number: the campaign's maximum cannot be signed without it.

    The blocker carries the region's name and permissible speed (``speed``): the report
    words its status and reasons.

    >>> from iso15066_report.assessment.record import SpeedBound
    >>> region = type("R", (), {"name": "Chest", "verdict": "PASS",
    ...     "campaign_kind": "characterisation",
    ...     "permissible_speed": SpeedBound("insufficient data", None)})
    >>> blocker = speed_not_determined_blockers([region])[0]
    >>> blocker.regions, blocker.speed.status
    (('Chest',), 'insufficient data')
    """
    out = []
    for region in regions:
        bound = region.permissible_speed
        if region.verdict == NOT_ASSESSED or bound.speed_rpm is not None \
                or region.campaign_kind == "validation":  # no sweep, no speed needed
            continue
        out.append(Blocker(SPEED_NOT_DETERMINED, regions=(region.name,), speed=bound))
    return tuple(out)


def operating_speed_blockers(regions: Sequence[RegionResult]) -> tuple[Blocker, ...]:
    """Why characterised regions are not validated: one ``no_operating_speed``
    blocker naming the regions without an operating speed (the campaign is CHARACTERISED, exit
    5), one ``operating_speed_not_confirmed`` per region whose operating speed no trial at or
    below it confirms (INCOMPLETE). A region without a permissible speed already has its
    ``speed_not_determined`` blocker."""
    characterised = [r for r in regions if r.verdict == CHARACTERISED_REGION]
    out = []
    unset = [r for r in characterised if r.operating_speed_rpm is None]
    if unset:
        out.append(Blocker(NO_OPERATING_SPEED, regions=tuple(r.name for r in unset),
                           speeds=tuple(r.permissible_speed for r in unset)))
    for r in characterised:
        if r.operating_speed_rpm is not None and r.permissible_speed.speed_rpm is not None:
            out.append(Blocker(OPERATING_SPEED_NOT_CONFIRMED, regions=(r.name,),
                               reason=r.verdict_reason))
    return tuple(out)


def overall_result(regions: Sequence[RegionResult], actuator: ActuatorParams,
                   trials: Sequence[TrialResult] = (),
                   blockers: Sequence[Blocker] = (),
                   region_keys: Sequence[str] = BODY_REGIONS) -> OverallResult:
    """Campaign verdict and maximum permissible speed (minimum over assessed regions).

    The maximum is the minimum of the assessed regions' permissible speeds (the tolerance
    bound's speed, :func:`~.speed_basis.choose_model`). When any assessed region has no number
    the maximum is "not determined": no region silently drops out of it (the noisiest region
    could otherwise raise the headline), those regions are named in
    ``regions_without_bound`` and each adds a ``speed_not_determined`` blocker (INCOMPLETE,
    exit code 4). Load speed is motor speed / i; contact speed is ``l * load speed`` [m/s].
    The maximum is marked provisional when a region's speed is or the campaign is INCOMPLETE
    (:func:`~.provisional.label_maximum`).
    When the maximum comes from an extrapolated bound, ``extrapolated`` is set and ``reasons``
    say beyond which tested speed of the limiting region (its assessed ``trials``, the
    regression's data; without them, the bound's own reason). ``blockers`` are the reasons found
    elsewhere (readers, plausibility checks) that the campaign cannot be a plain PASS;
    :func:`overall_verdict` combines them with the region verdicts. Regions
    :attr:`~RegionResult.information_only` (head contact prevented by design) are left out of
    the maximum, the blockers and the verdict. ``region_keys``: the limits table's regions, in
    its order (the lab's table with ``--limits``): those without an assessed region are
    "regions not assessed".
    """
    present = {r.key for r in regions if r.verdict != NOT_ASSESSED}
    regions = [r for r in regions if not r.information_only]
    every = [r for r in regions if r.verdict != NOT_ASSESSED]
    # A validated contact point (repetitions at its operating speed) has no permissible
    # speed: the maximum is over the characterised ones (a speed sweep) alone. A NOT
    # PERMISSIBLE head contact point has none either: its verdict counts, not its speeds.
    assessed = [r for r in every if r.campaign_kind != "validation"
                and r.verdict != NOT_PERMISSIBLE]
    without = tuple(r.key for r in assessed if r.permissible_speed.speed_rpm is None)
    speed, limiting = _minimum(assessed, "permissible_speed")
    point, point_region = _minimum(assessed, "allowed_speed")
    if without or not assessed:
        speed, limiting, point, point_region = None, None, None, None
    if speed is not None:
        status = "bounded"
    elif assessed and all(r.permissible_speed.status == "insufficient data" for r in assessed):
        status = "insufficient data"
    elif assessed or every:
        status = "not determined"
    else:
        status = "insufficient data"
    # a contact-speed axis has no actuator: the maximum is the contact speed [mm/s] itself,
    # no load or contact speed is converted from it
    load = None if speed is None or speed_axis.is_contact() else speed / actuator.gear_ratio
    extrapolated, reasons = _extrapolation(assessed, limiting, "permissible_speed", trials)
    point_extrapolated, point_reasons = _extrapolation(assessed, point_region, "allowed_speed",
                                                       trials)
    point_bound = next((r.allowed_speed for r in assessed if r.key == point_region), None)
    point_unsupported = point is not None and point_bound is not None and point_bound.unsupported
    if point_unsupported:  # the data refute it: no "confirm by a test" advice
        point_reasons = tuple(r for r in point_bound.reasons  # type: ignore[union-attr]
                              if r.code == REFUTED_BY_FAILING_TRIALS)
    blockers = (*blockers, *speed_not_determined_blockers(assessed),
                *operating_speed_blockers(assessed))
    assessed = every  # the verdict and the coverage are over every assessed region
    return label_maximum(OverallResult(
        verdict=overall_verdict([r.verdict for r in regions], blockers),
        basis="tolerance_speed",
        status=status,  # type: ignore[arg-type]
        motor_speed_rpm=speed,
        load_speed_rpm=load,
        contact_speed=None if load is None else load * RAD_PER_S_PER_RPM * actuator.lever_arm,
        limiting_region=limiting,
        point_motor_speed_rpm=point,
        point_limiting_region=point_region,
        regions_not_assessed=tuple(k for k in region_keys if k not in present),
        regions_without_bound=without,
        extrapolated=extrapolated,
        reasons=reasons,
        point_extrapolated=point_extrapolated,
        point_unsupported=point_unsupported,
        point_reasons=point_reasons,
        blockers=tuple(blockers),
    ), assessed)


def per_actuator_result(regions: Sequence[RegionResult],
                        per_actuator: Sequence[ActuatorAssessment],
                        blockers: Sequence[Blocker] = (),
                        region_keys: Sequence[str] = BODY_REGIONS) -> OverallResult:
    """The campaign's result when it assesses several actuators.

    The verdict is over every region of every actuator and every blocker (the campaign's
    ``blockers`` plus each actuator's own: a region without a permissible speed, an operating
    speed not confirmed). The maximum permissible speed is per actuator
    (:attr:`ActuatorAssessment.overall`), never one number: a motor speed of one actuator says
    nothing about another's (other gear ratio, reflected inertia and lever arm), and the
    minimum contact speed over actuators would hide the faster one's limit. ``status`` is
    "per actuator" and the speeds are None.
    """
    derived = tuple(b for a in per_actuator for b in a.overall.blockers)
    every = (*blockers, *derived)
    present = {r.key for r in regions if r.verdict != NOT_ASSESSED}
    regions = [r for r in regions if not r.information_only]
    without = tuple(dict.fromkeys(k for a in per_actuator
                                  for k in a.overall.regions_without_bound))
    return OverallResult(
        verdict=overall_verdict([r.verdict for r in regions], every),
        basis="tolerance_speed",
        status="per actuator",
        motor_speed_rpm=None,
        load_speed_rpm=None,
        contact_speed=None,
        limiting_region=None,
        point_motor_speed_rpm=None,
        point_limiting_region=None,
        regions_not_assessed=tuple(k for k in region_keys if k not in present),
        regions_without_bound=without,
        blockers=every,
    )
