"""A campaign folder: find its trial files and read them one at a time."""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

from ...errors import LogFormatError
from .campaign import CAMPAIGN_FILE, CampaignConfig, load_campaign_config, trial_stem
from ..recordings.csv_format import FORCE_SUFFIX
from .reader import read_trial
from ..recordings.rosbag2_bag import is_bag_folder, looks_like_unclosed_bag
from ..recordings.trial import Trial


@dataclass(frozen=True)
class RejectedFile:
    """A trial file that could not be read, and why (shown in the report and on the terminal)."""

    path: str
    reason: str


@dataclass(frozen=True)
class SkippedFile:
    """A file that looks like a trial file but is not read, and why (named in the report and
    on the terminal, never dropped silently)."""

    path: str
    reason: str


#: At most this many skipped files are listed (a folder of backups could hold thousands).
MAX_SKIPPED_LISTED = 200
_LOOK_ALIKE = (".mcap", ".csv", ".db3")


#: A trial's pressure map beside it (:mod:`iso15066_report.io.recordings.pressure_map`): read with the trial.
PRESSURE_SUFFIX = ".pressure.csv"


def path_in_campaign(path: str | Path, folder: Path) -> str:
    """How the package names a file of a campaign in its outputs: relative to the folder.

    Parameters
    ----------
    path : str or Path
        The file, absolute (or relative to the same base as ``folder``).
    folder : Path
        The campaign folder, absolute.

    Returns
    -------
    str
        ``path`` relative to ``folder`` with POSIX separators (``"bags/t1.mcap"`` on every
        system); the file name alone when ``path`` is not under ``folder``.

    >>> folder = Path("/lab/c1")
    >>> path_in_campaign("/lab/c1/bags/t1.mcap", folder), path_in_campaign("/x/t.csv", folder)
    ('bags/t1.mcap', 't.csv')
    """
    p = Path(path)
    try:
        return p.relative_to(folder).as_posix()
    except ValueError:
        return p.name


def _is_trial_name(name: str) -> bool:
    return name.endswith(".mcap") or (name.endswith(".csv") and not name.endswith(FORCE_SUFFIX)
                                      and not name.endswith(PRESSURE_SUFFIX))


def _is_device_only(path: Path) -> bool:
    """``NAME.force.csv`` without ``NAME.csv``: a device-only trial (force, no motor signals)."""
    name = path.name
    return name.endswith(FORCE_SUFFIX) and not path.with_name(
        name[: -len(FORCE_SUFFIX)] + ".csv").exists()


def discover_trial_files(folder: Path) -> list[Path]:
    """Trial files of a campaign folder, sorted by name: ``*.mcap`` and ``NAME.csv``
    (not ``NAME.force.csv``, the device half of a CSV pair, unless it stands alone: then a
    device-only trial; nor ``NAME.pressure.csv``, a trial's pressure map), and rosbag2 bag folders (:func:`.rosbag2_bag.is_bag_folder`: one
    trial each, named by the folder). Hidden files are skipped
    (and named by :func:`skipped_files`, with every other look-alike that is not read)."""
    folder = Path(folder)
    found = []
    for path in folder.iterdir():
        name = path.name
        if is_bag_folder(path):
            found.append(path)
            continue
        if name.startswith(".") or not path.is_file():
            continue
        if _is_trial_name(name) or _is_device_only(path):
            found.append(path)
    return sorted(found, key=lambda p: p.name)


def _subfolder_reason(folder: Path, path: Path) -> str | None:
    """Why a look-alike below the campaign folder is not read (None: it is part of a bag,
    read as the bag's trial)."""
    top = folder / path.relative_to(folder).parts[0]
    if is_bag_folder(top) and len(path.relative_to(folder).parts) == 2:
        return None  # a bag's storage file: the bag is the trial
    if looks_like_unclosed_bag(path.parent):
        return ("in a folder with rosbag2 storage files but no metadata.yaml (a recording "
                "that was not closed): 'ros2 bag reindex' on the folder writes it")
    return ("in a subfolder: only the campaign folder's own files and rosbag2 bag folders "
            "(a folder with metadata.yaml, directly in the campaign folder) are read; move "
            "the trial files into the campaign folder")


#: The manifest this package writes beside its outputs (:mod:`iso15066_report.report.outputs`)
#: and the tables it writes there, the only files :func:`is_own_output` can leave out.
OUTPUT_MANIFEST = "manifest.json"
OUTPUT_TABLES = ("impacts.csv", "regions.csv", "plan.csv", "tune.csv", "fleet.csv")


def is_own_output(path: Path) -> bool:
    """True when ``path`` is a file this package wrote (``impacts.csv`` of a report folder
    inside the campaign folder): listed with its SHA-256 in the ``manifest.json`` beside it
    that says ``"written_by": "iso15066-report"``. A manifest cannot hide a trial: only one of
    :data:`OUTPUT_TABLES` whose bytes match the listed SHA-256 is left out of the look-alikes."""
    manifest = path.parent / OUTPUT_MANIFEST
    if path.name not in OUTPUT_TABLES or not manifest.is_file() or not path.is_file() or manifest.stat().st_size > 1 << 20:
        return False
    try:
        record = json.loads(manifest.read_text(encoding="utf-8"))
        listed = {f["path"]: f["sha256"] for f in record.get("files", ())}
    except (OSError, ValueError, TypeError, KeyError, AttributeError):
        return False
    if record.get("written_by") != "iso15066-report" or path.name not in listed:
        return False
    if path.stat().st_size > 1 << 28:
        return False
    return hashlib.sha256(path.read_bytes()).hexdigest() == listed[path.name]


