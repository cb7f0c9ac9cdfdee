"""The campaign runner: :func:`analyze` (also ``iso15066_report.analyze``).

Read campaign.toml and the settings, then every trial file (:func:`.trial_files.process_file`:
one trial, pure, :func:`.trial_analysis.analyze_trial`; in this process or in ``jobs`` worker
processes, in batches), list every input with its SHA-256, and put the outcomes together per
region (:func:`.aggregate.assemble`: fits, speeds, energy model, observer aggregates, verdicts;
each region independent of the others, so also in the workers, results in a fixed order),
with the next tests (:mod:`.plan`). The result does not depend on ``jobs``.
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import hashlib
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable, Sequence

import numpy as np

from . import force_filter
from . import metrics
from ..errors import CampaignConfigError
from ..logs import CAMPAIGN_FILE, CampaignConfig, load_campaign_config
from ..logs.csv_format import force_csv_path
from ..logs.discover import discover_trial_files, listed_trial, missing_trials, skipped_files
from ..logs.pressure_map import pressure_map_path
from ..logs.settings_table import settings_rows
from ..observers.estimators import ObserverParams
from ..record import (
    Analysis, AnalysisSettings, CampaignInfo, DeviceInfo, InputFile, RegionResult,
    RejectedInput, SkippedInput, Trace,
)
from ..standard.iso import LIMITS, LimitsTable, load_limits
from .aggregate import _table_order, assemble
from .tolerance import DEFAULT_COVERAGE
from .trial_analysis import TrialOutcome
from .trial_files import _relative, process_file, reject_duplicates


def _sha256(path: Path) -> str:
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError:
        return ""


def _campaign_info(config: CampaignConfig, folder: Path) -> CampaignInfo:
    info = getattr(config, "campaign", None)
    campaign_id = str(getattr(info, "id", "") or folder.name)
    device = str(getattr(info, "device", ""))
    fields = tuple((name, str(getattr(info, name))) for name in ("operator", "site", "date",
                                                                   "notes")
                   if getattr(info, name, ""))
    date = str(getattr(info, "date", "")) or None
    return CampaignInfo(campaign_id, device, fields, folder.name, None, None, date)


def _settings(config: CampaignConfig, alpha: float | None,
              limits: LimitsTable | None = None, coverage: float | None = None,
              confidence: float | None = None) -> AnalysisSettings:
    """The analysis settings: the arguments where given, else campaign.toml ``[analysis]``;
    the tolerance bound's confidence defaults to 1 - alpha (issue 9)."""
    section = getattr(config, "analysis", None)
    table = limits if limits is not None else LIMITS
    alpha = float(alpha if alpha is not None else getattr(section, "alpha", 0.1))
    if coverage is None:
        coverage = getattr(section, "coverage", None)
    if confidence is None:
        confidence = getattr(section, "confidence", None)
    return AnalysisSettings(
        alpha=alpha,
        threshold_fraction=float(getattr(section, "force_threshold_fraction",
                                         metrics.THRESHOLD_FRACTION)),
        noise_factor=float(getattr(section, "noise_multiple", metrics.NOISE_FACTOR)),
        decision_rule=str(getattr(section, "decision_rule", "guarded acceptance")),
        energy_model_correction=bool(getattr(section, "energy_model_correction", False)),
        head_transient_limit=str(getattr(section, "head_transient_limit", "quasi-static")),
        limits_edition=table.edition,
        limits_file=Path(table.file).name,
        limits_sha256=table.sha256,
        coverage=float(coverage if coverage is not None else DEFAULT_COVERAGE),
        confidence=float(confidence if confidence is not None else 1.0 - alpha),
        **_force_filter_settings(section),
    )


def _force_filter_settings(section: object) -> dict[str, object]:
    """The force filter fields of :class:`AnalysisSettings` from ``[analysis]`` (the order
    defaults to :data:`force_filter.DEFAULT_ORDER` for a Butterworth)."""
    kind = str(getattr(section, "force_filter", force_filter.NONE))
    given = "force_filter" in getattr(section, "model_fields_set", ())
    butterworth = kind == force_filter.BUTTERWORTH
    order = getattr(section, "force_filter_order", None)
    return {
        "force_filter": kind,
        "force_filter_order": (int(order) if order is not None else force_filter.DEFAULT_ORDER)
        if butterworth else None,
        "force_filter_cutoff": (float(getattr(section, "force_filter_cutoff_hz"))
                                if butterworth else None),
        "force_filter_source": "campaign.toml [analysis]" if given else "package default",
    }


