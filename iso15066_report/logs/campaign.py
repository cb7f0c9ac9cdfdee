"""``campaign.toml``: the parameters, mapping and per-trial table of a campaign folder.

Loaded with :func:`load_campaign_config` (validated with pydantic: unknown keys and values
outside their physical range are :class:`~iso15066_report.errors.CampaignConfigError` naming
the key) and written with :func:`campaign_toml_text` (deterministic text that loads back to an
equal config). Sections::

    [campaign]    id, device, operator, site, date, notes
    [actuator]    ActuatorParams fields      [controller]  ControllerParams fields
    [observer]    ObserverParams fields      [mapping]     see :mod:`.mapping`
    [analysis]    force_threshold_fraction, noise_multiple, alpha
    [validation]  limits of :mod:`.validate` and :mod:`.align`
    [trials."FILE"] body_region, speed_rpm, repetition, online_observer, trial_id,
                  start_time_ns, contact_area   (for files without an ``iso15066`` record)
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import tomli_w
from pydantic import BaseModel, Field, ValidationError, create_model, field_validator

from ..actuator import ActuatorParams, ControllerParams
from ..errors import CampaignConfigError, UnknownBodyRegionError
from ..iso import region_key
from ..observers import ObserverParams
from .mapping import DEFAULT_MAPPING, Mapping, StrictModel
from .trial import TrialMeta

CAMPAIGN_FILE = "campaign.toml"


class CampaignInfo(StrictModel):
    """Who ran the campaign, where, with which measurement device (free text)."""

    id: str = "campaign"
    device: str = ""
    operator: str = ""
    site: str = ""
    date: str = ""
    notes: str = ""


class AnalysisSettings(StrictModel):
    """Settings of the analysis (impact threshold of DESIGN.md "Metrics", band level)."""

    force_threshold_fraction: float = Field(0.05, gt=0.0, lt=1.0)
    noise_multiple: float = Field(3.0, gt=0.0)
    alpha: float = Field(0.1, gt=0.0, lt=1.0)


class ValidationSettings(StrictModel):
    """Limits used when a trial file is validated and aligned.

    Attributes
    ----------
    max_period_deviation : float
        [-] largest allowed |dt - median dt| / median dt of either clock (gaps, bursts).
    max_rate_drift : float
        [-] largest allowed relative change of the mean sample rate between the first and the
        last quarter of either record (a slowly drifting clock).
    min_rate, max_rate : float
        [Hz] plausible range of both sample rates (catches a wrong time unit).
    force_noise_multiple : float
        [-] the force must rise this many noise sigmas above its baseline.
    min_force_rise : float
        [N] ... and at least this much.
    max_abs_force : float
        [N] larger forces mean a wrong unit.
    max_abs_motor_torque : float
        [N m] larger motor torques mean a wrong unit.
    max_clock_offset : float
        [s] half-width of the bounded search window of the clock alignment.
    min_alignment_correlation : float
        [-] smallest normalised cross-correlation accepted by the alignment.
    """

    max_period_deviation: float = Field(0.5, gt=0.0)
    max_rate_drift: float = Field(0.01, gt=0.0)
    min_rate: float = Field(10.0, gt=0.0)
    max_rate: float = Field(100_000.0, gt=0.0)
    force_noise_multiple: float = Field(10.0, gt=0.0)
    min_force_rise: float = Field(1.0, ge=0.0)
    max_abs_force: float = Field(20_000.0, gt=0.0)
    max_abs_motor_torque: float = Field(100.0, gt=0.0)
    max_clock_offset: float = Field(0.5, gt=0.0)
    min_alignment_correlation: float = Field(0.5, ge=0.0, le=1.0)


class TrialEntry(StrictModel):
    """One row of the ``[trials]`` table: the metadata of one trial file."""

    body_region: str
    speed_rpm: float = Field(gt=0.0, allow_inf_nan=False)
    repetition: int = Field(1, ge=1)
    online_observer: Literal["simple", "hosm", "none"] = "none"
    trial_id: str | None = None
    start_time_ns: int | None = Field(None, ge=0)
    contact_area: float | None = Field(None, gt=0.0, allow_inf_nan=False)

    @field_validator("body_region")
    @classmethod
    def _known_region(cls, value: str) -> str:
        try:
            return region_key(value)
        except UnknownBodyRegionError as error:
            raise ValueError(str(error)) from None

    @classmethod
    def from_meta(cls, meta: TrialMeta) -> "TrialEntry":
        """The table row that reproduces ``meta`` (source file and hash are not stored)."""
        return cls(
            body_region=meta.body_region,
            speed_rpm=meta.speed_rpm,
            repetition=meta.repetition,
            online_observer=meta.online_observer,  # type: ignore[arg-type]
            trial_id=meta.trial_id,
            start_time_ns=meta.start_time_ns,
            contact_area=meta.contact_area,
        )

    def to_meta(self, default_trial_id: str) -> TrialMeta:
        """The :class:`TrialMeta` of this row (``trial_id`` defaults to the file stem)."""
        return TrialMeta(
            trial_id=self.trial_id if self.trial_id is not None else default_trial_id,
            body_region=self.body_region,
            speed_rpm=self.speed_rpm,
            repetition=self.repetition,
            online_observer=self.online_observer,
            start_time_ns=self.start_time_ns,
            contact_area=self.contact_area,
        )


# Physical ranges of the parameter classes: (lower bound, inclusive?) per field; fields not
# listed only need to be finite (so parameters other helpers add later are accepted).
_RANGES: dict[str, tuple[float, bool]] = {
    "gear_ratio": (1.0, True),
    "reflected_inertia": (0.0, False),
    "lever_arm": (0.0, False),
    "viscous_friction": (0.0, True),
    "coulomb_friction": (0.0, True),
    "torque_constant": (0.0, False),
    "load_inertia": (0.0, False),  # J_L of Eq. 5b holds J_G: > 0 (Eq. 12-15 divide by it)
    "gearbox_stiffness": (0.0, False),
    "gearbox_efficiency": (0.0, False),
    "max_motor_torque": (0.0, False),
    "inertia_ratio": (0.0, False),
    "damping": (0.0, True),
    "stiffness": (0.0, True),
    "lowpass_cutoff": (0.0, False),
    "luenberger_l1": (0.0, False),
    "luenberger_l2": (0.0, False),
    "hosm_gain": (0.0, False),
    "hosm_alpha1": (0.0, False),
    "hosm_alpha2": (0.0, False),
    "hosm_alpha3": (0.0, False),
}
_UPPER: dict[str, float] = {"gearbox_efficiency": 1.0}


def _section_model(cls: type) -> type[BaseModel]:
    """A strict pydantic model mirroring the frozen dataclass ``cls`` (same fields, defaults)."""
    fields: dict[str, Any] = {}
    for f in dataclasses.fields(cls):
        kind = f.type if isinstance(f.type, type) else eval(str(f.type), {}, {})  # noqa: S307
        constraints: dict[str, Any] = {}
        if kind in (float, int):
            constraints["allow_inf_nan"] = False
            if f.name in _RANGES:
                bound, inclusive = _RANGES[f.name]
                constraints["ge" if inclusive else "gt"] = bound
            if f.name in _UPPER:
                constraints["le"] = _UPPER[f.name]
        fields[f.name] = (kind, Field(f.default, **constraints))
    return create_model(f"{cls.__name__}Section", __base__=StrictModel, **fields)


_ActuatorSection = _section_model(ActuatorParams)
_ControllerSection = _section_model(ControllerParams)
_ObserverSection = _section_model(ObserverParams)


@dataclass(frozen=True)
class CampaignConfig:
    """A campaign's configuration (what ``campaign.toml`` holds), all defaults when absent.

    ``explicit_sections`` names the sections the file actually gave: an explicit
    ``[actuator]`` or ``[controller]`` wins over the parameters embedded in a trial file (a
    warning on the trial notes any difference); otherwise the file's own parameters are used.
    """

    campaign: CampaignInfo = CampaignInfo()
    actuator: ActuatorParams = ActuatorParams()
    controller: ControllerParams = ControllerParams()
    observer: ObserverParams = ObserverParams()
    mapping: Mapping = DEFAULT_MAPPING
    analysis: AnalysisSettings = AnalysisSettings()
    validation: ValidationSettings = ValidationSettings()
    trials: dict[str, TrialEntry] = field(default_factory=dict)
    explicit_sections: frozenset[str] = field(default=frozenset(), compare=False)

    def trial_entry(self, file_name: str) -> TrialEntry | None:
        """The ``[trials]`` row of a file, looked up by file name, then by stem
        (:func:`trial_stem`: the name without ``.force.csv``, ``.csv`` or ``.mcap``)."""
        if file_name in self.trials:
            return self.trials[file_name]
        stem = trial_stem(file_name)
        for key, entry in self.trials.items():
            if trial_stem(key) == stem:
                return entry
        return None


TRIAL_SUFFIXES = (".force.csv", ".csv", ".mcap")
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
    "campaign", "actuator", "controller", "observer", "mapping", "analysis", "validation", "trials"
)


def _format_validation_error(path: Path | str, section: str, error: ValidationError) -> str:
    problems = []
    for item in error.errors():
        where = ".".join(str(part) for part in item["loc"])
        key = f"{section}.{where}" if where else section
        if item["type"] == "extra_forbidden":
            problems.append(f"unknown key '{key}'")
        else:
            problems.append(f"'{key}': {item['msg']} (got {item.get('input')!r})")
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
        raise CampaignConfigError(_format_validation_error(source, section, error)) from error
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
    }
    targets = {"actuator": ActuatorParams, "controller": ControllerParams, "observer": ObserverParams}
    for section, model in models.items():
        raw = data.get(section, {})
        if not isinstance(raw, dict):
            raise CampaignConfigError(f"{source}: [{section}] must be a table")
        try:
            parsed = model.model_validate(raw)
        except ValidationError as error:
            raise CampaignConfigError(_format_validation_error(source, section, error)) from error
        if section in targets:
            values[section] = _params_in_range(section, targets[section](**parsed.model_dump()), source)
        else:
            values[section] = parsed
    trials_raw = data.get("trials", {})
    if not isinstance(trials_raw, dict):
        raise CampaignConfigError(f"{source}: [trials] must be a table of file names")
    trials: dict[str, TrialEntry] = {}
    for name, row in trials_raw.items():
        if not isinstance(row, dict):
            raise CampaignConfigError(f"{source}: [trials.{name!r}] must be a table")
        try:
            trials[name] = TrialEntry.model_validate(row)
        except ValidationError as error:
            raise CampaignConfigError(
                _format_validation_error(source, f"trials.{name}", error)
            ) from error
    return CampaignConfig(
        **values, trials=trials, explicit_sections=frozenset(k for k in data if k != "trials")
    )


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
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise CampaignConfigError(f"{path}: cannot read campaign file ({error})") from error
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise CampaignConfigError(f"{path}: not valid TOML ({error})") from error
    return campaign_config_from_dict(data, str(path))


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

    Every section is written in full, so the written file is explicit about all parameters.
    """
    data: dict[str, Any] = {
        "campaign": config.campaign.model_dump(),
        "actuator": dataclasses.asdict(config.actuator),
        "controller": dataclasses.asdict(config.controller),
        "observer": dataclasses.asdict(config.observer),
        "analysis": config.analysis.model_dump(),
        "validation": config.validation.model_dump(),
        "mapping": config.mapping.model_dump(),
        "trials": {
            name: entry.model_dump() for name, entry in sorted(config.trials.items())
        },
    }
    return tomli_w.dumps(_drop_none(data))
