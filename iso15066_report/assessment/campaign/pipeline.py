"""The campaign runner: :func:`analyze` (also ``iso15066_report.analyze``).

Read campaign.toml and the settings, then every trial file (:func:`.trial_files.process_file`:
one trial, pure, :func:`.trial_analysis.analyze_trial`; in ``jobs`` processes,
:mod:`.trial_pool`), list every input with its SHA-256, and put the outcomes together per
region (:func:`.aggregate.assemble`: fits, speeds, energy model, observer aggregates,
verdicts, in a fixed order), with the next tests (:mod:`.plan`). The result does not depend
on ``jobs``.
"""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path
from typing import Callable

from ..impacts import force_filter
from ... import defaults
from ...errors import CampaignConfigError
from ...io import CAMPAIGN_FILE, CampaignConfig, load_campaign_config
from ...io.campaign.discover import (discover_trial_files, listed_trial, missing_trials,
                                     path_in_campaign, skipped_files)
from .settings_table import settings_rows
from ...core.observers.estimators import ObserverParams
from ..record import (
    Analysis, AnalysisParameters, AnalysisSettings, CampaignInfo, DeviceInfo, InputFile,
    RejectedInput, SkippedInput, from_section,
)
from ...input_files import inside_folder
from ...core.standard import speed_axis
from ...core.standard.iso import LIMITS, LimitsTable
from ...core.standard.limits import LimitsFileError
from ...core.standard.limits_compare import laxer_values, load_lab_limits
from .aggregate import CampaignFiles, assemble, table_order
from ..impacts.photos import checked_photos
from ..trials.trial_analysis import TrialOutcome
from ..trials.trial_files import reject_duplicates
from ..trials.trial_pool import Companions, process_files, sha256


#: The approval block's roles and the ``[campaign]`` keys of each role's name and date.
APPROVAL_ROLES = (("Tested by", "tested_by", "tested_date"),
                  ("Reviewed by", "reviewed_by", "reviewed_date"),
                  ("Approved by", "approved_by", "approved_date"))


def campaign_info(config: CampaignConfig, folder: Path,
                   photos: tuple[str, ...] = ()) -> CampaignInfo:
    """The record's :class:`CampaignInfo` of ``[campaign]``: its keys copied by name, the
    id resolved (the folder's name when empty), the printed fields and the approvals
    derived, the date the lab's until the recordings give theirs, the photos checked."""
    info = config.campaign
    return from_section(
        CampaignInfo, info, id=info.id or folder.name, folder=folder.name,
        fields=tuple((name, getattr(info, name)) for name in ("operator", "site", "date",
                                                              "notes") if getattr(info, name)),
        start_time_ns=None, end_time_ns=None, date=info.date or None, photos=photos,
        approvals=tuple((role, getattr(info, who) or "", getattr(info, when) or "")
                        for role, who, when in APPROVAL_ROLES))


def analysis_settings(config: CampaignConfig, alpha: float | None,
                      limits: LimitsTable | None = None, coverage: float | None = None,
                      confidence: float | None = None) -> AnalysisSettings:
    """The analysis settings: the arguments where given, else campaign.toml ``[analysis]``
    (its keys copied by name); the tolerance bound's confidence defaults to 1 - alpha.

    Parameters
    ----------
    config : CampaignConfig
        The campaign's configuration (its ``[analysis]`` section).
    alpha : float or None
        [-] significance level of the fits (None: the campaign's).
    limits : LimitsTable, optional
        A laboratory's limits table (None: ISO/TS 15066's Table A.2).
    coverage, confidence : float, optional
        [-] the tolerance bound's coverage and confidence (None: the campaign's, else the
        defaults; the confidence then 1 - alpha).

    Returns
    -------
    AnalysisSettings
        The settings recorded in metrics.json and used by every trial's analysis.
    """
    section = config.analysis
    table = limits if limits is not None else LIMITS
    alpha = float(alpha if alpha is not None else section.alpha)
    coverage = coverage if coverage is not None else section.coverage
    confidence = confidence if confidence is not None else section.confidence
    return from_section(
        AnalysisSettings, section, alpha=alpha,
        limits_edition=table.edition, limits_file=Path(table.file).name,
        limits_sha256=table.sha256,
        limits_laxer=laxer_values(table) if limits is not None else (),
        coverage=float(coverage if coverage is not None else defaults.DEFAULT_COVERAGE),
        confidence=float(confidence if confidence is not None else 1.0 - alpha),
        **_force_filter_settings(section),
    )


