"""One trial's record: its impacts (peak force [N], checks, each observer's metrics), the
observer checks on it (Levant, free-motion residual), plausibility flags and its pressure map.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from .check_reasons import CheckReason
from .measurement import FilterFinding, PlausibilityFlag, PressureMapResult
from .serialisation import Serialisable
from .verdicts import Check, NOT_ASSESSED, Verdict

#: Where a trial's pressure came from (:attr:`TrialResult.pressure_source`).
PressureSource = Literal["pressure_map", "measured_peak_pressure", "force_over_contact_area", ""]
#: What each :data:`PressureSource` means (published in metrics.schema.json).
PRESSURE_SOURCES: dict[str, str] = {
    "pressure_map": "the peak over about 1 cm^2 of the trial's pressure map (`pressure_map`)",
    "measured_peak_pressure": "the peak pressure the lab measured (`[trials] peak_pressure`)",
    "force_over_contact_area": "the trial's force over its contact area (`[trials] "
                               "contact_area`)",
    "": "no pressure input: the pressure checks are not made",
}


@dataclass(frozen=True)
class ObserverImpactMetrics(Serialisable):
    """How one observer estimated one impact.

    Attributes
    ----------
    observer : str
        ``"simple"`` or ``"hosm"``.
    baseline : float
        [N m] estimate's median before onset, subtracted from it for every number below.
    measured_peak : float
        [N m] A_meas, peak of the measured contact torque (force x lever arm).
    estimated_peak : float
        [N m] A_est, peak of the baseline-corrected estimate in the impact window.
    nu : float
        [-] signed relative peak error ``(A_est - A_meas) / A_meas``.
    abs_nu : float
        [-] ``|nu|``.
    peak_lag : float
        [s] time of the estimate's peak minus the time of the measured peak.
    half_width : float or None
        [s] t_peak of Eq. 26: width of the estimate at half its peak; None when the estimate
        does not fall below half its peak on both sides within the data.
    integral_error : float or None
        [-] Eq. 25 over the impact window; None when the measured integral is 0.
    measured_peak_raw, estimated_peak_raw, nu_raw : float or None
        The same peaks [N m] and error [-] without the moving average (the HOSM's raw peak
        carries its chattering). Every number above is taken after the zero-phase moving
        average of ``ImpactResult.smoothing_window`` applied alike to both signals.
    """

    observer: str
    baseline: float
    measured_peak: float
    estimated_peak: float
    nu: float
    abs_nu: float
    peak_lag: float
    half_width: float | None
    integral_error: float | None
    measured_peak_raw: float | None = None
    estimated_peak_raw: float | None = None
    nu_raw: float | None = None


@dataclass(frozen=True)
class LevantCheck(Serialisable):
    """Levant's condition of the HOSM differentiator (Eq. 19) for one impact.

    Exact differentiation needs N at least the bound of the third derivative of the output
    error, about ``max |d tau_d / dt| / J_hat`` (core/observers/estimators.py, "Choice of N").

    Attributes
    ----------
    max_torque_rate : float
        [N m/s] largest slope of the smoothed measured contact torque in the impact window.
    required_gain : float
        [rad/s^3] ``max_torque_rate / J_hat``.
    hosm_gain : float
        [rad/s^3] the N the HOSM ran with.
    satisfied : bool
        ``hosm_gain >= required_gain``; False is flagged in the report.
    """

    max_torque_rate: float
    required_gain: float
    hosm_gain: float
    satisfied: bool


@dataclass(frozen=True)
class FreeMotionResidual(Serialisable):
    """Model-fit diagnostic of one trial: the estimates in free motion, where tau_d = 0.

    Attributes
    ----------
    n_samples : int
        Control samples in free motion (device force at its noise floor, away from impacts).
    duration : float
        [s] ``n_samples x dt``.
    smoothing_window : float
        [s] moving average applied before the RMS (removes chattering, not model error).
    reference_peak : float or None
        [N m] mean smoothed measured peak of the trial's transient impacts.
    simple_rms, hosm_rms : float or None
        [N m] RMS of each estimate in free motion.
    simple_relative, hosm_relative : float or None
        [-] the RMS over ``reference_peak``.
    threshold : float
        [-] ``hosm_relative`` above it is flagged.
    flagged : bool
        True when the HOSM residual exceeds the threshold: the model does not fit the data
        (the report names the probable cause, :mod:`iso15066_report.report.finding_words`).
    """

    n_samples: int
    duration: float
    smoothing_window: float
    reference_peak: float | None
    simple_rms: float | None
    hosm_rms: float | None
    simple_relative: float | None
    hosm_relative: float | None
    threshold: float
    flagged: bool


@dataclass(frozen=True)
class ImpactResult(Serialisable):
    """One impact of a trial: timing, forces, checks and observer metrics.

    Attributes
    ----------
    index : int
        0-based impact number within the trial.
    onset_time, peak_time, end_time : float
        [s] on the control clock: first sample above the threshold, measured peak, last sample
        above the threshold.
    duration : float
        [s] ``end_time - onset_time``.
    threshold : float
        [N] force threshold used for segmentation.
    peak_force : float
        [N] measured peak force of the impact.
    quasi_static_force : float or None
        [N] highest force more than 0.5 s after onset; None when contact ended before.
    transient, quasi_static : Check
        The force checks.
    pressures : tuple of Check
        Pressure checks (empty when neither contact area nor pressure is known).
    verdict : str
        FAIL if any check fails, else PASS.
    observers : tuple of ObserverImpactMetrics
        One per observer re-run offline, in ``OBSERVERS`` order, as configured (simple DOB
        low-passed, HOSM unfiltered).
    kind : str
        ``"transient"`` (the measured torque rises to a peak and falls below half of it within
        0.5 s of onset) or ``"rest"`` (a quasi-static rest on the pad): observer aggregates
        stand on transient impacts only.
    rest_window : float or None
        [s] a rest: the measured torque does not fall below half its peak within this long
        after onset (the window it was followed in; the report words why it is a rest); None
        for a transient impact.
    smoothing_window : float or None
        [s] zero-phase moving average applied to measured torque and estimates before peaks.
    levant : LevantCheck or None
        Levant's condition for this impact (None without observer metrics).
    identical_filtering : tuple of ObserverImpactMetrics
        Both observers seen through the same first-order low-pass (the simple DOB's, the
        paper's condition): the simple DOB as above, the HOSM estimate low-passed.
    raw_peak_force : float or None
        [N] the impact's peak in the device's samples as recorded, when a force filter was
        chosen (``peak_force`` is then the filtered peak); None without a filter.
    outside_control_onset : float or None
        [s] the impact's onset on the device clock when it lies outside the control record
        (no observer metrics; its times above are then the device clock's plus the clock
        offset); None inside it, and on a device-only trial (no control record).
    """

    index: int
    onset_time: float
    peak_time: float
    end_time: float
    duration: float
    threshold: float
    peak_force: float
    quasi_static_force: float | None
    transient: Check
    quasi_static: Check
    pressures: tuple[Check, ...]
    verdict: Verdict
    observers: tuple[ObserverImpactMetrics, ...]
    kind: Literal["transient", "rest"] = "transient"
    rest_window: float | None = None
    smoothing_window: float | None = None
    levant: LevantCheck | None = None
    identical_filtering: tuple[ObserverImpactMetrics, ...] = ()
    raw_peak_force: float | None = None
    outside_control_onset: float | None = None


@dataclass(frozen=True)
class TrialResult(Serialisable):
    """One row of a region's trial table, with its impacts.

    Attributes
    ----------
    trial_id, source_file, sha256 : str
        Identity and traceability (file relative to the campaign folder, hex SHA-256).
    body_region : str
        Canonical region key.
    speed_rpm : float
        [rpm] commanded motor speed; on a contact-speed campaign (``Analysis.speed_axis``
        ``"contact_speed_mm_s"``) the contact speed [mm/s] the lab set.
    repetition : int
        1-based repetition.
    online_observer : str
        Observer that ran online during the recording.
    start_time_ns : int or None
        [ns since epoch] recording start, when the log has it.
    clock_offset : float or None
        [s] device-to-control clock offset found by alignment.
    sample_rate, device_sample_rate : float
        [Hz] median control-loop and force-device sample rates.
    noise_std : float
        [N] device noise estimated from the force record.
    peak_force : float
        [N] highest measured force of the trial over all its impacts (checked against the
        limits; a re-impact may set it).
    quasi_static_force : float or None
        [N] highest force more than 0.5 s after an impact onset, None when none.
    transient, quasi_static : Check
        Trial-level checks (worst over impacts; from the whole record when no impact found).
    pressures : tuple of Check
        Trial-level pressure checks, when known.
    margin, margin_percent : float
        [N], [%] transient margin ``limit - peak_force`` (the report's margin column).
    verdict : str
        FAIL if any check of the trial fails; PASS when every check of every impact was made
        and passed; NOT ASSESSED otherwise (no impact, or a check that could not be made).
    impacts : tuple of ImpactResult
        Empty when no impact was found (``reason`` says so).
    warnings : tuple of str
        The reader's warnings about the file (io messages, paths relative to the campaign
        folder); the analysis's findings are typed fields the report words (``flags``,
        ``force_filter_findings``, ``free_motion``, ``reimpact_force``, ``reason``, ...).
    reason : CheckReason or None
        Why a trial without an impact is NOT ASSESSED (``"no_impact_detected"``, with the
        threshold; its checks carry the same reason); None otherwise.
    free_motion : FreeMotionResidual or None
        Model-fit diagnostic (None when the trial has no free-motion samples or no impact).
    flags : tuple of PlausibilityFlag
        Implausible-measurement findings (:mod:`iso15066_report.assessment.impacts.plausibility`): a flagged
        trial's checks that would pass are NOT ASSESSED and the campaign cannot PASS.
    alignment_correlation : float or None
        [-] normalised correlation of force and model contact torque at the clock offset.
    location : int or None
        Number of the ISO/TS 15066 Table A.2 body location the limits come from.
    location_name : str
        Its name.
    location_source : str
        Why that location: ``"named"`` (the trial names it in campaign.toml or its record),
        ``"most_conservative"`` (the trial names none: the region's location with the lowest
        pressure limit), ``""`` (no location resolved).
    force_verdict : str
        Verdict of the force checks alone (transient and quasi-static).
    pressure_verdict : str
        Verdict of the pressure checks alone; NOT ASSESSED when the trial has no pressure input
        (``verdict`` then covers force only, and the campaign cannot PASS).
    pressure_source : str
        Where the pressure came from: ``"pressure_map"`` (the file: ``pressure_map.file``),
        ``"measured_peak_pressure"``, ``"force_over_contact_area"``, or empty (none);
        :data:`PRESSURE_SOURCES` gives each code's meaning.
    pressure_map : PressureMapResult or None
        The figures of the trial's pressure map, when it has one.
    first_impact_force : float or None
        [N] peak force of the first impact, the one at the commanded speed: the regression's y;
        None without an impact.
    reimpact_force : float or None
        [N] highest peak of the later impacts (re-impacts, e.g. the controller driving into
        the body again); None when the trial has one impact or none.
    raw_peak_force : float or None
        [N] ``peak_force`` in the device's samples as recorded, when a force filter was chosen
        (``peak_force`` and every check then stand on the filtered force); None without one.
    force_filter_findings : tuple of FilterFinding
        The rules the chosen filter breaks on this trial's impacts (each keeps the campaign
        from a PASS).
    contact_speed_rpm : float or None
        [rpm] the motor speed measured from the encoder over the last 20 ms before the first
        impact's onset; None without an encoder (a device-only trial) or without an impact.
    """

    trial_id: str
    source_file: str
    sha256: str
    body_region: str
    speed_rpm: float
    repetition: int
    online_observer: str
    start_time_ns: int | None
    clock_offset: float | None
    sample_rate: float
    device_sample_rate: float
    noise_std: float
    peak_force: float
    quasi_static_force: float | None
    transient: Check
    quasi_static: Check
    pressures: tuple[Check, ...]
    margin: float
    margin_percent: float
    verdict: Verdict
    impacts: tuple[ImpactResult, ...]
    warnings: tuple[str, ...] = ()
    reason: CheckReason | None = None
    free_motion: FreeMotionResidual | None = None
    flags: tuple[PlausibilityFlag, ...] = ()
    alignment_correlation: float | None = None
    location: int | None = None
    location_name: str = ""
    location_source: Literal["named", "most_conservative", ""] = ""
    force_verdict: Verdict = "NOT ASSESSED"
    pressure_verdict: Verdict = "NOT ASSESSED"
    pressure_source: PressureSource = ""
    pressure_map: PressureMapResult | None = None
    first_impact_force: float | None = None
    reimpact_force: float | None = None
    raw_peak_force: float | None = None
    force_filter_findings: tuple[FilterFinding, ...] = ()
    #: False for a device-only trial (force and pressure, no control log): the observers,
    #: the free-motion check and the clock alignment are not assessed.
    motor_signals: bool = True
    #: The application's contact point the trial tests (None: the implicit one of its
    #: actuator and body region).
    contact_point: str | None = None
    #: Name of the actuator (``[actuators.NAME]``) the trial was analysed with; None for the
    #: campaign's single unnamed ``[actuator]``.
    actuator: str | None = None
    contact_speed_rpm: float | None = None
    #: [-] measured force x lever arm over the contact torque of the rigid model (Eq. 16, from
    #: the encoder and the motor torque) on the trial's largest impact (least squares,
    #: :func:`iso15066_report.assessment.impacts.plausibility.model_factor`); None without one.
    model_force_ratio: float | None = None
    #: Python warnings (numpy, pandas, ...) raised while the file was read and analysed, one
    #: line each: the warning's category and message (the report lists them after the rest).
    python_warnings: tuple[str, ...] = ()

    @property
    def fit_speed_rpm(self) -> float:
        """[rpm] the regression's x: the lower of the commanded and the
        measured contact speed (conservative: where the encoder ran slower than commanded,
        the force belongs to the lower speed, which steepens the line); the commanded speed
        when none was measured (device-only trials)."""
        if self.contact_speed_rpm is None:
            return self.speed_rpm
        return min(self.speed_rpm, self.contact_speed_rpm)

    @property
    def reimpact_above_first(self) -> bool:
        """True when a re-impact's peak exceeds the first impact's: the controller drove into
        the body again harder than the commanded-speed impact (flagged in words)."""
        return (self.reimpact_force is not None and self.first_impact_force is not None
                and self.reimpact_force > self.first_impact_force)

    @property
    def fit_force(self) -> float:
        """[N] the regression's y: the first impact's peak (a row without impacts, made by
        hand, falls back to ``peak_force``)."""
        return self.first_impact_force if self.first_impact_force is not None else self.peak_force

    @property
    def peak_measured(self) -> bool:
        """True when the transient check was made (the trial has an impact): its peak force is
        a measurement and enters the region's force-against-speed fit, whatever the verdict."""
        return self.transient.verdict != NOT_ASSESSED
