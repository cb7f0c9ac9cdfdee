"""``campaign.toml``: the parameters, mapping and per-trial table of a campaign folder.

Loaded with :func:`load_campaign_config` (validated with pydantic: unknown keys and values
outside their physical range are :class:`~iso15066_report.errors.CampaignConfigError` naming
the key) and written with :func:`~.campaign_text.campaign_toml_text` (deterministic text that loads back to an
equal config). Sections::

    [campaign]    id, device, operator, site, date, notes
    [actuator]    ActuatorParams fields (one unnamed actuator), or
    [actuators.NAME] the same fields, one table per named actuator; trials name theirs
    [controller]  ControllerParams fields
    [observer]    ObserverParams fields      [mapping]     see :mod:`.mapping`
    [analysis]    force_threshold_fraction, noise_multiple, alpha, decision_rule,
                  head_transient_limit, limits, energy_model_correction, coverage,
                  confidence, force_filter, force_filter_order, force_filter_cutoff_hz
    [device]      the measuring device: name, serial, calibration_date, certificate,
                  force_uncertainty_N or _percent, pressure_uncertainty_N_per_cm2 or _percent
                  (expanded, k = 2), spring_rate_N_per_mm and pad per body region
    [contact]     the impactor's contact geometry (face area, edge radius; the twin's maps)
    [validation]  limits of :mod:`.validate` and :mod:`.align`
    [application] description, operating_speed_rpm or operating_contact_speed, per region in
                  [application.regions.KEY] (:mod:`.application`)
    [trials."FILE"] body_region, speed_rpm or speed_mm_s, repetition, online_observer, trial_id,
                  start_time_ns, contact_area, location, peak_pressure, pressure_map,
                  actuator (for files without an ``iso15066`` record; ``actuator`` also
                  assigns a file that has one)

The sections' models are :mod:`.campaign_sections` and :mod:`.campaign_params` (the parameter
sections), the ``[trials]`` table's rules :mod:`.campaign_trials`, the one-line validation
messages :mod:`.config_messages`; this module holds the whole file (:class:`CampaignConfig`) and
its reading, :mod:`.campaign_text` its writing (:func:`~.campaign_text.campaign_toml_text`).

The rows' speeds set the campaign's speed axis (:mod:`~iso15066_report.core.standard.speed_axis`):
``speed_rpm`` the motor speed of an actuator rig, ``speed_mm_s`` the contact speed of a robot
arm whose motor signals are not recorded. One campaign, one axis: rows mixing the two are an
error naming them; a contact-speed campaign has no ``[actuator]`` and no operating speed in
rpm (nothing converts between the two).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from ...core.actuator.model import ActuatorParams, ControllerParams
from ...errors import CampaignConfigError
from ...input_files import MAX_TEXT_FILE, read_regular
from ...core.observers.estimators import ObserverParams
from ...core.standard.speed_axis import MOTOR_RPM
from .application import ApplicationSection
from .simulation import SimulationSection
from .campaign_params import (FROM_TUNE, ActuatorSection, ControllerSection, ObserverSection,
                              named_actuators, params_in_range)
from . import campaign_sections as sections
from .campaign_trials import check_contact_point, speed_axis, trial_rows
from .config_messages import format_validation_error
from ..recordings.mapping import DEFAULT_MAPPING, Mapping


CAMPAIGN_FILE = "campaign.toml"


@dataclass(frozen=True)
class CampaignConfig:
    """A campaign's configuration (what ``campaign.toml`` holds), all defaults when absent.

    ``explicit_sections`` names the sections the file actually gave: an explicit
    ``[actuator]`` (or any ``[actuators.NAME]``) or ``[controller]`` wins over the parameters
    embedded in a trial file (a trial whose file names other actuator parameters is flagged,
    :mod:`iso15066_report.plausibility`); otherwise the file's own parameters are used.

    ``actuators`` holds the named actuators (``[actuators.NAME]``), empty for a campaign with
    the single unnamed ``[actuator]``; with several, every trial names its own
    (:meth:`actuator_for`) and the regions are assessed per actuator.
    """

    campaign: sections.CampaignInfo = sections.CampaignInfo()
    actuator: ActuatorParams = ActuatorParams()
    controller: ControllerParams = ControllerParams()
    observer: ObserverParams = ObserverParams()
    mapping: Mapping = DEFAULT_MAPPING
    analysis: sections.AnalysisSettings = sections.AnalysisSettings()
    validation: sections.ValidationSettings = sections.ValidationSettings()
    device: sections.DeviceSection = sections.DeviceSection()
    contact: sections.ContactGeometry | None = None
    application: ApplicationSection | None = None
    simulation: SimulationSection | None = None
    trials: dict[str, sections.TrialEntry] = field(default_factory=dict)
    explicit_sections: frozenset[str] = field(default=frozenset(), compare=False)
    actuators: dict[str, ActuatorParams] = field(default_factory=dict)
    #: the ``[observer]`` keys the file gave, and whether it says they come from ``tune``
    observer_keys: frozenset[str] = field(default=frozenset(), compare=False)
    observer_from_tune: bool = False
    #: ``motor_rpm`` or ``contact_speed_mm_s``: the unit of every trial speed, fit, bound and
    #: permissible speed (set by the ``[trials]`` rows: ``speed_rpm`` or ``speed_mm_s``).
    speed_axis: str = MOTOR_RPM

    def actuator_for(self, name: str | None, trial: str) -> tuple[str | None, ActuatorParams]:
        """The actuator a trial named ``name`` (None: it names none) is analysed with, and its
        name (None for the unnamed ``[actuator]``).

        Raises
        ------
        CampaignConfigError
            With several named actuators a trial that names none, or any unknown name: the
            message names the trial and the known actuators.
        """
        known = ", ".join(sorted(self.actuators)) or "none (the campaign has one unnamed [actuator])"
        if not self.actuators:
            if name is not None:
                raise CampaignConfigError(
                    f"{trial}: names actuator {name!r}, but campaign.toml has no "
                    f"[actuators.{name}] (known actuators: {known})")
            return None, self.actuator
        if name is None:
            if len(self.actuators) == 1:
                only = next(iter(self.actuators))
                return only, self.actuators[only]
            raise CampaignConfigError(
                f"{trial}: names no actuator, and campaign.toml has several (known actuators: "
                f"{known}): give [trials.\"FILE\"] actuator = \"NAME\"")
        if name not in self.actuators:
            raise CampaignConfigError(
                f"{trial}: names actuator {name!r}, not in campaign.toml (known actuators: {known})")
        return name, self.actuators[name]

    def trial_entry(self, file_name: str) -> sections.TrialEntry | None:
        """The ``[trials]`` row of a file, looked up by file name, then by stem
        (:func:`trial_stem`: the name without ``.force.csv``, ``.csv`` or ``.mcap``); a
        rosbag2 bag's row may also be keyed by its storage file's relative path
        (``NAME/NAME_0.mcap`` or ``.db3``: the part before the first ``/`` is the bag)."""
        if file_name in self.trials:
            return self.trials[file_name]
        stem = trial_stem(file_name)
        for key, entry in self.trials.items():
            if trial_stem(key) == stem:
                return entry
        for key, entry in self.trials.items():
            if "/" in key and key.split("/", 1)[0] == file_name:
                return entry
        return None


TRIAL_SUFFIXES = (".pressure.csv", ".force.csv", ".csv", ".mcap")
"""File-name endings of trial files, longest first (what :func:`trial_stem` strips)."""


def trial_stem(file_name: str) -> str:
    """The trial's name: the file name without its trial suffix (other dots are kept).

    >>> trial_stem("abdomen_v1.5.force.csv"), trial_stem("run.2.mcap"), trial_stem("run1")
    ('abdomen_v1.5', 'run.2', 'run1')
    """
    name = Path(file_name).name
    for suffix in TRIAL_SUFFIXES:
        if name.endswith(suffix):
            return name[: -len(suffix)]
    return name


_SECTIONS = (
    "campaign", "actuator", "actuators", "controller", "observer", "mapping", "analysis", "validation",
    "device", "contact", "application", "simulation", "trials"
)


#: The sections every campaign has (their defaults when absent), by the model validating each.
_SECTION_MODELS: dict[str, type[BaseModel]] = {
    "campaign": sections.CampaignInfo,
    "actuator": ActuatorSection,
    "controller": ControllerSection,
    "observer": ObserverSection,
    "mapping": Mapping,
    "analysis": sections.AnalysisSettings,
    "validation": sections.ValidationSettings,
    "device": sections.DeviceSection,
}
#: The parameter dataclass a parameter section becomes.
_PARAMS = {"actuator": ActuatorParams, "controller": ControllerParams, "observer": ObserverParams}
#: The sections a campaign may leave out (None then), by their model.
_OPTIONAL_SECTIONS: tuple[tuple[str, type[BaseModel]], ...] = (
    ("contact", sections.ContactGeometry), ("application", ApplicationSection),
    ("simulation", SimulationSection))


def campaign_config_from_dict(data: dict[str, Any], source: str = "campaign.toml") -> CampaignConfig:
    """Validate a parsed ``campaign.toml`` (a dict) into a :class:`CampaignConfig`."""
    unknown = [key for key in data if key not in _SECTIONS]
    if unknown:
        raise CampaignConfigError(
            f"{source}: unknown section or key {', '.join(repr(k) for k in unknown)}; "
            f"known: {', '.join(_SECTIONS)}"
        )
    values = _standing_sections(data, source)
    actuators = named_actuators(data, source)
    _check_sample_rates(values["validation"], source)
    _check_force_filter(values["analysis"], source)
    values.update(_optional_sections(data, source))
    trials = trial_rows(data, source)
    axis = speed_axis(data, trials, values.get("application"), source)
    config = CampaignConfig(
        **values, trials=trials, explicit_sections=frozenset(k for k in data if k != "trials"),
        actuators=actuators, speed_axis=axis,
    )
    for name, entry in trials.items():  # every listed trial names a known actuator
        config.actuator_for(entry.actuator, f"{source}: [trials.{name!r}]")
        check_contact_point(config.application, name, entry, source)
    return config


def _standing_sections(data: dict[str, Any], source: str) -> dict[str, Any]:
    """The :class:`CampaignConfig` values of the sections every campaign has: each validated,
    a parameter section as its dataclass (with the ``[observer]`` keys given and whether they
    come from ``tune``).

    Raises
    ------
    CampaignConfigError
        A section not a table, or its bad key or value (named).
    """
    values: dict[str, Any] = {}
    for section, model in _SECTION_MODELS.items():
        raw = data.get(section, {})
        if not isinstance(raw, dict):
            raise CampaignConfigError(f"{source}: [{section}] must be a table")
        try:
            parsed = model.model_validate(raw)
        except ValidationError as error:
            raise CampaignConfigError(
                format_validation_error(source, section, error, model)) from error
        if section in _PARAMS:
            dumped = parsed.model_dump()
            if section == "observer":
                values["observer_from_tune"] = bool(dumped.pop(FROM_TUNE))
                values["observer_keys"] = frozenset(parsed.model_fields_set - {FROM_TUNE})
            values[section] = params_in_range(section, _PARAMS[section](**dumped), source)
        else:
            values[section] = parsed
    return values


def _check_sample_rates(limits: sections.ValidationSettings, source: str) -> None:
    """``[validation]``'s lowest plausible sample rate [Hz] is below its highest."""
    if not limits.min_rate < limits.max_rate:
        raise CampaignConfigError(
            f"{source}: 'validation.min_rate' ({limits.min_rate:g} Hz) must be below "
            f"'validation.max_rate' ({limits.max_rate:g} Hz)"
        )


