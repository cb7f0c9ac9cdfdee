"""From the trials' outcomes to the :class:`~iso15066_report.assessment.record.Analysis`: per body region
(in the standard's order) the fits, speeds, energy model, observer aggregates and verdicts,
then the overall result; and the package versions the report lists. In one process, in a fixed
order: the result does not depend on how many workers read the trials.
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import importlib.metadata
from dataclasses import dataclass
from typing import Iterable, Mapping, Sequence

import numpy as np

from ..verdicts import completeness
from ..trials import duplicate_evidence
from ..impacts import contact_speed, force_filter, model_ratio
from ..verdicts import plausibility_verdicts
from ..bounds import recording_coverage
from ..observer_scores import observer_evaluation as oe
from ...version import __version__
from ...core.actuator.model import ActuatorParams
from ...io.campaign.application import ApplicationSection
from ...io.campaign.discover import ListedTrial
from ..record import (
    ActuatorAssessment, NOT_ASSESSED, SCHEMA_VERSION, Analysis, AnalysisParameters, AnalysisSettings,
    ApplicationInfo, Blocker, CampaignInfo, InputFile, OverallResult, PackageVersion,
    PressureHeatMap, RegionResult, RejectedInput, SkippedInput, Trace, TrialResult,
)
from ...core.standard import speed_axis
from ...core.standard.iso import BODY_REGIONS, LIMITS, BodyRegion, LimitsTable
from .actuator_design import actuator_design
from ..verdicts.overall import (missing_trial_blockers, overall_result, per_actuator_result,
                                rejected_input_blockers)
from ..verdicts.compliance import region_assessment
from ..impacts.limit_checks import guarded_speed_limit, speed_force_limit
from ..verdicts.lab_rules import pressure_blockers, region_rules, with_coverage
from ..bounds import provisional
from ..trials.trial_analysis import TrialOutcome
from ..impacts.uncertainty import uncertainty_blockers
from ..verdicts.validation import validate_region, validation_blockers
from ..verdicts.head_contact import head_contact_rule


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


def table_order(result: TrialResult) -> tuple[str, int, float, int, str]:
    """The sort key of a campaign's trials wherever they are listed (tables, the first named).

    Returns
    -------
    tuple
        Actuator ("" unnamed), region's place in Table A.2, speed [rpm], repetition, file.
    """
    return (result.actuator or "", list(BODY_REGIONS).index(result.body_region),
            result.speed_rpm, result.repetition, result.source_file)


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


def _assess_region(task: _RegionTask, parameters: AnalysisParameters) -> RegionResult:
    """A region's result: observer comparison, fits and speeds, verdict, lab rules (with the
    task's actuator, not the campaign's of ``parameters``: the energy model; a named one ends
    the region's printed name)."""
    observer, settings = parameters.observer, parameters.settings
    controller, device = parameters.controller, parameters.device
    actuator = task.actuator
    region, rows = task.region, list(task.rows)
    comparison = oe.observer_comparison(rows, task.trace, observer)
    limit, basis = speed_force_limit(region, settings.head_transient_limit)
    fit_limit, guard = guarded_speed_limit(limit, device, settings.decision_rule)
    result = region_assessment(region, rows, comparison, actuator=actuator,
                               controller=controller, alpha=settings.alpha,
                               speed_limit=fit_limit, coverage=settings.coverage,
                               confidence=settings.confidence,
                               operating_speed_rpm=task.operating_speed_rpm,
                               unanalysed=task.unanalysed)
    if guard is not None:
        result = dataclasses.replace(
            result, chosen_model_reasons=(*result.chosen_model_reasons, guard))
    lab = region_rules(result, region, rows, device, limit, basis, task.heat_maps,
                       settings.energy_model_correction)
    # A chosen force filter's findings, per trial, on the region page (each a blocker).
    lab["force_filter_trials"] = tuple(t.source_file for t in rows if t.force_filter_findings)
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
    conversion, :mod:`~iso15066_report.core.standard.speed_axis`)."""
    if application is None:
        return None
    axis = speed_axis.current()
    if point is not None:
        return application.point_motor_rpm(point, key, params.gear_ratio, params.lever_arm,
                                           axis)
    return application.region_motor_rpm(key, params.gear_ratio, params.lever_arm, axis)


@dataclass(frozen=True)
class CampaignFiles:
    """What the campaign folder holds besides the trials read: every input with its SHA-256,
    the look-alike files not read, the ``[trials]`` files absent (``missing_trials``) and the
    ``[trials]`` row of each absent or rejected file (``listed``; None: not listed)."""

    inputs: Sequence[InputFile] = ()
    skipped: Sequence[SkippedInput] = ()
    missing_trials: Sequence[str] = ()
    listed: Mapping[str, ListedTrial | None] = dataclasses.field(default_factory=dict)


def assemble(
    outcomes: Iterable[TrialOutcome],
    rejected: Iterable[RejectedInput],
    *,
    parameters: AnalysisParameters,
    campaign: CampaignInfo,
    files: CampaignFiles = CampaignFiles(),
    limits: LimitsTable | None = None,
    application: ApplicationSection | None = None,
    actuators: dict[str, ActuatorParams] | None = None,
) -> Analysis:
    """The :class:`Analysis` from per-trial outcomes (any order in, one fixed order out).

    ``parameters`` are the ones the trials were analysed with (``parameters.actuator``: the
    campaign's unnamed actuator; the settings name ``limits``, the table used).
    ``application`` (campaign.toml ``[application]``) gives each region's operating speed, the
    speed its verdict is about; without it every region is characterised.
    ``files.listed`` gives the campaign.toml ``[trials]`` row of each missing or rejected file
    (None: not listed): such a trial might have failed, so its region's permissible speed is
    capped below its speed and provisional (:mod:`.provisional`).
    ``actuators`` (``[actuators.NAME]``) are assessed separately: a region per actuator and
    body region, a maximum permissible speed per actuator (``Analysis.actuators``); with
    several, the campaign's ``overall`` has the verdict and every blocker and says "per
    actuator" for the speed (motor speeds of different actuators are not comparable).
    """
    table = limits if limits is not None else LIMITS
    outcomes = sorted(outcomes, key=lambda o: table_order(o.result))
    rejected = tuple(sorted(rejected, key=lambda r: r.path))
    listed, missing_trials = files.listed, files.missing_trials
    unanalysed = provisional.unanalysed_by_region(
        listed.get(name) for name in (*missing_trials, *(r.path for r in rejected)))
    unlisted_rejected = [r.path for r in rejected if listed.get(r.path) is None]
    trials = tuple(o.result for o in outcomes)
    # Never pool actuators: one set of regions (fits, speeds, verdicts) per actuator.
    groups: list[tuple[str | None, ActuatorParams]] = (
        sorted(actuators.items()) if actuators else [(None, parameters.actuator)])
    # the campaign's parameters: the first named actuator's (name order), else the one given
    parameters = dataclasses.replace(parameters, actuator=groups[0][1],
                                     settings=_naming_limits(parameters.settings, table))
    tasks = _region_tasks(outcomes, groups, table, application, unanalysed)
    assessed = [_assess_region(task, parameters) for task in tasks]  # independent regions
    observers = oe.observer_comparison(trials, None, parameters.observer)
    versions = package_versions()
    keys = tuple(r.key for r in table.regions)  # the lab's table with --limits
    regions = provisional.mark_regions(assessed, trials, unlisted_rejected)
    ratio = model_ratio.campaign_ratio(trials, parameters.settings.force_model_tolerance)
    blockers = (*rejected_input_blockers(rejected),
                *model_ratio.ratio_blockers(ratio),
                *missing_trial_blockers(sorted(missing_trials)),
                *_trial_blockers(outcomes),
                *_region_blockers(regions, trials, parameters, application, files.skipped))
    overall, per_actuator = _campaign_overall(regions, trials, groups, blockers, keys,
                                              parameters, table)
    return Analysis(
        schema_version=SCHEMA_VERSION,
        campaign=_dated(campaign, trials),
        parameters=parameters,
        inputs=tuple(sorted(files.inputs, key=lambda f: f.path)),
        rejected=rejected,
        trials=trials,
        regions=tuple(regions),
        observers=observers,
        overall=with_coverage(regions, overall),
        versions=versions,
        # no actuator on a contact-speed axis: no design, no actuator section
        actuator_design=None if speed_axis.is_contact() else actuator_design(
            parameters.actuator, parameters.controller),
        skipped=tuple(sorted(files.skipped, key=lambda f: f.path)),
        missing_trials=tuple(sorted(missing_trials)),
        application=_application_info(application, groups, tasks),
        actuators=tuple(per_actuator),
        force_model_ratio=ratio,
    )


def _naming_limits(settings: AnalysisSettings, table: LimitsTable) -> AnalysisSettings:
    """``settings`` naming the limits table the analysis used (edition, file, SHA-256), unless
    they name one already."""
    if settings.limits_edition:
        return settings
    return dataclasses.replace(settings, limits_edition=table.edition, limits_file=table.file,
                               limits_sha256=table.sha256)


def _region_tasks(outcomes: Sequence[TrialOutcome],
                  groups: Sequence[tuple[str | None, ActuatorParams]], table: LimitsTable,
                  application: ApplicationSection | None,
                  unanalysed: dict[tuple[str | None, str], tuple[tuple[str, float], ...]]
                  ) -> list[_RegionTask]:
    """The campaign's regions to assess: per actuator (``groups``, name and parameters), body
    region in the table's order and contact point, its trials, representative trace, heat
    maps, operating speed [rpm] and its listed trials not analysed (``unanalysed``, by
    actuator and region key)."""
    trials = [o.result for o in outcomes]
    traces = {o.result.source_file: o.trace for o in outcomes}
    heat_maps = {o.result.source_file: o.heat_map for o in outcomes}
    prevented = None if application is None else application.head_contact_prevented_by_design
    tasks = []
    for name, params in groups:
        group_trials = [t for t in trials if t.actuator == name]
        for region in table.regions:
            region_rows = [t for t in group_trials if t.body_region == region.key]
            for point, rows in _by_contact_point(region_rows, application, region.key):
                tasks.append(_RegionTask(
                    region, tuple(rows), representative_trace(rows, traces),
                    {t.source_file: heat_maps.get(t.source_file) for t in rows},
                    _operating_rpm(application, point, region.key, params), params,
                    name, unanalysed.get((name, region.key), ()), point, prevented))
    return tasks


def _application_info(application: ApplicationSection | None,
                      groups: Sequence[tuple[str | None, ActuatorParams]],
                      tasks: Sequence[_RegionTask]) -> ApplicationInfo | None:
    """The application's record: its description, its operating speed on the campaign's axis
    [rpm] (one only when every actuator converts it to the same), each region's [rpm] (one
    actuator, the regions' implicit contact point only), the head-contact statement."""
    if application is None:
        return None
    operating: dict[str, float] = {}
    for task in tasks:
        if task.operating_speed_rpm is not None and len(groups) == 1 and (
                task.contact_point is None):
            operating[task.region.key] = task.operating_speed_rpm
    motor_rpms = {application.axis_speed(speed_axis.current(), params.gear_ratio,
                                         params.lever_arm) for _, params in groups}
    return ApplicationInfo(
        description=application.description,
        operating_speed_rpm=(next(iter(motor_rpms)) if len(motor_rpms) == 1 else None),
        region_speeds_rpm=tuple(operating.items()),
        head_contact_prevented_by_design=application.head_contact_prevented_by_design or "")


def _trial_blockers(outcomes: Sequence[TrialOutcome]) -> tuple[Blocker, ...]:
    """The blockers the trials raise themselves: model mismatch, implausible measurements,
    recording coverage, trials not assessed, duplicate recordings and pressure maps, and the
    force filter's findings."""
    trials = [o.result for o in outcomes]
    return (*oe.model_mismatch_blockers(trials),
            *plausibility_verdicts.implausible_blockers(trials),
            *recording_coverage.recording_blockers(trials),
            *recording_coverage.not_assessed_blockers(trials),
            *duplicate_evidence.duplicate_blockers(
                [o.recording for o in outcomes if o.recording is not None]),
            *duplicate_evidence.shared_pressure_map_blockers(trials),
            *force_filter.filter_blockers(trials))


def _region_blockers(regions: Sequence[RegionResult], trials: Sequence[TrialResult],
                     parameters: AnalysisParameters, application: ApplicationSection | None,
                     skipped: Sequence[SkippedInput]) -> tuple[Blocker, ...]:
    """The blockers about what the regions' verdicts rest on: pressure not assessed, the
    validation rule, the device's uncertainty, application regions without trials, unread
    look-alike files and too few repetitions."""
    return (*pressure_blockers(regions),
            *validation_blockers(regions),
            *uncertainty_blockers(parameters.settings, parameters.device),
            *completeness.untested_application_regions(
                () if application is None else application.regions, regions),
            *completeness.unread_look_alike_blockers(skipped),
            *completeness.few_repetitions_blockers(regions, trials))


def _campaign_overall(regions: Sequence[RegionResult], trials: Sequence[TrialResult],
                      groups: Sequence[tuple[str | None, ActuatorParams]],
                      blockers: Sequence[Blocker], keys: tuple[str, ...],
                      parameters: AnalysisParameters, table: LimitsTable
                      ) -> tuple[OverallResult, list[ActuatorAssessment]]:
    """The campaign's overall result and, with named actuators, each one's assessment.

    One actuator: the maximum permissible speed over its regions. Several: the verdict and
    every blocker for the campaign, each actuator's maximum beside it (motor speeds of
    different actuators are not comparable). The regions not assessed carry the force limit
    [N] of the table used (the lab's with --limits, not the package's).
    """
    controller, settings = parameters.controller, parameters.settings
    per_actuator = [ActuatorAssessment(
        name=name, parameters=params, design=actuator_design(params, controller),
        overall=with_coverage(mine, overall_result(
            mine, params, [t for t in trials if t.actuator == name], region_keys=keys)),
        n_trials=sum(1 for t in trials if t.actuator == name))
        for name, params in groups if name is not None
        for mine in [[r for r in regions if r.actuator == name]]]
    if len(groups) == 1:
        overall = overall_result(regions, groups[0][1], trials, blockers=blockers,
                                 region_keys=keys)
    else:
        overall = per_actuator_result(regions, per_actuator, blockers, region_keys=keys)
        # each actuator's maximum is printed beside the campaign's verdict
        per_actuator = [dataclasses.replace(a, overall=provisional.label_maximum(
            a.overall, [r for r in regions if r.actuator == a.name], overall.verdict))
            for a in per_actuator]
    overall = dataclasses.replace(overall, not_assessed_limits=tuple(
        (key, speed_force_limit(table.region(key), settings.head_transient_limit)[0])
        for key in overall.regions_not_assessed))
    return overall, per_actuator


def _dated(campaign: CampaignInfo, trials: Sequence[TrialResult]) -> CampaignInfo:
    """``campaign`` with its start and end [ns] and date (UTC) from the trials' start times
    (unchanged when no trial has one)."""
    starts = [t.start_time_ns for t in trials if t.start_time_ns is not None]
    if not starts:
        return campaign
    date = _dt.datetime.fromtimestamp(min(starts) / 1e9, tz=_dt.timezone.utc).date()
    return dataclasses.replace(campaign, start_time_ns=min(starts), end_time_ns=max(starts),
                               date=date.isoformat())


def package_versions() -> tuple[PackageVersion, ...]:
    """This package's version, then its dependencies' (``"not installed"`` when missing)."""
    out = [PackageVersion("iso15066-report", __version__)]
    for name in DEPENDENCIES:
        try:
            out.append(PackageVersion(name, importlib.metadata.version(name)))
        except importlib.metadata.PackageNotFoundError:
            out.append(PackageVersion(name, "not installed"))
    return tuple(out)
