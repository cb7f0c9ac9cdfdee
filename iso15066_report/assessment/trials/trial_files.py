"""One trial file of a campaign: read it (and its pressure map), analyse it, or reject it with
a one-line reason naming the file; duplicate recordings under other names rejected.
"""

from __future__ import annotations

import dataclasses
import os
import warnings
from pathlib import Path
from typing import Sequence

from ...errors import CampaignConfigError, ReportError
from ...io import CampaignConfig, read_trial
from ...io.campaign.discover import path_in_campaign
from ...input_files import inside_folder
from ...io.recordings.pressure_map import PressureMapError, pressure_map_path, read_pressure_map
from ...core.observers.estimators import ObserverParams
from ..record import AnalysisSettings, DeviceInfo, RejectedInput
from ...core.standard.iso import LimitsTable
from .trial_analysis import TrialOutcome, analyze_trial


def trial_pressure_map(path: Path, meta_map: str | None) -> Path | None:
    """The pressure map of the trial file ``path``: the one ``[trials] pressure_map`` (or the
    file's own record) names, relative to the campaign folder, else ``NAME.pressure.csv``
    beside it if present (a symlink counts as present).

    Raises
    ------
    PressureMapError
        The map lies outside the campaign folder, symlinks resolved (:func:`inside_folder`).
    """
    if meta_map is not None:
        chosen = path.parent / meta_map
    else:
        chosen = pressure_map_path(path)
        if not (chosen.exists() or chosen.is_symlink()):
            return None
    return inside_folder(chosen, path.parent, "the pressure map", PressureMapError)


def process_file(path: Path, config: CampaignConfig, observer: ObserverParams,
                 settings: AnalysisSettings, limits: LimitsTable | None = None,
                 device: DeviceInfo = DeviceInfo()) -> TrialOutcome | RejectedInput:
    """Read one trial file and analyse it; a bad file becomes a :class:`RejectedInput`.

    The rule of :func:`iso15066_report.io.iter_campaign` (a ``LogFormatError`` rejects the
    file, with its message), widened to any of the package's errors about that one file; an
    analysis that fails on bad numbers rejects it too. Paths in
    reasons are relative to the campaign folder, so the output does not depend on where it is.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")  # numpy/pandas warnings: one line each on the trial
        item = _process_file(path, config, observer, settings, limits, device)
    if isinstance(item, RejectedInput):  # one line, whatever the low-level message held
        return RejectedInput(item.path, " ".join(item.reason.split()))
    if not caught:
        return item
    notes = tuple(dict.fromkeys(f"{w.category.__name__}: {' '.join(str(w.message).split())}"
                                for w in caught))
    return dataclasses.replace(item, result=dataclasses.replace(item.result,
                                                                python_warnings=notes))


def _process_file(path: Path, config: CampaignConfig, observer: ObserverParams,
                  settings: AnalysisSettings, limits: LimitsTable | None = None,
                  device: DeviceInfo = DeviceInfo()) -> TrialOutcome | RejectedInput:
    path = Path(path)
    prefix = f"{path.parent}{os.sep}"
    try:
        trial = read_trial(path, config)
    except ReportError as error:  # LogFormatError, and any per-file error of the package
        return RejectedInput(path.name, str(error).replace(prefix, ""))
    pressure_map = None
    try:
        map_path = trial_pressure_map(path, trial.meta.pressure_map)
        if map_path is not None:
            pressure_map = read_pressure_map(map_path, path_in_campaign(map_path, path.parent))
    except ReportError as error:
        return RejectedInput(path.name, f"{path.name}: {error}".replace(prefix, ""))
    try:
        outcome = analyze_trial(trial, observer, settings, limits, device, pressure_map)
    except CampaignConfigError as error:  # a setting this file's data cannot take
        return RejectedInput(path.name, f"{path.name}: {error}".replace(prefix, ""))
    except (ReportError, ValueError, FloatingPointError) as error:
        return RejectedInput(path.name, f"{path.name}: analysis failed: {error}".replace(prefix, ""))
    warnings = tuple(w.replace(prefix, "") for w in outcome.result.warnings)
    if warnings == outcome.result.warnings:
        return outcome
    return dataclasses.replace(outcome, result=dataclasses.replace(outcome.result,
                                                                   warnings=warnings))


def reject_duplicates(outcomes: Sequence[TrialOutcome], rejected: Sequence[RejectedInput]
                      ) -> tuple[list[TrialOutcome], list[RejectedInput]]:
    """Two trial files with the same SHA-256, or the same force samples, under different
    names are one recording counted twice (or a copy relabelled): every one of them is
    rejected, naming the others, since which label is true cannot be known."""
    keep: list[TrialOutcome] = []
    out = list(rejected)
    groups: dict[str, list[str]] = {}
    for o in outcomes:
        for key in (f"file {o.result.sha256}", f"force {o.force_sha256}"):
            if key.split(" ", 1)[1]:
                groups.setdefault(key, []).append(o.result.source_file)
    for o in outcomes:
        name = o.result.source_file
        twins = sorted({other for key in (f"file {o.result.sha256}", f"force {o.force_sha256}")
                        for other in groups.get(key, []) if other != name})
        if not twins:
            keep.append(o)
            continue
        same_file = any(t.sha256 == o.result.sha256 for t in (x.result for x in outcomes)
                        if t.source_file in twins)
        what = "the same file (SHA-256)" if same_file else "the same force samples"
        out.append(RejectedInput(name, f"{name}: duplicate recording: {what} as "
                                       f"{', '.join(twins)}; each label is rejected"))
    return keep, out