_WORKER_STATE: tuple[CampaignConfig, ObserverParams, AnalysisSettings, LimitsTable | None,
                     DeviceInfo] | None = None
"""A pool worker's campaign configuration, observer gains, settings, limits table and device
(set once per worker)."""


def _init_worker(config: CampaignConfig, observer: ObserverParams,
                 settings: AnalysisSettings, limits: LimitsTable | None = None,
                 device: DeviceInfo = DeviceInfo()) -> None:
    """Pool initializer: keep what every trial of the campaign shares in the worker."""
    global _WORKER_STATE
    _WORKER_STATE = (config, observer, settings, limits, device)


def _process_in_worker(path: Path) -> TrialOutcome | RejectedInput:
    """:func:`process_file` in a pool worker, with the configuration :func:`_init_worker` kept."""
    assert _WORKER_STATE is not None, "worker started without _init_worker"
    return process_file(path, *_WORKER_STATE)


@dataclass(frozen=True)
class _PackedTrace:
    """A :class:`Trace` on its way back from a worker: the four series as one float64 array
    (pickled as bytes, not as 1,600 float objects); :meth:`unpack` gives the same Trace."""

    trace: Trace  # with empty series
    series: np.ndarray  # time, measured torque, simple and HOSM estimates, one row each

    @staticmethod
    def of(trace: Trace) -> "_PackedTrace":
        series = np.array([trace.time, trace.measured_torque, trace.simple_estimate,
                           trace.hosm_estimate], dtype=np.float64)
        return _PackedTrace(dataclasses.replace(trace, time=(), measured_torque=(),
                                                simple_estimate=(), hosm_estimate=()), series)

    def unpack(self) -> Trace:
        time, measured, simple, hosm = (tuple(row) for row in self.series.tolist())
        return dataclasses.replace(self.trace, time=time, measured_torque=measured,
                                   simple_estimate=simple, hosm_estimate=hosm)


def _process_batch(paths: Sequence[Path]) -> list[TrialOutcome | RejectedInput]:
    """:func:`_process_in_worker` over consecutive trial files, traces packed for the trip back
    (fewer, larger messages: the pool's per-task cost is paid by the parent process, on the
    cores the workers need)."""
    out = []
    for path in paths:
        item = _process_in_worker(path)
        if isinstance(item, TrialOutcome) and item.trace is not None:
            item = dataclasses.replace(item, trace=_PackedTrace.of(item.trace))  # type: ignore[arg-type]
        out.append(item)
    return out


