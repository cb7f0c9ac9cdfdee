"""``campaign.toml``: the parameters, mapping and per-trial table of a campaign folder.

Loaded with :func:`load_campaign_config` (validated with pydantic: unknown keys and values
outside their physical range are :class:`~iso15066_report.errors.CampaignConfigError` naming
the key) and written with :func:`campaign_toml_text` (deterministic text that loads back to an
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

The sections' models are :mod:`.campaign_sections`; this module holds the whole file
(:class:`CampaignConfig`), its reading and its writing.

The rows' speeds set the campaign's speed axis (:mod:`~iso15066_report.standard.speed_axis`):
``speed_rpm`` the motor speed of an actuator rig, ``speed_mm_s`` the contact speed of a robot
arm whose motor signals are not recorded. One campaign, one axis: rows mixing the two are an
error naming them; a contact-speed campaign has no ``[actuator]`` and no operating speed in
rpm (nothing converts between the two).
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import tomli_w
from pydantic import BaseModel, ValidationError, create_model

from ..actuator.model import ActuatorParams, ControllerParams
from ..errors import CampaignConfigError
from ..input_files import MAX_TEXT_FILE, read_regular
from ..observers.estimators import ObserverParams
from ..standard.speed_axis import CONTACT_SPEED_MM_S, MOTOR_RPM
from .application import ApplicationSection
from .simulation import SimulationSection
# all public names of the split-off module: importable from here too
from .campaign_sections import (
    AnalysisSettings, CampaignInfo, ContactGeometry, DeviceSection, TrialEntry,
    ValidationSettings, _bounded,
)
from .mapping import DEFAULT_MAPPING, Mapping, StrictModel
from .ranges import MAX_ACTUATOR_NAME, MAX_TRIALS, reason_suffix


CAMPAIGN_FILE = "campaign.toml"


def _section_model(cls: type, section: str) -> type[BaseModel]:
    """A strict pydantic model mirroring the frozen dataclass ``cls`` (same fields, defaults),
    each number finite and inside its physical range (:data:`.ranges.RANGES`)."""
    fields: dict[str, Any] = {}
    for f in dataclasses.fields(cls):
        kind = f.type if isinstance(f.type, type) else eval(str(f.type), {}, {})  # noqa: S307
        fields[f.name] = (kind, _bounded(section, f.name, f.default))
    return create_model(f"{cls.__name__}Section", __base__=StrictModel, **fields)


_ActuatorSection = _section_model(ActuatorParams, "actuator")
_ControllerSection = _section_model(ControllerParams, "controller")
#: campaign.toml ``[observer] from_tune = true``: the gains were pasted from ``tune``'s
#: observer.toml (the report then names tune as their source). Not an observer parameter.
FROM_TUNE = "from_tune"
_ObserverSection = create_model("ObserverParamsSection",
                                __base__=_section_model(ObserverParams, "observer"),
                                **{FROM_TUNE: (bool, False)})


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

    campaign: CampaignInfo = CampaignInfo()
    actuator: ActuatorParams = ActuatorParams()
    controller: ControllerParams = ControllerParams()
    observer: ObserverParams = ObserverParams()
    mapping: Mapping = DEFAULT_MAPPING
    analysis: AnalysisSettings = AnalysisSettings()
    validation: ValidationSettings = ValidationSettings()
    device: DeviceSection = DeviceSection()
    contact: ContactGeometry | None = None
    application: ApplicationSection | None = None
    simulation: SimulationSection | None = None
    trials: dict[str, TrialEntry] = field(default_factory=dict)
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

    def trial_entry(self, file_name: str) -> TrialEntry | None:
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


def _known_keys(model: type[BaseModel] | None, loc: tuple[Any, ...]) -> list[str]:
    """The keys a table at ``loc`` (the unknown key's location within ``model``, its last
    part the unknown key) accepts: the fields of the (nested) model it belongs to."""
    for part in loc[:-1]:
        if model is None:
            return []
        info = model.model_fields.get(str(part))
        kind = None if info is None else info.annotation
        model = kind if isinstance(kind, type) and issubclass(kind, BaseModel) else None
    return [] if model is None else list(model.model_fields)


def unknown_key_message(key: str, unknown: str, known: list[str]) -> str:
    """``unknown key 'mapping.laod_joint' (did you mean 'load_joint'?; known keys: ...)``.

    >>> unknown_key_message("mapping.laod_joint", "laod_joint", ["load_joint", "motor_joint"])
    "unknown key 'mapping.laod_joint' (did you mean 'load_joint'?; known keys: load_joint, motor_joint)"
    """
    if not known:
        return f"unknown key '{key}'"
    close = difflib.get_close_matches(unknown, known, n=1, cutoff=0.6)
    hint = f"did you mean '{close[0]}'?; " if close else ""
    return f"unknown key '{key}' ({hint}known keys: {', '.join(known)})"


def _format_validation_error(path: Path | str, section: str, error: ValidationError,
                             model: type[BaseModel] | None = None) -> str:
    problems = []
    for item in error.errors():
        where = ".".join(str(part) for part in item["loc"])
        key = f"{section}.{where}" if where else section
        if item["type"] == "extra_forbidden":
            problems.append(unknown_key_message(key, str(item["loc"][-1]),
                                                _known_keys(model, tuple(item["loc"]))))
        else:
            got = item.get("input")
            shown = repr(got) if len(repr(got)) <= 80 else repr(got)[:77] + "..."
            where_section, _, field_name = key.rpartition(".")
            problems.append(f"'{key}': {item['msg']} (got {shown})"
                            + reason_suffix(where_section, field_name))
    return f"{path}: " + "; ".join(problems)


_PARAM_SECTIONS: dict[str, type[BaseModel]] = {
    "actuator": _ActuatorSection, "controller": _ControllerSection, "observer": _ObserverSection,
}


def _params_in_range(section: str, params: Any, source: str) -> Any:
    if section == "actuator" and not params.load_inertia < params.reflected_inertia:
        raise CampaignConfigError(
            f"{source}: 'actuator.load_inertia' ({params.load_inertia}) must be below "
            f"'actuator.reflected_inertia' ({params.reflected_inertia})"
        )
    if section == "actuator" and not params.coulomb_friction < params.max_motor_torque:
        raise CampaignConfigError(
            f"{source}: 'actuator.coulomb_friction' ({params.coulomb_friction} N m) must be "
            f"below 'actuator.max_motor_torque' ({params.max_motor_torque} N m): friction "
            "that the motor cannot overcome holds the joint still"
        )
    return params


def check_params(section: str, params: Any, source: str) -> Any:
    """``params`` (the ``[actuator]``, ``[controller]`` or ``[observer]`` dataclass) checked
    against the same finite values and physical ranges as ``campaign.toml``, so parameters
    embedded in a trial file pass the checks of the campaign file (returned unchanged).

    Raises
    ------
    CampaignConfigError
        ``source`` and the key: ``'actuator.gear_ratio': Input should be ...``.
    """
    try:
        _PARAM_SECTIONS[section].model_validate(dataclasses.asdict(params))
    except ValidationError as error:
        raise CampaignConfigError(_format_validation_error(source, section, error,
                                                         _PARAM_SECTIONS[section])) from error
    return _params_in_range(section, params, source)


def campaign_config_from_dict(data: dict[str, Any], source: str = "campaign.toml") -> CampaignConfig:
    """Validate a parsed ``campaign.toml`` (a dict) into a :class:`CampaignConfig`."""
    unknown = [key for key in data if key not in _SECTIONS]
    if unknown:
        raise CampaignConfigError(
            f"{source}: unknown section or key {', '.join(repr(k) for k in unknown)}; "
            f"known: {', '.join(_SECTIONS)}"
        )
    values: dict[str, Any] = {}
    models = {
        "campaign": CampaignInfo,
        "actuator": _ActuatorSection,
        "controller": _ControllerSection,
        "observer": _ObserverSection,
        "mapping": Mapping,
        "analysis": AnalysisSettings,
        "validation": ValidationSettings,
        "device": DeviceSection,
    }
    targets = {"actuator": ActuatorParams, "controller": ControllerParams, "observer": ObserverParams}
    for section, model in models.items():
        raw = data.get(section, {})
        if not isinstance(raw, dict):
            raise CampaignConfigError(f"{source}: [{section}] must be a table")
        try:
            parsed = model.model_validate(raw)
        except ValidationError as error:
            raise CampaignConfigError(
                _format_validation_error(source, section, error, model)) from error
        if section in targets:
            dumped = parsed.model_dump()
            if section == "observer":
                values["observer_from_tune"] = bool(dumped.pop(FROM_TUNE))
                values["observer_keys"] = frozenset(parsed.model_fields_set - {FROM_TUNE})
            values[section] = _params_in_range(section, targets[section](**dumped), source)
        else:
            values[section] = parsed
    actuators = _named_actuators(data, source)
    limits = values["validation"]
    if not limits.min_rate < limits.max_rate:
        raise CampaignConfigError(
            f"{source}: 'validation.min_rate' ({limits.min_rate:g} Hz) must be below "
            f"'validation.max_rate' ({limits.max_rate:g} Hz)"
        )
    analysis = values["analysis"]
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
    for section, optional in (("contact", ContactGeometry), ("application", ApplicationSection),
                              ("simulation", SimulationSection)):
        if section not in data:
            continue
        if not isinstance(data[section], dict):
            raise CampaignConfigError(f"{source}: [{section}] must be a table")
        try:
            values[section] = optional.model_validate(data[section])
        except ValidationError as error:
            raise CampaignConfigError(
                _format_validation_error(source, section, error, optional)) from error
    trials_raw = data.get("trials", {})
    if not isinstance(trials_raw, dict):
        raise CampaignConfigError(f"{source}: [trials] must be a table of file names")
    if len(trials_raw) > MAX_TRIALS:
        raise CampaignConfigError(f"{source}: [trials] has {len(trials_raw)} rows, more than "
                                  f"the {MAX_TRIALS} a campaign may list")
    trials: dict[str, TrialEntry] = {}
    for name, row in trials_raw.items():
        if not isinstance(row, dict):
            raise CampaignConfigError(f"{source}: [trials.{name!r}] must be a table")
        try:
            trials[name] = TrialEntry.model_validate(row)
        except ValidationError as error:
            raise CampaignConfigError(
                _format_validation_error(source, f"trials.{name}", error, TrialEntry)
            ) from error
    axis = _speed_axis(data, trials, values.get("application"), source)
    config = CampaignConfig(
        **values, trials=trials, explicit_sections=frozenset(k for k in data if k != "trials"),
        actuators=actuators, speed_axis=axis,
    )
    for name, entry in trials.items():  # every listed trial names a known actuator
        config.actuator_for(entry.actuator, f"{source}: [trials.{name!r}]")
        _known_contact_point(config, name, entry, source)
    return config


def _rows_words(names: list[str]) -> str:
    shown = ", ".join(repr(n) for n in names[:6])
    return shown + (f" and {len(names) - 6} more" if len(names) > 6 else "")


def _speed_axis(data: dict[str, Any], trials: dict[str, TrialEntry],
                application: ApplicationSection | None, source: str) -> str:
    """The campaign's speed axis from its ``[trials]`` rows (``motor_rpm`` when they give
    ``speed_rpm`` or there are none, ``contact_speed_mm_s`` when they give ``speed_mm_s``).

    Raises
    ------
    CampaignConfigError
        Rows mixing the two (naming both sets), or a contact-speed campaign with an
        ``[actuator]`` / ``[actuators]`` section or an operating speed in rpm (no actuator
        converts between motor and contact speed there).
    """
    by_rpm = [name for name, row in trials.items() if row.speed_rpm is not None]
    by_mm_s = [name for name, row in trials.items() if row.speed_mm_s is not None]
    if by_rpm and by_mm_s:
        raise CampaignConfigError(
            f"{source}: the [trials] rows mix two speed axes: {_rows_words(by_mm_s)} "
            f"{'gives' if len(by_mm_s) == 1 else 'give'} speed_mm_s (contact speed), "
            f"{_rows_words(by_rpm)} {'gives' if len(by_rpm) == 1 else 'give'} speed_rpm "
            "(motor speed); a campaign's fit needs one axis: give every row the same one "
            "(speed_mm_s for a robot arm without motor signals, speed_rpm for an actuator rig)")
    if not by_mm_s:
        return MOTOR_RPM
    rig = [f"[{name}]" for name in ("actuator", "actuators") if name in data]
    if rig:
        raise CampaignConfigError(
            f"{source}: the [trials] rows give contact speeds (speed_mm_s), but the campaign "
            f"has {' and '.join(rig)}: a contact-speed campaign is a robot arm whose motor "
            "signals are not recorded, its speeds are not converted with an actuator; remove "
            f"{' and '.join(rig)}, or give the rows' motor speeds as speed_rpm")
    rpm = [] if application is None else application.rpm_keys()
    if rpm:
        raise CampaignConfigError(
            f"{source}: {', '.join(repr(k) for k in rpm)}: an operating speed in rpm on a "
            "campaign whose [trials] rows give contact speeds (speed_mm_s): no actuator "
            "converts a motor speed to the contact speed; give operating_contact_speed_mm_s "
            "[mm/s] or operating_contact_speed [m/s]")
    return CONTACT_SPEED_MM_S


def _known_contact_point(config: CampaignConfig, name: str, entry: TrialEntry,
                         source: str) -> None:
    """A ``[trials]`` row's contact point is one of ``[application.contact_points]``, on the
    row's body region."""
    if entry.contact_point is None:
        return
    points = {} if config.application is None else config.application.contact_points
    on_region = ", ".join(n for n, p in points.items() if p.body_region == entry.body_region)
    point = points.get(entry.contact_point)
    if point is None or point.body_region != entry.body_region:
        where = "not in [application.contact_points]" if point is None else \
            f"on {point.body_region}"
        raise CampaignConfigError(
            f"{source}: [trials.{name!r}] contact_point {entry.contact_point!r} is {where} "
            f"(contact points on {entry.body_region}: {on_region or 'none'})")


