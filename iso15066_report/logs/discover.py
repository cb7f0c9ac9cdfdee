"""A campaign folder: find its trial files and read them one at a time."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

from ..errors import LogFormatError
from .campaign import CAMPAIGN_FILE, CampaignConfig, load_campaign_config, trial_stem
from .csv_format import FORCE_SUFFIX
from .reader import read_trial
from .trial import Trial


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
_LOOK_ALIKE = (".mcap", ".csv")


#: A trial's pressure map beside it (:mod:`iso15066_report.logs.pressure_map`): read with the trial.
PRESSURE_SUFFIX = ".pressure.csv"


def _is_trial_name(name: str) -> bool:
    return name.endswith(".mcap") or (name.endswith(".csv") and not name.endswith(FORCE_SUFFIX)
                                      and not name.endswith(PRESSURE_SUFFIX))


def discover_trial_files(folder: Path) -> list[Path]:
    """Trial files of a campaign folder, sorted by name: ``*.mcap`` and ``NAME.csv``
    (not ``NAME.force.csv``, the device half of a CSV pair, nor ``NAME.pressure.csv``, a
    trial's pressure map). Hidden files are skipped
    (and named by :func:`skipped_files`, with every other look-alike that is not read)."""
    folder = Path(folder)
    found = []
    for path in folder.iterdir():
        name = path.name
        if name.startswith(".") or not path.is_file():
            continue
        if _is_trial_name(name):
            found.append(path)
    return sorted(found, key=lambda p: p.name)


def skipped_files(folder: Path) -> list[SkippedFile]:
    """Files that look like trials (``.mcap``/``.csv`` in any letter case, anywhere below
    ``folder``) but are not read, sorted by path, each with the reason:

    - the suffix in other letters (``RUN.MCAP``, ``run.Csv``): rename to read it;
    - in a subfolder: only the campaign folder's own files are read;
    - hidden (``.run.mcap``) or not a regular file;
    - a device file ``NAME.force.csv`` without its control file ``NAME.csv``;
    - a pressure map ``NAME.pressure.csv`` without its trial.

    (The reverse, ``NAME.csv`` without ``NAME.force.csv``, is read and rejected naming the
    missing file.) Paths are relative to ``folder`` with ``/``.
    """
    folder = Path(folder)
    out: list[SkippedFile] = []
    for path in sorted(folder.rglob("*")):
        name = path.name
        if not name.lower().endswith(_LOOK_ALIKE):
            continue
        rel = path.relative_to(folder).as_posix()
        if len(path.relative_to(folder).parts) > 1:
            reason = "in a subfolder: only the files of the campaign folder itself are read"
        elif name.startswith("."):
            reason = "a hidden file (its name starts with '.')"
        elif not path.is_file():
            reason = "not a regular file"
        elif not name.endswith(_LOOK_ALIKE):
            wanted = ".mcap" if name.lower().endswith(".mcap") else ".csv"
            reason = (f"the suffix {name[-len(wanted):]!r} is not {wanted!r}: rename the file "
                      "to have it read")
        elif name.endswith(FORCE_SUFFIX) and not path.with_name(
                name[: -len(FORCE_SUFFIX)] + ".csv").is_file():
            reason = (f"a device file without its control file "
                      f"'{name[: -len(FORCE_SUFFIX)]}.csv'")
        elif name.endswith(PRESSURE_SUFFIX) and not any(path.with_name(
                name[: -len(PRESSURE_SUFFIX)] + ext).is_file() for ext in (".csv", ".mcap")):
            reason = (f"a pressure map without its trial "
                      f"'{name[: -len(PRESSURE_SUFFIX)]}.csv' or '.mcap'")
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
    campaign's single unnamed ``[actuator]``; ``speed_rpm`` [rpm] the commanded motor speed.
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
    return ListedTrial(file_name, entry.body_region, float(entry.speed_rpm), actuator)


def missing_trials(config: CampaignConfig, files: list[Path]) -> list[str]:
    """Keys of ``[trials]`` whose file is not among ``files`` (by name, else by stem, the
    lookup of :meth:`CampaignConfig.trial_entry`), sorted."""
    names = {p.name for p in files}
    stems = {trial_stem(p.name) for p in files}
    return sorted(key for key in config.trials
                  if key not in names and trial_stem(key) not in stems)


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