def _batches(files: Sequence[Path], jobs: int) -> list[list[Path]]:
    """``files`` in consecutive batches: about 32 per worker (a worker idles at most one
    batch at the end), at most 8 files each."""
    size = max(1, min(8, len(files) // (32 * jobs)))
    return [list(files[k : k + size]) for k in range(0, len(files), size)]


def device_info(config: CampaignConfig) -> DeviceInfo:
    """The :class:`DeviceInfo` of ``campaign.toml [device]`` (SI: N, Pa, N/m)."""
    d = config.device
    return DeviceInfo(
        name=d.name or config.campaign.device, serial=d.serial,
        calibration_date=d.calibration_date, certificate=d.certificate,
        force_uncertainty=d.force_uncertainty_N,
        force_uncertainty_percent=d.force_uncertainty_percent,
        pressure_uncertainty=(None if d.pressure_uncertainty_N_per_cm2 is None
                              else d.pressure_uncertainty_N_per_cm2 * 1.0e4),
        pressure_uncertainty_percent=d.pressure_uncertainty_percent,
        spring_rates=tuple((k, v * 1.0e3) for k, v in sorted(d.spring_rate_N_per_mm.items())),
        pads=tuple(sorted(d.pad.items())),
    )


def campaign_limits(config: CampaignConfig, folder: Path,
                    limits: Path | str | None = None) -> LimitsTable | None:
    """The limits table of a run: ``limits`` (``--limits``), else ``[analysis] limits``
    (relative to the campaign folder), else None (the package's table)."""
    if limits is not None:
        return load_limits(limits)
    named = getattr(config.analysis, "limits", None)
    if named:
        return load_limits(folder / named)
    return None


@dataclass(frozen=True)
class _SideInputs:
    """What the inputs list needs besides the trials' outcomes: each trial file's companions
    (device CSV, pressure map) as (relative path, SHA-256), and the files not read."""

    companions: dict[Path, list[tuple[str, str]]]
    skipped: list[SkippedInput]


def _side_inputs(folder: Path, files: Sequence[Path]) -> _SideInputs:
    companions: dict[Path, list[tuple[str, str]]] = {}
    for path in files:
        found = [force_csv_path(path)] if path.suffix == ".csv" else []
        found.append(pressure_map_path(path))
        companions[path] = [(_relative(c, folder), _sha256(c)) for c in found if c.exists()]
    return _SideInputs(companions, [SkippedInput(f.path, f.reason)
                                    for f in skipped_files(folder)])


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
        Worker processes for the trials (1: in this process). The result does not depend on it.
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
    observer = config.observer if observer is None else observer
    table = campaign_limits(config, folder, limits)
    settings = _settings(config, alpha, table, coverage, confidence)
    device = device_info(config)
    files = [Path(p) for p in discover_trial_files(folder)]
    total = len(files)
    outcomes: list[TrialOutcome] = []
    rejected: list[RejectedInput] = []

    def take(done: int, item: TrialOutcome | RejectedInput) -> None:
        (rejected if isinstance(item, RejectedInput) else outcomes).append(item)  # type: ignore[arg-type]
        if progress is not None:
            progress(done, total)

    def finish(side: _SideInputs, region_map: Callable[..., Iterable[RegionResult]]) -> Analysis:
        kept, out = reject_duplicates(outcomes, rejected)
        rejected_paths = {r.path for r in out}
        inputs = []
        if toml.exists():
            inputs.append(InputFile(toml.name, _sha256(toml), "configuration"))
        if table is not None:  # a lab's limits table: an input the verdicts depend on
            inputs.append(InputFile(_relative(os.path.abspath(table.file), folder),
                                    table.sha256, "limits"))
        sha_of = {o.result.source_file: o.result.sha256 for o in kept}
        for path in files:
            rel = _relative(path, folder)
            status = "rejected" if rel in rejected_paths else "analysed"
            inputs.append(InputFile(rel, sha_of.get(rel) or _sha256(folder / rel), status))
            inputs.extend(InputFile(name, sha, status) for name, sha in side.companions[path])
        first = min(kept, key=lambda o: _table_order(o.result), default=None)
        # The parameters the trials were analysed with (the reader resolves campaign.toml
        # against the file's own), from the first trial in table order; else campaign.toml's.
        actuator, controller = config.actuator, config.controller
        if first is not None:
            actuator, controller = first.actuator, first.controller
        missing = missing_trials(config, files)
        # whose region (and actuator) each trial not analysed concerns: its [trials] row
        listed = {name: listed_trial(config, name) for name in (*missing, *rejected_paths)}
        return assemble(kept, out, actuator=actuator, controller=controller,
                        observer=observer, settings=settings,
                        campaign=_campaign_info(config, folder), inputs=inputs,
                        skipped=side.skipped, missing_trials=missing, listed=listed,
                        limits=table, device=device,
                        application=getattr(config, "application", None),
                        region_map=region_map,
                        actuators=getattr(config, "actuators", None) or None)

    if jobs == 1 or total <= 1:
        for done, path in enumerate(files, start=1):
            take(done, process_file(path, config, observer, settings, table, device))
        analysis = finish(_side_inputs(folder, files), map)
    else:
        # Reading (decoding MCAP) is most of the work, so each worker reads and analyses whole
        # files; results are put back in file order by assemble(), so jobs never changes them.
        # The configuration (its [trials] table can be large) goes to each worker once, through
        # the pool initializer; a task carries only paths: a batch of consecutive trial files
        # (the pool's cost per task is paid by this process, on the cores the workers need).
        # While they run, this process hashes the companion files and lists the files not
        # read; then the regions are assessed in the workers too (they are independent).
        with cf.ProcessPoolExecutor(max_workers=min(jobs, total), initializer=_init_worker,
                                    initargs=(config, observer, settings, table,
                                              device)) as pool:
            futures = [pool.submit(_process_batch, batch) for batch in _batches(files, jobs)]
            side = _side_inputs(folder, files)
            done = 0
            for future in cf.as_completed(futures):
                for item in future.result():
                    if isinstance(item, TrialOutcome) and isinstance(item.trace, _PackedTrace):
                        item = dataclasses.replace(item, trace=item.trace.unpack())
                    done += 1
                    take(done, item)
            analysis = finish(side, pool.map)
    from .plan import plan_tests  # the report's "Next tests": the plan lives in the record

    return dataclasses.replace(analysis, plan=plan_tests(analysis, folder=folder,
                                                         name=folder.name),
                               settings=settings_rows(config))


#: The public name of the campaign runner (``iso15066_report.analysis.pipeline.analyze``; the rules in
#: :mod:`.compliance` never import this module, so the import graph has no cycle).
analyze = run_analysis