def _check_force_filter(analysis: sections.AnalysisSettings, source: str) -> None:
    """A Butterworth force filter has its cut-off [Hz]; no filter has no order or cut-off."""
    if analysis.force_filter == "butterworth" and analysis.force_filter_cutoff_hz is None:
        raise CampaignConfigError(
            f"{source}: 'analysis.force_filter' = 'butterworth' needs "
            "'analysis.force_filter_cutoff_hz' (the cut-off in Hz; no default, it is the lab's "
            "choice)")
    if analysis.force_filter == "none" and (analysis.force_filter_order is not None
                                            or analysis.force_filter_cutoff_hz is not None):
        raise CampaignConfigError(
            f"{source}: 'analysis.force_filter_order' / 'analysis.force_filter_cutoff_hz' "
            "given but 'analysis.force_filter' is 'none': set force_filter = 'butterworth' to "
            "filter the force, or remove them")


def _optional_sections(data: dict[str, Any], source: str) -> dict[str, Any]:
    """The sections a campaign may leave out that it gives (``[contact]``, ``[application]``,
    ``[simulation]``), each validated.

    Raises
    ------
    CampaignConfigError
        A section not a table, or its bad key or value (named).
    """
    values: dict[str, Any] = {}
    for section, optional in _OPTIONAL_SECTIONS:
        if section not in data:
            continue
        if not isinstance(data[section], dict):
            raise CampaignConfigError(f"{source}: [{section}] must be a table")
        try:
            values[section] = optional.model_validate(data[section])
        except ValidationError as error:
            raise CampaignConfigError(
                format_validation_error(source, section, error, optional)) from error
    return values


def load_campaign_config(path_to_toml: Path) -> CampaignConfig:
    """Read and validate ``campaign.toml``.

    Raises
    ------
    CampaignConfigError
        The file is missing or not TOML, has an unknown key (named), or a value out of its
        physical range (negative inertia, gear ratio below 1, unknown body region with the
        list of known ones, ...).
    """
    path = Path(path_to_toml)
    raw = read_regular(path, "campaign file", MAX_TEXT_FILE, CampaignConfigError)
    try:
        data = tomllib.loads(raw.decode("utf-8"))
        return campaign_config_from_dict(data, str(path))
    except UnicodeDecodeError as error:
        raise CampaignConfigError(f"{path}: cannot read campaign file ({error})") from error
    except tomllib.TOMLDecodeError as error:
        raise CampaignConfigError(f"{path}: not valid TOML ({error})") from error
    except RecursionError as error:  # tomllib and pydantic recurse per level of nesting
        raise CampaignConfigError(f"{path}: a value is nested too deeply (arrays or tables "
                                  "inside each other hundreds of levels deep)") from error