def _named_actuators(data: dict[str, Any], source: str) -> dict[str, ActuatorParams]:
    """The ``[actuators.NAME]`` tables, each checked like ``[actuator]``."""
    raw = data.get("actuators", {})
    if not isinstance(raw, dict):
        raise CampaignConfigError(f"{source}: [actuators] must hold [actuators.NAME] tables")
    if raw and "actuator" in data:
        raise CampaignConfigError(
            f"{source}: give one unnamed [actuator] or named [actuators.NAME] tables "
            f"({', '.join(sorted(raw))}), not both")
    out: dict[str, ActuatorParams] = {}
    for name, table in raw.items():
        if not isinstance(table, dict):
            raise CampaignConfigError(f"{source}: [actuators.{name}] must be a table of "
                                      "[actuator] keys")
        if not name.strip() or len(name) > MAX_ACTUATOR_NAME or not name.isprintable():
            raise CampaignConfigError(f"{source}: actuator name {name[:60]!r} must be 1 to "
                                      f"{MAX_ACTUATOR_NAME} printable characters")
        try:
            parsed = _ActuatorSection.model_validate(table)
        except ValidationError as error:
            raise CampaignConfigError(
                _format_validation_error(source, f"actuators.{name}", error,
                                         _ActuatorSection)) from error
        out[name] = _params_in_range("actuator", ActuatorParams(**parsed.model_dump()),
                                     f"{source}: [actuators.{name}]")
    return out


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


