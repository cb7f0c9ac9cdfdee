"""A campaign folder: find its trial files and read them one at a time."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

from ..errors import LogFormatError
from .campaign import CAMPAIGN_FILE, CampaignConfig, load_campaign_config
from .csv_format import FORCE_SUFFIX
from .reader import read_trial
from .trial import Trial


@dataclass(frozen=True)
class RejectedFile:
    """A trial file that could not be read, and why (shown in the report and on the terminal)."""

    path: str
    reason: str


def discover_trial_files(folder: Path) -> list[Path]:
    """Trial files of a campaign folder, sorted by name: ``*.mcap`` and ``NAME.csv``
    (not ``NAME.force.csv``, the device half of a CSV pair). Hidden files are skipped."""
    folder = Path(folder)
    found = []
    for path in folder.iterdir():
        name = path.name
        if name.startswith(".") or not path.is_file():
            continue
        if name.endswith(".mcap") or (name.endswith(".csv") and not name.endswith(FORCE_SUFFIX)):
            found.append(path)
    return sorted(found, key=lambda p: p.name)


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
