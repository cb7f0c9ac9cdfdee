"""From the trials' outcomes to the :class:`~iso15066_report.record.Analysis`: per body region
(in the standard's order) the fits, speeds, energy model, observer aggregates and verdicts,
then the overall result; and the package versions the report lists. In one process, in a fixed
order: the result does not depend on how many workers read the trials.
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import importlib.metadata
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from . import (completeness, contact_speed, duplicate_evidence, force_filter, model_ratio,
               plausibility_verdicts, recording_coverage)
from . import observer_evaluation as oe
from .. import __version__
from ..actuator.model import ActuatorParams, ControllerParams
from ..logs.application import ApplicationSection
from ..logs.discover import ListedTrial
from ..observers.estimators import ObserverParams
from ..record import (
    ActuatorAssessment, NOT_ASSESSED, SCHEMA_VERSION, Analysis, AnalysisParameters, AnalysisSettings,
    ApplicationInfo, CampaignInfo, DeviceInfo, InputFile, PackageVersion, PressureHeatMap,
    RegionResult, RejectedInput, SkippedInput, Trace, TrialResult,
)
from ..standard import speed_axis
from ..standard.iso import BODY_REGIONS, LIMITS, BodyRegion, LimitsTable
from .actuator_design import actuator_design
from .overall import (missing_trial_blockers, overall_result, per_actuator_result,
                      rejected_input_blockers)
from .compliance import region_assessment
from .limit_checks import guarded_speed_limit, speed_force_limit
from .lab_rules import pressure_blockers, region_rules, with_coverage
from . import provisional
from .trial_analysis import TrialOutcome
from .uncertainty import uncertainty_blockers
from .validation import validate_region, validation_blockers
from .head_contact import head_contact_rule


#: Dependencies whose versions the report lists.
DEPENDENCIES = ("numpy", "scipy", "numba", "statsmodels", "pandas", "mcap", "mcap-ros2-support",
                "rosbags", "pydantic", "matplotlib", "jinja2", "weasyprint")


def representative_trace(trials: Sequence[TrialResult],
                         traces: dict[str, Trace | None]) -> Trace | None:
    """The trace of the assessed trial whose peak force is closest to the region's median."""
    candidates = [t for t in trials if t.verdict != NOT_ASSESSED and traces.get(t.source_file)]
    if not candidates:
        return None
    median = float(np.median([t.peak_force for t in candidates]))
    best = min(candidates, key=lambda t: abs(t.peak_force - median))  # first on ties
    return traces[best.source_file]


def _table_order(result: TrialResult) -> tuple[str, int, float, int, str]:
    return (result.actuator or "", list(BODY_REGIONS).index(result.body_region),
            result.speed_rpm, result.repetition,
            result.source_file)  # the 12 regions' order is fixed (limits.REGION_KEYS)


def actuator_label(name: str | None) -> str:
    """``", actuator A"`` appended to a region's printed name (empty for the unnamed one).

    >>> "Chest" + actuator_label("A"), "Chest" + actuator_label(None)
    ('Chest, actuator A', 'Chest')
    """
    return "" if name is None else f", actuator {name}"


@dataclass(frozen=True)
class _RegionTask:
    """One region's share of :func:`assemble`: its trials in table order, the representative
    trace, the trials' pressure heat maps, the operating speed [rpm] (None: characterised),
    the actuator the trials were analysed with and its name (None: the unnamed one)."""

    region: BodyRegion
    rows: tuple[TrialResult, ...]
    trace: Trace | None
    heat_maps: dict[str, PressureHeatMap | None]
    operating_speed_rpm: float | None
    actuator: ActuatorParams = ActuatorParams()
    actuator_name: str | None = None
    #: (file, speed [rpm]) of the region's listed trials not analysed (absent or rejected).
    unanalysed: tuple[tuple[str, float], ...] = ()
    #: The application's contact point (None: the implicit one of actuator and region).
    contact_point: str | None = None
    #: The application's statement that transient head contact is prevented by design.
    head_prevented: str | None = None


