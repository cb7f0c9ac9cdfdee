"""Which actuator and controller parameters a trial is analysed with.

The actuator is the one the trial names (its ``[trials]`` row's, else its file's ``iso15066``
record's) among campaign.toml's ``[actuators.NAME]``, else the single ``[actuator]``; an explicit
section wins over the parameters the file embeds. A trial analysed with another actuator's
parameters than its file records is flagged (:attr:`ChosenParams.mismatch`), never passed
silently; a controller difference is a warning.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, NamedTuple

from ...core.actuator.model import ActuatorParams, ControllerParams
from ...errors import LogFormatError
from ..campaign.campaign import CampaignConfig
from ..campaign.campaign_params import check_params
from ..recordings.metadata import METADATA_NAME, params_from_record


class ChosenParams(NamedTuple):
    """The parameters a trial is analysed with, and what choosing them found."""

    name: str | None
    """The ``[actuators.NAME]`` chosen (None: the single ``[actuator]``)."""
    actuator: ActuatorParams
    controller: ControllerParams
    warnings: list[str]
    """Where campaign.toml overrides the file's controller values."""
    mismatch: str
    """The file's record names another actuator, or other actuator parameters (else empty)."""


def _params_diff(embedded: Any, configured: Any) -> list[str]:
    """``"name recorded -> analysed"`` for each parameter the two sets give differently."""
    return [f"{f.name} {getattr(embedded, f.name)!r} -> {getattr(configured, f.name)!r}"
            for f in dataclasses.fields(type(configured))
            if getattr(embedded, f.name) != getattr(configured, f.name)]


def named_actuator(path: Path, record: dict[str, str] | None, config: CampaignConfig) -> str | None:
    """The actuator a trial file names: its ``[trials]`` row's ``actuator`` (which wins), else
    its record's (None: it names none). Read before the signals are decoded, so it raises
    nothing: a missing or bad metadata record is named later, after the format's errors."""
    row = config.trial_entry(path.name)
    if row is not None and row.actuator is not None:
        return row.actuator
    return (record.get("actuator") or None) if record else None


def choose_params(
    config: CampaignConfig, record: dict[str, str] | None, path: str, named: str | None
) -> ChosenParams:
    """The trial's actuator (name, parameters), controller, warnings and actuator mismatch.

    The actuator is the one the trial names (``named``, from its ``[trials]`` row or its
    record) among ``[actuators.NAME]``, else the single ``[actuator]``. An explicit
    section wins over the file's embedded parameters; when the file's record names another
    actuator or other actuator parameters than the trial is analysed with, the mismatch is
    returned (the trial is flagged: a trial analysed with another actuator's parameters never
    passes silently); a controller difference is a warning.
    """
    warnings: list[str] = []
    mismatch = ""
    recorded_name = None if record is None else (record.get("actuator") or None)
    try:
        # A record's actuator name assigns the trial only among named actuators; with the
        # single unnamed [actuator] it is analysed with that (its parameters still compared).
        name, configured_actuator = config.actuator_for(
            named if config.actuators else None, path)
    except ValueError as error:  # CampaignConfigError: names the trial and the known ones
        raise LogFormatError(str(error)) from error
    chosen: list[Any] = []
    for section, cls in (("actuator", ActuatorParams), ("controller", ControllerParams)):
        configured = configured_actuator if section == "actuator" else config.controller
        explicit = section in config.explicit_sections or (
            section == "actuator" and bool(config.actuators))
        embedded = None
        if record:
            try:  # the file's own parameters pass the checks of campaign.toml's
                embedded = params_from_record(record, section, cls)
                if embedded is not None and not explicit:
                    check_params(section, embedded, f"'{METADATA_NAME}' metadata record")
            except (ValueError, TypeError) as error:  # CampaignConfigError is a ValueError
                raise LogFormatError(f"{path}: bad {error}") from error
        if explicit or embedded is None:
            if embedded is not None and embedded != configured:
                diffs = ", ".join(_params_diff(embedded, configured))
                where = (f"[actuators.{name}]" if section == "actuator" and name is not None
                         else f"[{section}]")
                if section == "actuator":
                    mismatch = (f"the file's '{METADATA_NAME}' record holds other actuator "
                                f"parameters than {where} of campaign.toml it is analysed "
                                f"with: {diffs} (recorded -> analysed): is it this "
                                "actuator's trial?")
                else:
                    warnings.append(f"{path}: {where} of campaign.toml overrides the file's "
                                    f"values: {diffs}")
            chosen.append(configured)
        else:
            chosen.append(embedded)
    if recorded_name is not None and name is not None and recorded_name != name and not mismatch:
        mismatch = (f"the file's '{METADATA_NAME}' record names actuator {recorded_name!r}, "
                    f"but it is analysed with [actuators.{name}]: is it this actuator's trial?")
    return ChosenParams(name, chosen[0], chosen[1], warnings, mismatch)