def skipped_files(folder: Path) -> list[SkippedFile]:
    """Files that look like trials (``.mcap``/``.csv`` in any letter case, anywhere below
    ``folder``) but are not read, sorted by path, each with the reason:

    - the suffix in other letters (``RUN.MCAP``, ``run.Csv``): rename to read it;
    - in a subfolder: only the campaign folder's own files are read;
    - hidden (``.run.mcap``) or not a regular file;
    - a pressure map ``NAME.pressure.csv`` without its trial.

    Every one of them keeps the campaign from a PASS (a trial moved out of sight might have
    failed). Files this package wrote (:func:`is_own_output`) are not look-alikes. This is the
    one place that decides what a look-alike is.

    (The reverse, ``NAME.csv`` without ``NAME.force.csv``, is read and rejected naming the
    missing file.) Paths are relative to ``folder`` with ``/``.
    """
    folder = Path(folder)
    out: list[SkippedFile] = []
    for path in sorted(folder.rglob("*")):
        name = path.name
        if not name.lower().endswith(_LOOK_ALIKE) or is_own_output(path):
            continue
        rel = path.relative_to(folder).as_posix()
        if len(path.relative_to(folder).parts) > 1:
            reason = _subfolder_reason(folder, path)
            if reason is None:
                continue
        elif name.startswith("."):
            reason = "a hidden file (its name starts with '.')"
        elif not path.is_file():
            reason = "not a regular file"
        elif not name.endswith(_LOOK_ALIKE):
            wanted = ".mcap" if name.lower().endswith(".mcap") else ".csv"
            reason = (f"the suffix {name[-len(wanted):]!r} is not {wanted!r}: rename the file "
                      "to have it read")
        elif name.endswith(PRESSURE_SUFFIX) and not any(path.with_name(
                name[: -len(PRESSURE_SUFFIX)] + ext).is_file()
                for ext in (".csv", ".mcap", FORCE_SUFFIX)) \
                and not is_bag_folder(path.with_name(name[: -len(PRESSURE_SUFFIX)])):
            reason = (f"a pressure map without its trial "
                      f"'{name[: -len(PRESSURE_SUFFIX)]}.csv', '.mcap' or bag folder")
        else:
            continue
        out.append(SkippedFile(rel, reason))
    if len(out) > MAX_SKIPPED_LISTED:
        more = len(out) - MAX_SKIPPED_LISTED
        out = out[:MAX_SKIPPED_LISTED] + [SkippedFile(
            "...", f"and {more} more look-alike files not read (only the first "
                   f"{MAX_SKIPPED_LISTED} are listed)")]
    return out


@dataclass(frozen=True)
class ListedTrial:
    """What campaign.toml ``[trials]`` says of one trial file, for a trial that was not
    analysed (absent or rejected): whose region and speed its missing data concern.

    ``actuator`` is the named actuator (``[actuators.NAME]``) it was run with, None for the
    campaign's single unnamed ``[actuator]``; ``speed_rpm`` the speed on the campaign's axis
    ([rpm] the commanded motor speed, or [mm/s] the contact speed).
    """

    file: str
    body_region: str
    speed_rpm: float
    actuator: str | None


def listed_trial(config: CampaignConfig, file_name: str) -> ListedTrial | None:
    """The ``[trials]`` row of ``file_name`` (by name, else by stem) as a :class:`ListedTrial`,
    or None when the table does not list it (its region is then unknown)."""
    entry = config.trial_entry(Path(file_name).name)
    if entry is None:
        return None
    actuator, _ = config.actuator_for(entry.actuator, file_name)
    return ListedTrial(file_name, entry.body_region, entry.speed, actuator)


def missing_trials(config: CampaignConfig, files: list[Path]) -> list[str]:
    """Keys of ``[trials]`` whose file is not among ``files`` (by name, else by stem, the
    lookup of :meth:`CampaignConfig.trial_entry`), sorted."""
    names = {p.name for p in files}
    stems = {trial_stem(p.name) for p in files}
    bags = {p.name for p in files if p.is_dir()}
    return sorted(key for key in config.trials
                  if key not in names and trial_stem(key) not in stems
                  and key.split("/", 1)[0] not in bags)


def campaign_config(folder: Path) -> CampaignConfig:
    """The folder's ``campaign.toml`` (defaults when there is none)."""
    path = Path(folder) / CAMPAIGN_FILE
    return load_campaign_config(path) if path.exists() else CampaignConfig()


def iter_campaign(folder: Path, config: CampaignConfig | None = None) -> Iterator[Trial | RejectedFile]:
    """Every trial of ``folder`` in file order, read one at a time (memory per trial, not per
    folder). A bad trial file yields a :class:`RejectedFile`; a bad ``campaign.toml`` raises
    :class:`~iso15066_report.errors.CampaignConfigError` before anything is read."""
    config = config if config is not None else campaign_config(folder)
    for path in discover_trial_files(folder):
        try:
            yield read_trial(path, config)
        except LogFormatError as error:
            yield RejectedFile(path=path.name, reason=str(error))