def _assess_region(task: _RegionTask, context: tuple[ObserverParams, AnalysisSettings,
                                                     ControllerParams,
                                                     DeviceInfo]) -> RegionResult:
    """A region's result: observer comparison, fits and speeds, verdict, lab rules (with the
    task's actuator: the energy model; a named one ends the region's printed name)."""
    observer, settings, controller, device = context
    actuator = task.actuator
    region, rows = task.region, list(task.rows)
    comparison = oe.observer_comparison(rows, task.trace, observer)
    limit, basis = speed_force_limit(region, settings.head_transient_limit)
    fit_limit, guard_note = guarded_speed_limit(limit, device, settings.decision_rule)
    result = region_assessment(region, rows, comparison, actuator=actuator,
                               controller=controller, alpha=settings.alpha,
                               speed_limit=fit_limit, coverage=settings.coverage,
                               confidence=settings.confidence,
                               operating_speed_rpm=task.operating_speed_rpm,
                               unanalysed=task.unanalysed)
    if guard_note:
        result = dataclasses.replace(
            result, chosen_model_reason=f"{result.chosen_model_reason}; {guard_note}")
    lab = region_rules(result, region, rows, device, limit, basis, task.heat_maps,
                       settings.energy_model_correction)
    # A chosen force filter's findings, per trial, on the region page (each a blocker).
    lab["flags"] = lab["flags"] + tuple(f"{t.trial_id}: {f.message}" for t in rows
                                        for f in t.force_filter_findings)
    # Commanded and measured contact speed more than 3 % apart.
    lab["flags"] = lab["flags"] + contact_speed.speed_axis_flags(rows)
    result = head_contact_rule(dataclasses.replace(result, **lab), task.head_prevented)
    # Every trial at the operating speed: the repetitions decide, no fit.
    result = validate_region(result, rows, fit_limit, rule=settings.validation_rule,
                             coverage=settings.coverage, confidence=settings.confidence)
    if task.contact_point is not None:  # one verdict per contact point
        result = dataclasses.replace(result, contact_point=task.contact_point,
                                     name=f"{result.name}, contact point {task.contact_point}")
    if task.actuator_name is not None:
        result = dataclasses.replace(result, actuator=task.actuator_name,
                                     name=result.name + actuator_label(task.actuator_name))
    return result


def _by_contact_point(rows: list[TrialResult], application: ApplicationSection | None,
                      key: str) -> list[tuple[str | None, list[TrialResult]]]:
    """A region's trials per contact point (its declared ones in the file's order, then the
    trials naming none), or all of them as its implicit contact point."""
    if not rows:
        return []
    points = [] if application is None else application.points_of(key)
    out = [(point, [t for t in rows if t.contact_point == point]) for point in points]
    rest = [t for t in rows if t.contact_point is None or t.contact_point not in points]
    return [(p, r) for p, r in out if r] + ([(None, rest)] if rest else [])


def _operating_rpm(application: ApplicationSection | None, point: str | None, key: str,
                   params: ActuatorParams) -> float | None:
    """The operating speed of a contact point on the campaign's speed axis (None:
    characterised): [rpm] the motor speed, or [mm/s] the contact speed as given (no
    conversion, :mod:`~iso15066_report.standard.speed_axis`)."""
    if application is None:
        return None
    axis = speed_axis.current()
    if point is not None:
        return application.point_motor_rpm(point, key, params.gear_ratio, params.lever_arm,
                                           axis)
    return application.region_motor_rpm(key, params.gear_ratio, params.lever_arm, axis)


