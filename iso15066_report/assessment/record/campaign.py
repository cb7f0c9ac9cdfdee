"""What a campaign is and what it was analysed with: identifiers, settings, device, parameters,
every input file (SHA-256, status), rejected and skipped files, the settings table, versions
and the application the verdict is about.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from ... import defaults
from ...core.actuator.model import ActuatorParams, ControllerParams
from ...core.observers.estimators import ObserverParams
from ...core.standard.limits_compare import LimitDeviation
from .serialisation import Serialisable


#: How the observers were integrated (:attr:`AnalysisSettings.observer_discretisation`).
ObserverDiscretisation = Literal["log_sample_period"]
#: What each :data:`ObserverDiscretisation` means (published in metrics.schema.json).
DISCRETISATION_CODES: dict[str, str] = {
    "log_sample_period": "the observers stepped at each recording's own sample period (its "
                      "median control-loop period): explicit (forward) Euler of the HOSM's "
                      "Luenberger observer and differentiator; the simple DOB takes backward "
                      "differences and an exactly discretised low-pass",
}


@dataclass(frozen=True)
class CampaignInfo(Serialisable):
    """Who, what and when, from ``campaign.toml`` and the logs (never from the wall clock).

    A field named as a ``[campaign]`` key holds that key's value
    (:func:`~iso15066_report.assessment.record.from_section.from_section`); where the record
    holds something else it says so below (resolved or derived).

    Attributes
    ----------
    id : str
        ``[campaign] id``, resolved: the campaign folder's name when it is empty.
    device : str
        ``[campaign] device`` as written.
    fields : tuple of (str, str)
        Every other campaign identifier (operator, site, notes, ...) as printed.
    folder : str
        Name of the campaign folder (not its absolute path, to keep output reproducible).
    start_time_ns, end_time_ns : int or None
        [ns since epoch] earliest and latest trial start in the logs.
    date : str or None
        Resolved: the ISO 8601 UTC date (YYYY-MM-DD) of ``start_time_ns``; without a start
        time in the logs, ``[campaign] date`` as written (None when empty). The lab's date
        as written is in ``fields``.
    simulated : bool
        True when ``campaign.toml`` says the recordings are simulated (the virtual twin's):
        the certificate marks every page "SIMULATED DATA, not a measurement" (resolved: not
        given is False).
    approvals : tuple of (str, str, str)
        Derived: (role, name, date) of ``tested``, ``reviewed`` and ``approved`` (``[campaign]``
        ``tested_by`` ... ``approved_date``), in that order; an empty name or date is a blank
        line to fill in on the certificate.
    photos : tuple of str
        Set-up photos, relative to the campaign folder (resolved: ``[campaign] photos``
        checked to be images inside the folder; their SHA-256 are among the inputs, status
        ``"photo"``).
    """

    id: str
    device: str
    fields: tuple[tuple[str, str], ...]
    folder: str
    start_time_ns: int | None
    end_time_ns: int | None
    date: str | None
    simulated: bool = False
    approvals: tuple[tuple[str, str, str], ...] = ()
    photos: tuple[str, ...] = ()


@dataclass(frozen=True)
class AnalysisSettings(Serialisable):
    """Settings of the analysis itself.

    A field named as an ``[analysis]`` key holds that key's value as written
    (:func:`~iso15066_report.assessment.record.from_section.from_section`): the record and the
    section differ only where the record holds something else. Resolved: ``alpha``,
    ``coverage`` and ``confidence`` (the command line, else campaign.toml, else the default;
    the confidence 1 - alpha), ``force_filter_order`` and ``force_filter_cutoff_hz`` (None
    without a filter, the order 2 by default). Derived: ``limits_edition``, ``limits_file``,
    ``limits_sha256`` and ``limits_laxer`` (from the limits table read, ``[analysis] limits``
    or ``--limits``), ``force_filter_source``. Not campaign.toml keys: ``merge_gap``,
    ``min_impact_duration``, ``quasi_static_delay``, ``baseline_window``, ``tail_window``,
    ``observer_discretisation``, ``pressure_smoothing_area``.

    Attributes
    ----------
    alpha : float
        [-] band level: (1 - alpha) confidence and prediction bands.
    force_threshold_fraction : float
        [-] impact threshold as a fraction of the trial's peak force.
    noise_multiple : float
        [-] the threshold is at least this many device-noise standard deviations.
    merge_gap : float
        [s] spans above the threshold closer than this are one impact (a bounce).
    min_impact_duration : float
        [s] shorter spans are noise spikes, not impacts.
    quasi_static_delay : float
        [s] force this long after onset counts as quasi-static (ISO/TS 15066: 0.5 s).
    baseline_window : float
        [s] length of the window before onset whose median is the estimate's baseline.
    tail_window : float
        [s] the impact window extends this far past the end, for the estimate's lag.
    observer_discretisation : str
        :data:`ObserverDiscretisation`, how the observers were integrated
        (:data:`DISCRETISATION_CODES` gives its meaning; the report names it).
    decision_rule : str
        ``"guarded acceptance"`` (ILAC-G8:2019 default: PASS when value + U <= limit, FAIL when
        value - U > limit, "not proven" in between and treated as FAIL) or
        ``"simple acceptance"`` (PASS when value <= limit).
    head_transient_limit : str
        ``"quasi-static"`` (default: skull, forehead and face judged at the quasi-static limit,
        the standard does not permit transient contact there) or ``"transient"``.
    limits_edition, limits_file, limits_sha256 : str
        The limits table used: its edition, file and SHA-256.
    pressure_smoothing_area : float
        [m^2] window of the smoothed peak pressure of a pressure map (1 cm^2).
    energy_model_correction : bool
        True when measured forces were corrected to the body's K, ``F sqrt(K / k_device)``.
    coverage : float
        [-] p of the upper tolerance bound: the fraction of contacts it lies above (0.95).
    confidence : float
        [-] 1 - alpha of the tolerance bound (0.90; campaign.toml and the command line default
        it to 1 - ``alpha``).
    force_filter : str
        ``"none"`` (default: the device's samples as recorded) or ``"butterworth"`` (a
        zero-phase low-pass of the measured force, :mod:`iso15066_report.assessment.impacts.force_filter`).
    force_filter_order : int or None
        Order N of the Butterworth design (applied forward and backward: effective 2 N).
    force_filter_cutoff_hz : float or None
        [Hz] its cut-off frequency.
    force_filter_source : str
        Where the choice comes from: ``"package default"`` or ``"campaign.toml [analysis]"``.
    """

    alpha: float = defaults.ALPHA
    force_threshold_fraction: float = defaults.THRESHOLD_FRACTION
    noise_multiple: float = defaults.NOISE_FACTOR
    merge_gap: float = defaults.MERGE_GAP
    min_impact_duration: float = defaults.MIN_IMPACT_DURATION
    quasi_static_delay: float = defaults.QUASI_STATIC_DELAY
    baseline_window: float = defaults.BASELINE_WINDOW
    tail_window: float = defaults.TAIL_WINDOW
    observer_discretisation: ObserverDiscretisation = "log_sample_period"
    decision_rule: str = defaults.DECISION_RULE
    head_transient_limit: str = defaults.HEAD_TRANSIENT_LIMIT
    limits_edition: str = ""
    limits_file: str = ""
    limits_sha256: str = ""
    pressure_smoothing_area: float = defaults.PRESSURE_SMOOTHING_AREA
    energy_model_correction: bool = defaults.ENERGY_MODEL_CORRECTION
    coverage: float = defaults.DEFAULT_COVERAGE
    confidence: float = defaults.DEFAULT_CONFIDENCE
    force_filter: Literal["none", "butterworth"] = defaults.FORCE_FILTER
    force_filter_order: int | None = None
    force_filter_cutoff_hz: float | None = None
    force_filter_source: str = "package default"
    #: What decides a validation at the operating speed: "each repetition" passes
    #: the decision rule (the measuring labs' practice), or "tolerance bound" of their peaks.
    validation_rule: Literal["each repetition", "tolerance bound"] = defaults.VALIDATION_RULE
    #: The lab table's values laxer than the package's ISO/TS 15066:2016 table,
    #: listed on the title page; empty for the package's own table.
    limits_laxer: tuple[LimitDeviation, ...] = ()
    #: [-] how far the campaign's mean measured-to-model force ratio may lie from 1.
    force_model_tolerance: float = defaults.FORCE_MODEL_TOLERANCE


@dataclass(frozen=True)
class DeviceInfo(Serialisable):
    """The force/pressure measuring device of the campaign (``campaign.toml [device]``).

    A field named as a ``[device]`` key holds that key's value as written
    (:func:`~iso15066_report.assessment.record.from_section.from_section`; a table as its
    pairs sorted by region key). Resolved: ``name`` (``[campaign] device`` when empty).
    SI-converted: ``pressure_uncertainty_Pa`` [Pa] (``pressure_uncertainty_N_per_cm2``) and
    ``spring_rates`` [N/m] (``spring_rate_N_per_mm``).

    Attributes
    ----------
    name, serial, calibration_date, certificate : str
        Identity and calibration (free text, printed in the report).
    force_uncertainty_N : float or None
        [N] expanded uncertainty U (k = 2) of force, absolute.
    force_uncertainty_percent : float or None
        [%] the same as a percentage of the reading (when given so instead).
    force_uncertainty_reason : str
        Why the lab states a force U of 0 (empty otherwise): guarded acceptance without a
        stated U, or with U = 0 and no reason, is never a PASS (:mod:`iso15066_report.assessment.impacts.uncertainty`).
    pressure_uncertainty_Pa : float or None
        [Pa] expanded uncertainty U (k = 2) of pressure, absolute (SI-converted from
        ``[device] pressure_uncertainty_N_per_cm2``).
    pressure_uncertainty_percent : float or None
        [%] the same as a percentage of the reading.
    spring_rates : tuple of (str, float)
        (region key, [N/m]) the device's spring per body region (SI-converted from
        ``[device] spring_rate_N_per_mm``).
    pad : tuple of (str, str)
        (region key, pad description: material, Shore hardness, thickness).
    """

    name: str = ""
    serial: str = ""
    calibration_date: str = ""
    certificate: str = ""
    force_uncertainty_N: float | None = None
    force_uncertainty_percent: float | None = None
    force_uncertainty_reason: str = ""
    pressure_uncertainty_Pa: float | None = None
    pressure_uncertainty_percent: float | None = None
    spring_rates: tuple[tuple[str, float], ...] = ()
    pad: tuple[tuple[str, str], ...] = ()

    def force_u(self, reading: float) -> float:
        """[N] U (k = 2) of a force reading (0 when the device gives none)."""
        if self.force_uncertainty_N is not None:
            return self.force_uncertainty_N
        if self.force_uncertainty_percent is not None:
            return abs(reading) * self.force_uncertainty_percent / 100.0
        return 0.0

    def pressure_u(self, reading: float) -> float:
        """[Pa] U (k = 2) of a pressure reading (0 when the device gives none)."""
        if self.pressure_uncertainty_Pa is not None:
            return self.pressure_uncertainty_Pa
        if self.pressure_uncertainty_percent is not None:
            return abs(reading) * self.pressure_uncertainty_percent / 100.0
        return 0.0

    def spring_rate(self, region: str) -> float | None:
        """[N/m] the device spring used for ``region``, None when not given."""
        return dict(self.spring_rates).get(region)


@dataclass(frozen=True)
class ObserverSetting(Serialisable):
    """One observer gain or cut-off as the analysis used it, and where it comes from.

    Attributes
    ----------
    key : str
        The ``ObserverParams`` field (campaign.toml ``[observer]`` key).
    value : float
    source : str
        ``"table_2"`` (the paper's Table 2, not stated by the campaign), ``"campaign"``
        (campaign.toml ``[observer]``), ``"tune"`` (campaign.toml, pasted from ``tune``),
        ``"command_line"`` (``--observer-*``) or ``"package_default"`` (the cut-off, which the
        paper does not give).
    equals_table_2 : bool or None
        Whether the value is Table 2's; None for the cut-off (not in Table 2).
    """

    key: str
    value: float
    source: str
    equals_table_2: bool | None


@dataclass(frozen=True)
class AnalysisParameters(Serialisable):
    """Every parameter the numbers depend on; ``observer_sources`` says where each observer
    gain and cut-off comes from."""

    actuator: ActuatorParams
    controller: ControllerParams
    observer: ObserverParams
    settings: AnalysisSettings
    device: DeviceInfo = DeviceInfo()
    observer_sources: tuple[ObserverSetting, ...] = ()


@dataclass(frozen=True)
class InputFile(Serialisable):
    """An input file with its SHA-256 (the report's traceability appendix).

    Attributes
    ----------
    path : str
        Relative to the campaign folder.
    sha256 : str
        Hex digest; empty when the file could not be read at all.
    status : str
        ``"analysed"``, ``"rejected"``, ``"configuration"`` (``campaign.toml``), ``"limits"``
        (a lab's limits table given by ``--limits`` or ``[analysis] limits``: its path relative
        to the campaign folder, or its name when it lies outside) or ``"photo"`` (a set-up
        photo of ``[campaign] photos``).
    """

    path: str
    sha256: str
    status: Literal["analysed", "rejected", "configuration", "limits", "photo"]


@dataclass(frozen=True)
class RejectedInput(Serialisable):
    """A file that could not be analysed and why (one line, names the problem)."""

    path: str
    reason: str


@dataclass(frozen=True)
class SettingRow(Serialisable):
    """One ``[analysis]``, ``[validation]`` or ``[mapping]`` setting as the analysis used it.

    Attributes
    ----------
    key : str
        ``section.key`` (``mapping.units.force``).
    value, default : str
        As written in campaign.toml (strings quoted).
    unit : str
        Unit of a number ("" for ratios and text).
    changed : bool
        True when the value differs from the default (the report marks it).
    """

    key: str
    value: str
    unit: str
    default: str
    changed: bool


@dataclass(frozen=True)
class SkippedInput(Serialisable):
    """A file that looks like a trial file (``.MCAP``, a subfolder, an unpaired
    ``.force.csv``) but was not read, and why (named in the report and on the terminal)."""

    path: str
    reason: str


@dataclass(frozen=True)
class PackageVersion(Serialisable):
    """A package name and its installed version."""

    name: str
    version: str


@dataclass(frozen=True)
class ApplicationInfo(Serialisable):
    """What the verdict is about (campaign.toml ``[application]``).

    Attributes
    ----------
    description : str
        The application and its collision points, as given (printed on the title page).
    operating_speed_rpm : float or None
        [rpm] the operating motor speed of every region without its own (None: none given).
    region_speeds_rpm : tuple of (str, float)
        (region key, [rpm]) the operating motor speed of each assessed region that has one,
        resolved from rpm or contact-point m/s with the campaign's gear ratio and lever arm.
    head_contact_prevented_by_design : str
        Why transient contact with the head cannot happen in the application, as stated
        (empty: not stated; then an operating speed on a head contact point is NOT
        PERMISSIBLE).
    """

    description: str
    operating_speed_rpm: float | None
    region_speeds_rpm: tuple[tuple[str, float], ...] = ()
    head_contact_prevented_by_design: str = ""