def _force_filter_settings(section: object) -> dict[str, object]:
    """The force filter fields of :class:`AnalysisSettings` from ``[analysis]`` (the order
    defaults to :data:`~iso15066_report.defaults.FORCE_FILTER_ORDER` for a Butterworth)."""
    kind = str(getattr(section, "force_filter", defaults.FORCE_FILTER))
    given = "force_filter" in getattr(section, "model_fields_set", ())
    butterworth = kind == force_filter.BUTTERWORTH
    order = getattr(section, "force_filter_order", None)
    return {
        "force_filter": kind,
        "force_filter_order": (int(order) if order is not None else defaults.FORCE_FILTER_ORDER)
        if butterworth else None,
        "force_filter_cutoff_hz": (float(getattr(section, "force_filter_cutoff_hz"))
                                   if butterworth else None),
        "force_filter_source": "campaign.toml [analysis]" if given else "package default",
    }


def device_info(config: CampaignConfig) -> DeviceInfo:
    """The :class:`DeviceInfo` of ``campaign.toml [device]``: its keys copied by name, the
    name resolved (``[campaign] device`` when empty), the pressure U and the spring rates
    converted to SI (Pa, N/m)."""
    d = config.device
    return from_section(
        DeviceInfo, d, name=d.name or config.campaign.device,
        pressure_uncertainty_Pa=(None if d.pressure_uncertainty_N_per_cm2 is None
                              else d.pressure_uncertainty_N_per_cm2 * 1.0e4),
        spring_rates=tuple((k, v * 1.0e3) for k, v in sorted(d.spring_rate_N_per_mm.items())))


def campaign_limits(config: CampaignConfig, folder: Path,
                    limits: Path | str | None = None) -> LimitsTable | None:
    """The limits table of a run: ``limits`` (``--limits``), else ``[analysis] limits``
    (relative to the campaign folder and inside it), else None (the package's table).

    Raises
    ------
    LimitsFileError
        ``[analysis] limits`` lies outside the campaign folder (symlinks resolved), or the
        table is bad (:func:`load_limits`).
    """
    if limits is not None:
        return load_lab_limits(limits)  # given on the command line: the user's own choice
    named = getattr(config.analysis, "limits", None)
    if named:
        return load_lab_limits(inside_folder(Path(folder) / named, folder, "the limits table "
                                         "([analysis] limits)", LimitsFileError))
    return None


def _skipped(folder: Path) -> list[SkippedInput]:
    """The files below ``folder`` that look like trials but are not read, with the reason."""
    return [SkippedInput(f.path, f.reason) for f in skipped_files(folder)]


def run_analysis(
    folder: Path | str,
    *,
    jobs: int = 1,
    observer: ObserverParams | None = None,
    alpha: float | None = None,
    progress: Callable[[int, int], None] | None = None,
    limits: Path | str | None = None,
    coverage: float | None = None,
    confidence: float | None = None,
) -> Analysis:
    """Analyse a campaign folder: read every trial, re-run both observers, judge, fit.

    Parameters
    ----------
    folder : Path
        Campaign folder (``campaign.toml`` and trial files).
    jobs : int
        Processes analysing the trial files: this one and ``jobs - 1`` workers (1: this one
        alone; :mod:`.trial_pool`). The result does not depend on it.
    observer : ObserverParams, optional
        Observer gains; default the campaign's ``[observer]`` section.
    alpha : float, optional
        Band level 1 - alpha; default the campaign's ``[analysis] alpha`` (0.1).
    progress : callable, optional
        Called as ``progress(done, total)`` after each trial file.
    limits : Path, optional
        A limits table file (``--limits``); default ``[analysis] limits``, else the package's
        ISO/TS 15066:2016 table.
    coverage, confidence : float, optional
        p and 1 - alpha of the tolerance bound the permissible speed stands on; default the
        campaign's ``[analysis] coverage`` (0.95) and ``confidence`` (1 - alpha).

    Returns
    -------
    Analysis
        Frozen; ``to_json()`` is what ``metrics.json`` holds.
    """
    given = Path(folder)
    if not given.is_dir():
        raise CampaignConfigError(f"{given}: not a campaign folder (no such directory)")
    if jobs < 1:
        raise ValueError(f"jobs must be at least 1, got {jobs}")
    # Every path in the Analysis is relative to the campaign folder, whatever the working
    # directory and however the folder was given: work from its absolute form (not resolved,
    # so a symlinked folder keeps its name), and strip it from messages (process_file).
    folder = Path(os.path.abspath(given))
    toml = folder / CAMPAIGN_FILE
    config = load_campaign_config(given / CAMPAIGN_FILE) if toml.exists() else CampaignConfig()
    with speed_axis.using(config.speed_axis):  # every speed printed in the campaign's unit
        return _analyse(folder, given, toml, config, jobs=jobs, observer=observer, alpha=alpha,
                        progress=progress, limits=limits, coverage=coverage,
                        confidence=confidence)