def _finite_or_none(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        raise CampaignConfigError(f"cannot write the non-finite value {value!r} to campaign.toml")
    return value


def _drop_none(data: dict[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in data.items():
        if value is None:
            continue
        out[key] = _drop_none(value) if isinstance(value, dict) else _finite_or_none(value)
    return out


def campaign_toml_text(config: CampaignConfig) -> str:
    """The ``campaign.toml`` text of ``config`` (deterministic; loads back to an equal config).

    Every section is written in full, so the written file is explicit about all parameters
    (but ``[actuator]`` on a contact-speed campaign, which has none).
    """
    data: dict[str, Any] = {
        "campaign": config.campaign.model_dump(),
        **({"actuators": {name: dataclasses.asdict(params)
                          for name, params in config.actuators.items()}}
           if config.actuators else
           # a contact-speed campaign has no actuator (an [actuator] there is an error)
           {} if config.speed_axis == CONTACT_SPEED_MM_S else
           {"actuator": dataclasses.asdict(config.actuator)}),
        "controller": dataclasses.asdict(config.controller),
        "observer": {**dataclasses.asdict(config.observer),
                     **({FROM_TUNE: True} if config.observer_from_tune else {})},
        # Unset, the force filter stays the package's default (the report names the source).
        # (the validation rule likewise: the sample's campaign.toml stays byte for byte)
        "analysis": config.analysis.model_dump(
            exclude={name for name in ("force_filter", "validation_rule")
                     if name not in config.analysis.model_fields_set} or None),
        "validation": config.validation.model_dump(),
        **({"device": config.device.model_dump()} if config.device != DeviceSection() else {}),
        **({"contact": config.contact.model_dump()} if config.contact is not None else {}),
        **({"application": config.application.model_dump(
            exclude=None if config.application.contact_points else {"contact_points"})}
           if config.application is not None else {}),
        **({"simulation": config.simulation.model_dump()}
           if config.simulation is not None else {}),
        # force_field replaces force_axis (giving both is an error)
        "mapping": config.mapping.model_dump(
            exclude={"force_axis"} if config.mapping.force_field is not None else None),
        "trials": {
            name: entry.model_dump() for name, entry in sorted(config.trials.items())
        },
    }
    return tomli_w.dumps(_drop_none(data))
