"""The sections of ``campaign.toml`` as strict pydantic models (unknown keys refused, every
number finite and inside its physical range, :mod:`.ranges`): ``[campaign]``, ``[analysis]``,
``[device]`` (uncertainties [N], [N/cm^2] or [%], spring rates [N/mm]), ``[contact]``,
``[validation]`` and one ``[trials."FILE"]`` row. The whole file is :mod:`.campaign`.

A ``[trials]`` row (:class:`TrialEntry`) and the trial's resolved record
(:class:`~iso15066_report.io.recordings.trial.TrialMeta`) are two types on purpose: the row is
the input as the lab writes it (its units, optional fields, ``speed_rpm`` or ``speed_mm_s``,
aliases of body regions, each value checked against its range), the record what every reader
returns and an MCAP file's ``iso15066`` record stores (SI units, one speed on the campaign's
axis, a trial id always, the file read and its hash), in a lower layer that knows no
``campaign.toml``. What differs is named once (:data:`RESOLVED_INTO_META`, :data:`META_ONLY`);
the rest is copied by name (:data:`COPIED_TO_META`).
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import Field, field_validator, model_validator

from ... import defaults
from ...errors import UnknownBodyRegionError
from ...core.standard.iso import region_key
from ..recordings.mapping import StrictModel
from ..ranges import (MAX_ACTUATOR_NAME, MAX_NOTES_CHARS, MAX_PHOTOS, MAX_TEXT_CHARS, RANGES,
                      range_of)
from ..recordings.trial import TrialMeta


def known_region_key(name: str) -> str:
    """The ISO/TS 15066 key of a body region a section names (key, printed name or alias),
    for the sections' validators: an unknown name is a ``ValueError`` whose message lists the
    known ones (pydantic reports it as the key's error)."""
    try:
        return region_key(name)
    except UnknownBodyRegionError as error:
        raise ValueError(str(error)) from None


def ranged_field(section: str, key: str, default: Any) -> Any:
    """A pydantic ``Field`` with the physical range of ``section.key`` (:mod:`.ranges`).

    Parameters
    ----------
    section : str
        The campaign.toml section (``"analysis"``, ``"actuator"``, ``"trials.FILE"``, ...).
    key : str
        The key in it.
    default : Any
        The key's default.

    Returns
    -------
    pydantic.fields.FieldInfo
        The field with its default and, when the key has a range, the bounds that reject a
        value outside it (``ge``/``gt``, ``le``/``lt``).
    """
    found = range_of(section, key)
    return Field(default, **(found.constraints() if found else {}))


class CampaignInfo(StrictModel):
    """Who ran the campaign, where, with which measurement device (free text, bounded length:
    a 10,000-character word made the PDF layout take minutes).

    Attributes
    ----------
    id : str
        The campaign's identifier, printed on the title page; ``fleet`` names the campaign's
        report folder after it.
    device : str
        The measuring device in words (its serial and calibration belong in ``[device]``).
    operator : str
        Who ran the tests.
    site : str
        Where: the lab, the cell, the rig.
    date : str
        The date as the lab writes it, printed as given beside the date read from the
        recordings (the report never takes the date from the computer's clock).
    notes : str
        Free text printed with the campaign's details.
    """

    id: str = Field("campaign", max_length=MAX_TEXT_CHARS)
    device: str = Field("", max_length=MAX_TEXT_CHARS)
    operator: str = Field("", max_length=MAX_TEXT_CHARS)
    site: str = Field("", max_length=MAX_TEXT_CHARS)
    date: str = Field("", max_length=MAX_TEXT_CHARS)
    notes: str = Field("", max_length=MAX_NOTES_CHARS)
    #: True for a campaign of simulated recordings (the virtual twin writes it): the
    #: certificate then carries "SIMULATED DATA, not a measurement" on every page.
    simulated: bool | None = None
    #: The certificate's approval block: who tested, reviewed and approved, with the dates
    #: (free text; an empty one prints as a blank line to fill in by hand, never a name).
    tested_by: str | None = Field(None, max_length=MAX_TEXT_CHARS)
    tested_date: str | None = Field(None, max_length=MAX_TEXT_CHARS)
    reviewed_by: str | None = Field(None, max_length=MAX_TEXT_CHARS)
    reviewed_date: str | None = Field(None, max_length=MAX_TEXT_CHARS)
    approved_by: str | None = Field(None, max_length=MAX_TEXT_CHARS)
    approved_date: str | None = Field(None, max_length=MAX_TEXT_CHARS)
    #: Set-up photos: image files (PNG or JPEG) inside the campaign folder, paths relative to
    #: it; embedded in the certificate, their SHA-256 in its appendix (:mod:`iso15066_report.assessment.impacts.photos`).
    photos: list[str] | None = Field(None, max_length=MAX_PHOTOS)


class AnalysisSettings(StrictModel):
    """Settings of the analysis (impact threshold of band level), each
    bounded where a value would change what the check means (:mod:`.ranges`).

    Attributes
    ----------
    force_threshold_fraction : float
        [-] an impact begins and ends where the force crosses this fraction of the trial's
        peak force.
    noise_multiple : float
        [-] ... and that threshold is at least this many standard deviations of the device's
        noise before contact.
    alpha : float
        [-] 1 - alpha is the level of the two-sided confidence and prediction bands and of the
        lack-of-fit test (0.1: 90 %, the source paper's).
    force_filter_order : int
        [-] order of the Butterworth force filter (default 2 when a filter is chosen).
    force_filter_cutoff_hz : float
        [Hz] its cut-off frequency (-6 dB, forward and backward).
    """

    force_threshold_fraction: float = ranged_field("analysis", "force_threshold_fraction",
                                                defaults.THRESHOLD_FRACTION)
    noise_multiple: float = ranged_field("analysis", "noise_multiple", defaults.NOISE_FACTOR)
    alpha: float = ranged_field("analysis", "alpha", defaults.ALPHA)
    #: ILAC-G8:2019 decision rule: guarded acceptance (guard band U) or simple acceptance.
    decision_rule: Literal["guarded acceptance", "simple acceptance"] = defaults.DECISION_RULE
    #: Which force limit the permissible speed of skull, forehead and face is derived against.
    head_transient_limit: Literal["quasi-static", "transient"] = defaults.HEAD_TRANSIENT_LIMIT
    #: A lab's own limits table (path relative to the campaign folder); the package's default.
    limits: str | None = None
    #: Correct measured forces to the body's K: F sqrt(K / k_device) (off by default).
    energy_model_correction: bool = defaults.ENERGY_MODEL_CORRECTION
    #: p of the upper tolerance bound the permissible speed stands on; None: 0.95.
    coverage: float | None = ranged_field("analysis", "coverage", None)
    #: 1 - alpha of that bound; None: 1 - ``alpha``.
    confidence: float | None = ranged_field("analysis", "confidence", None)
    #: The measured force's low-pass: "none" (the samples as recorded) or a zero-phase
    #: "butterworth" of force_filter_order (default 2) and force_filter_cutoff_hz (needed).
    force_filter: Literal["none", "butterworth"] = defaults.FORCE_FILTER
    force_filter_order: int | None = ranged_field("analysis", "force_filter_order", None)
    force_filter_cutoff_hz: float | None = ranged_field("analysis", "force_filter_cutoff_hz", None)
    #: What decides a validation (every trial at the operating speed, >= 3 repetitions):
    #: every repetition under the decision rule (default, the measuring labs' practice), or
    #: the one-sided tolerance bound of the repetitions' highest peaks as well.
    validation_rule: Literal["each repetition", "tolerance bound"] = defaults.VALIDATION_RULE
    #: How far the mean measured-to-model force ratio (Eq. 16) may lie from 1.
    force_model_tolerance: float = ranged_field("analysis", "force_model_tolerance",
                                             defaults.FORCE_MODEL_TOLERANCE)


class DeviceSection(StrictModel):
    """The force/pressure measuring device (``[device]``), printed in the report.

    Expanded uncertainties U (k = 2) are given either absolute or as a percentage of the
    reading, not both; spring rates [N/mm] and pads are per body region (keys or aliases).

    Attributes
    ----------
    name : str
        The measuring device's make and model.
    serial : str
        Its serial number.
    calibration_date : str
        The date of its last calibration.
    certificate : str
        The calibration certificate's number or reference.
    force_uncertainty_N : float
        [N] expanded uncertainty U (k = 2) of a force reading: the guard band of guarded
        acceptance (a force passes when value + U <= limit).
    force_uncertainty_percent : float
        [%] the same U as a percentage of each force reading (instead of the value in N).
    pressure_uncertainty_N_per_cm2 : float
        [N/cm^2] expanded uncertainty U (k = 2) of a pressure reading.
    pressure_uncertainty_percent : float
        [%] the same as a percentage of each pressure reading.
    spring_rate_N_per_mm : dict
        [N/mm] the device's spring rate per body region (``chest = 25.0``), compared with the
        region's spring constant K of ISO/TS 15066 Table A.3: more than 10 % off is flagged.
    pad : dict
        The damping pad (material, Shore hardness) used per body region, printed in the report.
    """

    name: str = Field("", max_length=MAX_TEXT_CHARS)  # bounded as [campaign] is
    serial: str = Field("", max_length=MAX_TEXT_CHARS)
    calibration_date: str = Field("", max_length=MAX_TEXT_CHARS)
    certificate: str = Field("", max_length=MAX_TEXT_CHARS)
    force_uncertainty_N: float | None = Field(None, ge=0.0, allow_inf_nan=False)
    force_uncertainty_percent: float | None = Field(None, ge=0.0, lt=100.0, allow_inf_nan=False)
    #: Why the lab states U = 0 (required with, and only with, a force uncertainty of 0):
    #: guarded acceptance without a stated U is never a PASS.
    force_uncertainty_reason: str | None = Field(None, min_length=1, max_length=MAX_TEXT_CHARS)
    pressure_uncertainty_N_per_cm2: float | None = Field(None, ge=0.0, allow_inf_nan=False)
    pressure_uncertainty_percent: float | None = Field(None, ge=0.0, lt=100.0,
                                                       allow_inf_nan=False)
    spring_rate_N_per_mm: dict[str, float] = Field(default_factory=dict)
    pad: dict[str, Annotated[str, Field(max_length=MAX_TEXT_CHARS)]] = Field(default_factory=dict)

    @field_validator("spring_rate_N_per_mm", "pad")
    @classmethod
    def _known_regions(cls, value: dict[str, Any]) -> dict[str, Any]:
        out = {}
        for name, item in value.items():
            key = known_region_key(name)
            if isinstance(item, float) and not (math.isfinite(item) and item > 0):
                raise ValueError(f"spring rate of {name!r} must be a positive number, got {item}")
            out[key] = item
        return out

    @model_validator(mode="after")
    def _one_form_of_uncertainty(self) -> "DeviceSection":
        for quantity in ("force", "pressure"):
            absolute = "force_uncertainty_N" if quantity == "force" else \
                "pressure_uncertainty_N_per_cm2"
            if getattr(self, absolute) is not None and \
                    getattr(self, f"{quantity}_uncertainty_percent") is not None:
                raise ValueError(f"give the {quantity} uncertainty either as '{absolute}' or "
                                 f"as '{quantity}_uncertainty_percent', not both")
        stated = (self.force_uncertainty_N if self.force_uncertainty_N is not None
                  else self.force_uncertainty_percent)
        if self.force_uncertainty_reason is not None and stated != 0.0:
            raise ValueError(
                "'force_uncertainty_reason' explains a stated U = 0 and is given only with "
                "force_uncertainty_N = 0 (or force_uncertainty_percent = 0); the device's U is "
                + ("not stated" if stated is None else f"{stated:g}"))
        return self


class ContactGeometry(StrictModel):
    """The impactor's contact geometry (``[contact]``): what the twin's pressure maps model.

    Attributes
    ----------
    face_area_cm2 : float
        [cm^2] flat face of the impactor.
    edge_radius_mm : float
        [mm] radius of its rounded edge.
    cell_size_mm : float
        [mm] cell of the pressure maps written.
    """

    face_area_cm2: float = Field(4.0, gt=0.0, allow_inf_nan=False)
    edge_radius_mm: float = Field(2.0, ge=0.0, allow_inf_nan=False)
    cell_size_mm: float = Field(1.0, gt=0.0, allow_inf_nan=False)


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

    max_period_deviation: float = ranged_field("validation", "max_period_deviation", 0.5)
    max_rate_drift: float = ranged_field("validation", "max_rate_drift", 0.01)
    min_rate: float = ranged_field("validation", "min_rate", 10.0)
    max_rate: float = ranged_field("validation", "max_rate", 100_000.0)
    force_noise_multiple: float = ranged_field("validation", "force_noise_multiple", 10.0)
    min_force_rise: float = ranged_field("validation", "min_force_rise", 1.0)
    max_abs_force: float = ranged_field("validation", "max_abs_force", 20_000.0)
    max_abs_motor_torque: float = ranged_field("validation", "max_abs_motor_torque", 100.0)
    max_clock_offset: float = ranged_field("validation", "max_clock_offset",
                                           defaults.MAX_CLOCK_OFFSET)
    min_alignment_correlation: float = ranged_field("validation", "min_alignment_correlation",
                                               defaults.MIN_ALIGNMENT_CORRELATION)


class TrialEntry(StrictModel):
    """One row of the ``[trials]`` table: the metadata of one trial file.

    Attributes
    ----------
    body_region : str
        The ISO/TS 15066 body region the trial tested: its key (``chest``), printed name or
        alias.
    speed_rpm : float
        [rpm] the commanded motor speed of the trial (an actuator rig).
    speed_mm_s : float
        [mm/s] instead, the contact speed of the robot at the contact point (a robot arm whose
        motor signals are not recorded): the campaign's speed axis is then the contact speed,
        its fits, bounds and permissible speed in mm/s. Every row gives the same one of the two.
    repetition : int
        [-] which repetition at this region and speed (1, 2, 3, ...).
    online_observer : str
        The observer that ran in the robot's controller during the trial (the report compares
        both offline either way).
    trial_id : str
        The trial's name in the report (default: the file name without its ending).
    start_time_ns : int
        [ns] when the recording started, nanoseconds since 1970-01-01 UTC: the report's
        campaign date comes from these.
    contact_area : float
        [m^2] contact area of the impactor: pressure = peak force / area when the trial has
        neither a pressure map nor a ``peak_pressure``.
    """

    body_region: str
    speed_rpm: float | None = Field(None, **RANGES["trials.speed_rpm"].constraints())
    speed_mm_s: float | None = Field(None, **RANGES["trials.speed_mm_s"].constraints())
    repetition: int = ranged_field("trials", "repetition", 1)
    online_observer: Literal["simple", "hosm", "none"] = "none"
    trial_id: str | None = Field(None, max_length=MAX_TEXT_CHARS)
    start_time_ns: int | None = ranged_field("trials", "start_time_ns", None)
    contact_area: float | None = ranged_field("trials", "contact_area", None)
    #: ISO/TS 15066 Table A.2 location (number or name) within the body region.
    location: int | str | None = None
    #: [N/cm^2] peak pressure measured for the trial (when no pressure map is given).
    peak_pressure: float | None = Field(None, gt=0.0, allow_inf_nan=False)
    #: Pressure-map CSV of the trial (default: ``NAME.pressure.csv`` beside it, if present).
    pressure_map: str | None = Field(None, max_length=MAX_TEXT_CHARS)
    #: Name of the ``[actuators.NAME]`` the trial was run with (required with several).
    actuator: str | None = Field(None, max_length=MAX_ACTUATOR_NAME)
    #: Name of the ``[application.contact_points.NAME]`` the trial tests.
    contact_point: str | None = Field(None, max_length=80)

    @field_validator("body_region")
    @classmethod
    def _known_region(cls, value: str) -> str:
        return known_region_key(value)

    @model_validator(mode="after")
    def _one_speed(self) -> "TrialEntry":
        if (self.speed_rpm is None) == (self.speed_mm_s is None):
            raise ValueError(
                "give the trial's speed once: 'speed_rpm' (commanded motor speed [rpm], an "
                "actuator rig) or 'speed_mm_s' (contact speed [mm/s], a robot arm)"
                + (", not both" if self.speed_rpm is not None else ""))
        return self

    @property
    def speed(self) -> float:
        """The trial's speed on the campaign's axis (rpm or mm/s)."""
        return float(self.speed_rpm if self.speed_rpm is not None else self.speed_mm_s)

    @property
    def speed_axis(self) -> str:
        """``motor_rpm`` or ``contact_speed_mm_s``: the axis this row's speed is on."""
        return "motor_rpm" if self.speed_rpm is not None else "contact_speed_mm_s"

    @classmethod
    def from_meta(cls, meta: TrialMeta) -> "TrialEntry":
        """The table row that reproduces ``meta`` (source file and hash are not stored), checked
        as a row written in ``campaign.toml`` is."""
        return cls(**{name: getattr(meta, name) for name in COPIED_TO_META},
                   trial_id=meta.trial_id, speed_rpm=meta.speed_rpm,
                   peak_pressure=None if meta.peak_pressure is None else meta.peak_pressure / 1.0e4)

    def to_meta(self, default_trial_id: str) -> TrialMeta:
        """The :class:`TrialMeta` of this row (``trial_id`` defaults to the file stem)."""
        return TrialMeta(
            **{name: getattr(self, name) for name in COPIED_TO_META},
            trial_id=self.trial_id if self.trial_id is not None else default_trial_id,
            speed_rpm=self.speed,  # the axis's value (rpm or mm/s: CampaignConfig.speed_axis)
            peak_pressure=None if self.peak_pressure is None else self.peak_pressure * 1.0e4,
        )


#: The :class:`TrialEntry` fields :meth:`~TrialEntry.to_meta` converts, each to the
#: :class:`TrialMeta` field it resolves into (:meth:`~TrialEntry.from_meta` the other way):
#: a default (the file stem), a unit (N/cm^2 to Pa), one speed of two alternatives.
RESOLVED_INTO_META = {"trial_id": "trial_id", "speed_rpm": "speed_rpm",
                      "speed_mm_s": "speed_rpm", "peak_pressure": "peak_pressure"}
#: The :class:`TrialMeta` fields no ``[trials]`` row gives: the reader sets them from the file.
META_ONLY = ("source_file", "sha256")
#: Every other :class:`TrialEntry` field: the same name, value and unit in its
#: :class:`TrialMeta`, copied as it is both ways (a field added to both is copied with no
#: further edit; one added to one of them only fails the test of this split).
COPIED_TO_META = tuple(name for name in TrialEntry.model_fields
                       if name not in RESOLVED_INTO_META)