def _analyse(folder: Path, given: Path, toml: Path, config: CampaignConfig, *, jobs: int,
             observer: ObserverParams | None, alpha: float | None,
             progress: Callable[[int, int], None] | None, limits: Path | str | None,
             coverage: float | None, confidence: float | None) -> Analysis:
    """The body of :func:`run_analysis`, on the campaign's speed axis."""
    observer = config.observer if observer is None else observer
    table = campaign_limits(config, folder, limits)
    settings = analysis_settings(config, alpha, table, coverage, confidence)
    device = device_info(config)
    # Photos are checked before any trial is read: a bad one fails in a second.
    photos = checked_photos(getattr(config.campaign, "photos", None) or (), folder, toml)
    files = [Path(p) for p in discover_trial_files(folder)]
    total = len(files)
    outcomes: list[TrialOutcome] = []
    rejected: list[RejectedInput] = []
    companions: dict[Path, Companions] = {}  # each trial file's, as it is analysed

    def take(path: Path, item: TrialOutcome | RejectedInput, hashed: Companions) -> None:
        (rejected if isinstance(item, RejectedInput) else outcomes).append(item)  # type: ignore[arg-type]
        companions[path] = hashed
        if progress is not None:
            progress(len(companions), total)

    def finish(skipped: list[SkippedInput]) -> Analysis:
        kept, out = reject_duplicates(outcomes, rejected)
        rejected_paths = {r.path for r in out}
        inputs = []
        if toml.exists():
            inputs.append(InputFile(toml.name, sha256(toml), "configuration"))
        inputs.extend(InputFile(name, sha, "photo") for name, sha in photos)
        if table is not None:  # a lab's limits table: an input the verdicts depend on
            inputs.append(InputFile(path_in_campaign(os.path.abspath(table.file), folder),
                                    table.sha256, "limits"))
        sha_of = {o.result.source_file: o.result.sha256 for o in kept}
        for path in files:
            rel = path_in_campaign(path, folder)
            status = "rejected" if rel in rejected_paths else "analysed"
            inputs.append(InputFile(rel, sha_of.get(rel) or sha256(folder / rel), status))
            inputs.extend(InputFile(name, sha, status) for name, sha in companions[path])
        first = min(kept, key=lambda o: table_order(o.result), default=None)
        # The parameters the trials were analysed with (the reader resolves campaign.toml
        # against the file's own), from the first trial in table order; else campaign.toml's.
        actuator, controller = config.actuator, config.controller
        if first is not None:
            actuator, controller = first.actuator, first.controller
        missing = missing_trials(config, files)
        # whose region (and actuator) each trial not analysed concerns: its [trials] row
        listed = {name: listed_trial(config, name) for name in (*missing, *rejected_paths)}
        return assemble(kept, out,
                        parameters=AnalysisParameters(actuator, controller, observer, settings,
                                                      device),
                        campaign=campaign_info(config, folder,
                                                tuple(name for name, _ in photos)),
                        files=CampaignFiles(inputs, skipped, missing, listed),
                        limits=table,
                        application=getattr(config, "application", None),
                        actuators=getattr(config, "actuators", None) or None)

    # This process and jobs - 1 workers read and analyse whole files (reading, decoding MCAP,
    # is most of the work); assemble() puts the outcomes in table order, so jobs never
    # changes the result (trial_pool: how the files are shared).
    process_files(files, folder, (config, observer, settings, table, device), jobs, take)
    analysis = finish(_skipped(folder))
    from ..plan.plan import plan_tests  # the report's "Next tests": the plan lives in the record

    from ..observer_scores.observer_sources import observer_sources

    parameters = dataclasses.replace(analysis.parameters,
                                     observer_sources=observer_sources(observer, config))
    analysis = dataclasses.replace(analysis, settings=settings_rows(config),
                                   parameters=parameters, speed_axis=config.speed_axis)
    return dataclasses.replace(analysis, plan=plan_tests(analysis, folder=folder,
                                                         name=folder.name))


#: The public name of the campaign runner (``iso15066_report.assessment.campaign.pipeline.analyze``; the rules in
#: :mod:`.compliance` never import this module, so the import graph has no cycle).
analyze = run_analysis