def assemble(
    outcomes: Iterable[TrialOutcome],
    rejected: Iterable[RejectedInput],
    *,
    actuator: ActuatorParams,
    controller: ControllerParams,
    observer: ObserverParams,
    settings: AnalysisSettings,
    campaign: CampaignInfo,
    inputs: Sequence[InputFile] = (),
    skipped: Sequence[SkippedInput] = (),
    missing_trials: Sequence[str] = (),
    limits: LimitsTable | None = None,
    device: DeviceInfo = DeviceInfo(),
    application: ApplicationSection | None = None,
    actuators: dict[str, ActuatorParams] | None = None,
    listed: dict[str, ListedTrial | None] | None = None,
) -> Analysis:
    """The :class:`Analysis` from per-trial outcomes (any order in, one fixed order out).

    ``application`` (campaign.toml ``[application]``) gives each region's operating speed, the
    speed its verdict is about; without it every region is characterised.
    ``listed`` gives the campaign.toml ``[trials]`` row of each missing or rejected file (None:
    not listed): such a trial might have failed, so its region's permissible speed is capped
    below its speed and provisional (:mod:`.provisional`).
    ``actuators`` (``[actuators.NAME]``) are assessed separately: a region per actuator and
    body region, a maximum permissible speed per actuator (``Analysis.actuators``); with
    several, the campaign's ``overall`` has the verdict and every blocker and says "per
    actuator" for the speed (motor speeds of different actuators are not comparable).
    """
    table = limits if limits is not None else LIMITS
    if not settings.limits_edition:
        settings = dataclasses.replace(settings, limits_edition=table.edition,
                                       limits_file=table.file, limits_sha256=table.sha256)
    outcomes = sorted(outcomes, key=lambda o: _table_order(o.result))
    rejected = tuple(sorted(rejected, key=lambda r: r.path))
    listed = listed or {}
    unanalysed = provisional.unanalysed_by_region(
        listed.get(name) for name in (*missing_trials, *(r.path for r in rejected)))
    unlisted_rejected = [r.path for r in rejected if listed.get(r.path) is None]
    trials = tuple(o.result for o in outcomes)
    traces = {o.result.source_file: o.trace for o in outcomes}
    heat_maps = {o.result.source_file: o.heat_map for o in outcomes}
    # Never pool actuators: one set of regions (fits, speeds, verdicts) per actuator.
    groups: list[tuple[str | None, ActuatorParams]] = (
        sorted(actuators.items()) if actuators else [(None, actuator)])
    operating: dict[str, float] = {}
    tasks = []
    motor_rpms = set()
    for name, params in groups:
        group_trials = [t for t in trials if t.actuator == name]
        for region in table.regions:
            region_rows = [t for t in group_trials if t.body_region == region.key]
            for point, rows in _by_contact_point(region_rows, application, region.key):
                v_op = _operating_rpm(application, point, region.key, params)
                if v_op is not None and len(groups) == 1 and point is None:
                    operating[region.key] = v_op
                tasks.append(_RegionTask(
                    region, tuple(rows), representative_trace(rows, traces),
                    {t.source_file: heat_maps.get(t.source_file) for t in rows}, v_op, params,
                    name, unanalysed.get((name, region.key), ()), point,
                    None if application is None
                    else application.head_contact_prevented_by_design))
        if application is not None:
            motor_rpms.add(application.axis_speed(speed_axis.current(), params.gear_ratio,
                                                  params.lever_arm))
    context = (observer, settings, controller, device)
    assessed = [_assess_region(task, context) for task in tasks]  # independent regions
    observers = oe.observer_comparison(trials, None, observer)
    trial_blockers = (*oe.model_mismatch_blockers(trials),
                      *plausibility_verdicts.implausible_blockers(trials),
                      *recording_coverage.recording_blockers(trials),
                      *recording_coverage.not_assessed_blockers(trials),
                      *duplicate_evidence.duplicate_blockers(
                          [o.recording for o in outcomes if o.recording is not None]),
                      *duplicate_evidence.shared_pressure_map_blockers(trials),
                      *force_filter.filter_blockers(trials))
    versions = package_versions()
    keys = tuple(r.key for r in table.regions)  # the lab's table with --limits
    regions: list[RegionResult] = provisional.mark_regions(assessed, trials,
                                                          unlisted_rejected)
    per_actuator = [ActuatorAssessment(
        name=name, parameters=params, design=actuator_design(params, controller),
        overall=with_coverage(mine, overall_result(
            mine, params, [t for t in trials if t.actuator == name], region_keys=keys)),
        n_trials=sum(1 for t in trials if t.actuator == name))
        for name, params in groups if name is not None
        for mine in [[r for r in regions if r.actuator == name]]]
    starts = [t.start_time_ns for t in trials if t.start_time_ns is not None]
    if starts:
        date = _dt.datetime.fromtimestamp(min(starts) / 1e9, tz=_dt.timezone.utc).date()
        campaign = dataclasses.replace(campaign, start_time_ns=min(starts),
                                       end_time_ns=max(starts), date=date.isoformat())
    ratio = model_ratio.campaign_ratio(trials, settings.force_model_tolerance)
    blockers = (*rejected_input_blockers(rejected),
                *model_ratio.ratio_blockers(ratio),
                *missing_trial_blockers(sorted(missing_trials)),
                *trial_blockers,
                *pressure_blockers(regions),
                *validation_blockers(regions),
                *uncertainty_blockers(settings, device),
                *completeness.untested_application_regions(
                    () if application is None else application.regions, regions),
                *completeness.unread_look_alike_blockers(skipped),
                *completeness.few_repetitions_blockers(regions, trials))
    if len(groups) == 1:
        overall = overall_result(regions, groups[0][1], trials, blockers=blockers,
                                 region_keys=keys)
    else:
        overall = per_actuator_result(regions, per_actuator, blockers, region_keys=keys)
        # each actuator's maximum is printed beside the campaign's verdict
        per_actuator = [dataclasses.replace(a, overall=provisional.label_maximum(
            a.overall, [r for r in regions if r.actuator == a.name], overall.verdict))
            for a in per_actuator]
    # the regions not assessed with the limits of the table used (the lab's
    # with --limits, not the package's)
    overall = dataclasses.replace(overall, not_assessed_limits=tuple(
        (key, speed_force_limit(table.region(key), settings.head_transient_limit)[0])
        for key in overall.regions_not_assessed))
    if actuators:  # the campaign's parameters: the first named actuator's (name order)
        actuator = groups[0][1]
    return Analysis(
        schema_version=SCHEMA_VERSION,
        campaign=campaign,
        parameters=AnalysisParameters(actuator, controller, observer, settings, device),
        inputs=tuple(sorted(inputs, key=lambda f: f.path)),
        rejected=rejected,
        trials=trials,
        regions=tuple(regions),
        observers=observers,
        overall=with_coverage(regions, overall),
        versions=versions,
        # no actuator on a contact-speed axis: no design, no actuator section
        actuator_design=None if speed_axis.is_contact() else actuator_design(actuator,
                                                                              controller),
        skipped=tuple(sorted(skipped, key=lambda f: f.path)),
        missing_trials=tuple(sorted(missing_trials)),
        application=None if application is None else ApplicationInfo(
            description=application.description,
            # one motor speed only when every actuator converts the application's to the same
            operating_speed_rpm=(next(iter(motor_rpms)) if len(motor_rpms) == 1 else None),
            region_speeds_rpm=tuple(operating.items()),
            head_contact_prevented_by_design=application.head_contact_prevented_by_design or ""),
        actuators=tuple(per_actuator),
        force_model_ratio=ratio,
    )


def package_versions() -> tuple[PackageVersion, ...]:
    """This package's version, then its dependencies' (``"not installed"`` when missing)."""
    out = [PackageVersion("iso15066-report", __version__)]
    for name in DEPENDENCIES:
        try:
            out.append(PackageVersion(name, importlib.metadata.version(name)))
        except importlib.metadata.PackageNotFoundError:
            out.append(PackageVersion(name, "not installed"))
    return tuple(out)
