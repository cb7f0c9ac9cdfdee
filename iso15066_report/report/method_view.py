"""The report's statement of its rules: decision rule, limits edition, device, Method section.

What an ISO/IEC 17025 lab signs: which rule turned measurements into verdicts, which edition's
limits, which device with which uncertainty, and every measurement choice with where it comes
from (the standard, ISO/PAS 5672:2023 for the measuring method, or this package's default).
Formats what :class:`~iso15066_report.assessment.record.Analysis` holds; decides nothing.
"""

from __future__ import annotations

from ..assessment.impacts.force_filter import HALF_WIDTH_CYCLES, MAX_PEAK_REDUCTION, describe
from ..assessment.impacts.uncertainty import guard_band_words
from ..assessment.record import Analysis, AnalysisSettings, DeviceInfo
from ..core.standard.limits_compare import deviation_words
from ..core.standard import speed_axis
from .view import MISSING, NBSP, Row, number

STANDARD = "ISO/TS 15066:2016"
PAS = "ISO/PAS 5672:2023"
ILAC = "ILAC-G8:2019"
PACKAGE = "package default"

RULES = {
    "guarded acceptance": (
        "guarded acceptance (ILAC-G8:2019): PASS when value + U <= limit, FAIL when "
        "value - U > limit, in between \"not proven\", counted as FAIL; margins are shown "
        "after U"),
    "simple acceptance": (
        "simple acceptance (ILAC-G8:2019): PASS when value <= limit; the uncertainty U is "
        "stated but not used as a guard band"),
}


#: How a contact point measured at its operating speed only is decided.
VALIDATION_RULES = {
    "each repetition": (
        "a contact point whose trials were all run at its operating speed is validated by at "
        "least 3 repetitions there: PASS when every impact of every repetition and the "
        "pressure pass the decision rule (the practice of the measuring labs); the one-sided "
        "tolerance bound of the repetitions' highest peaks is shown as the statistical "
        "margin, a bound above the limit flagged \"small margin: run more repetitions\""),
    "tolerance bound": (
        "a contact point whose trials were all run at its operating speed is validated by at "
        "least 3 repetitions there: PASS when every repetition passes the decision rule and "
        "the one-sided tolerance bound of their highest peaks is at or under the limit (less "
        "U under guarded acceptance); a bound above it is not shown to conform, counted as "
        "FAIL"),
}


def verdict_words(verdict: str) -> str:
    """``"PASS"`` -> ``"PASS"``, ``"NOT ASSESSED"`` -> ``"not assessed"`` (a sentence part)."""
    return "not assessed" if verdict == "NOT ASSESSED" else verdict


def coverage_line(force: str, pressure: str) -> str:
    """What a verdict covers: ``"force: PASS, pressure: not assessed"``.

    >>> coverage_line("PASS", "NOT ASSESSED")
    'force: PASS, pressure: not assessed'
    """
    return f"force: {verdict_words(force)}, pressure: {verdict_words(pressure)}"


def _uncertainty(absolute: float | None, percent: float | None, unit_scale: float,
                 unit: str) -> str:
    if absolute is not None:
        return f"U = {number(absolute / unit_scale, 3 if absolute < unit_scale else 1, unit)} (k = 2)"
    if percent is not None:
        return f"U = {percent:g}{NBSP}% of reading (k = 2)"
    return "not stated"


def rule_rows(analysis: Analysis) -> tuple[Row, ...]:
    """Title page: the verdict's coverage, the decision rule, the limits edition."""
    settings = analysis.parameters.settings
    overall = analysis.overall
    edition = settings.limits_edition or STANDARD
    sha = settings.limits_sha256
    rows: list[Row] = [
        ("Verdict covers", coverage_line(overall.force_verdict, overall.pressure_verdict)),
        ("Decision rule", RULES.get(settings.decision_rule, settings.decision_rule)),
        ("Guard band", guard_band_words(settings, analysis.parameters.device)),
        ("Limits", f"{edition} ({settings.limits_file or 'built in'}"
                   f"{', SHA-256 ' + sha if sha else ''})"),
    ]
    if settings.limits_laxer:  # a lab table laxer than the standard: every value, page 1
        rows.append((f"Limits laxer than {STANDARD}",
                     "; ".join(deviation_words(d) for d in settings.limits_laxer)))
    rows.append(("Head regions judged at", f"the {settings.head_transient_limit} limit "
                                           "(head_transient_limit)"))
    return tuple(rows)


def device_rows(device: DeviceInfo) -> tuple[Row, ...]:
    """The measuring device (``campaign.toml [device]``) as the report prints it."""
    rows: list[Row] = [
        ("Device", device.name or MISSING),
        ("Serial number", device.serial or MISSING),
        ("Calibration date", device.calibration_date or MISSING),
        ("Calibration certificate", device.certificate or MISSING),
        ("Expanded uncertainty of force",
         _uncertainty(device.force_uncertainty_N, device.force_uncertainty_percent, 1.0, "N")
         + (f" (stated by the lab: {device.force_uncertainty_reason})"
            if device.force_uncertainty_reason else "")),
        ("Expanded uncertainty of pressure",
         _uncertainty(device.pressure_uncertainty_Pa, device.pressure_uncertainty_percent, 1.0e4,
                      "N/cm\u00b2")),
    ]
    for key, rate in device.spring_rates:
        rows.append((f"Spring rate, {key.replace('_', ' ')}", number(rate / 1e3, 1, "N/mm")))
    for key, pad in device.pad:
        rows.append((f"Pad, {key.replace('_', ' ')}", pad))
    return tuple(rows)


#: Where the report's words on force filtering come from (public sources, read for this
#: package; ISO/PAS 5672:2023 itself could not be read, and the report says so).
FILTER_PRACTICE = (
    "SAE J211/1 and ISO 6487 (impact-test instrumentation) filter impact data with channel "
    "frequency class (CFC) filters: a 2-pole Butterworth passed forward and backward, a "
    "4-pole phaseless low-pass; CFC 60 / 180 / 600 / 1000 have their -3 dB points at "
    "100 / 300 / 1000 / 1650 Hz and need a sampling rate above 6 x that frequency (as "
    "described by the FlexPro and DADiSP CFC filter documentation)")


def filter_text(settings: AnalysisSettings) -> str:
    """The force filter as applied, with what the checks stand on."""
    chosen = describe(settings.force_filter, settings.force_filter_order,
                      settings.force_filter_cutoff_hz)
    if settings.force_filter == "none":
        return chosen
    return (f"{chosen}; applied to the measured force before segmentation, peaks, the force "
            "after 0.5 s, the fit and the observers' comparison (the same filtered force: "
            "zero phase keeps the lag figures); raw and filtered peaks printed per trial; "
            f"a peak lowered by more than {100 * MAX_PEAK_REDUCTION:g} %, or a cut-off below "
            f"{HALF_WIDTH_CYCLES:g} / half-width of an impact (or no cut-off below the "
            "Nyquist frequency meeting it), or a recorded peak above the limit filtered to one "
            "at or under it, keeps the campaign from a PASS")


def filter_source(settings: AnalysisSettings) -> str:
    """Where the force filter choice comes from, and the practice it follows."""
    who = (f"{PACKAGE} (the highest sample of each impact, the most conservative peak)"
           if settings.force_filter_source == PACKAGE else
           f"the user's choice, {settings.force_filter_source}")
    return (f"{who}; {FILTER_PRACTICE}; what {PAS} says on filtering could not be read for "
            "this package")


#: The speed axis of a contact-speed campaign (a robot arm without motor signals), in words.
CONTACT_SPEED_AXIS = ("the contact speed of the robot at the contact point in mm/s, per trial "
                      "as the lab set it (no motor signals: no encoder speed to compare, no "
                      "actuator to convert it); fits, bounds and the permissible speed in mm/s; "
                      "the permissible speed holds at the tested contact point and direction "
                      "only")


def method_rows(analysis: Analysis) -> tuple[tuple[str, str, str], ...]:
    """The Method section: (measurement choice, as applied, source)."""
    settings = analysis.parameters.settings
    trials = analysis.trials
    device_rates = [t.device_sample_rate for t in trials if t.device_sample_rate > 0]
    control_rates = [t.sample_rate for t in trials if t.sample_rate > 0]

    def rate(values: list[float]) -> str:
        if not values:
            return MISSING
        low, high = min(values), max(values)
        if round(low) == round(high):
            return number(low, 0, "Hz")
        return f"{number(low, 0)} to {number(high, 0, 'Hz')}"

    return (
        ("Force filter", filter_text(settings), filter_source(settings)),
        ("Sampling rates", f"force device {rate(device_rates)}; control loop "
                           f"{rate(control_rates)}", "the recordings"),
        ("Peak force", "highest device sample within each impact", f"{STANDARD} Annex A; {PAS}"),
        ("Impact threshold",
         f"{100 * settings.force_threshold_fraction:g}{NBSP}% of the trial's peak and at least "
         f"{settings.noise_multiple:g} x the device noise; spans shorter than "
         f"{1000 * settings.min_impact_duration:g} ms dropped, gaps under "
         f"{1000 * settings.merge_gap:g} ms merged", PACKAGE),
        ("Quasi-static rule", f"force more than {settings.quasi_static_delay:g} s after onset "
                              "against the quasi-static limit; up to then the transient limit",
         f"{STANDARD} Annex A (transient: contact up to 0.5 s); {PAS}"),
        ("Pressure", "from a pressure map: the peak over "
                     f"{1e4 * settings.pressure_smoothing_area:g} cm\u00b2 (raw peak and mean "
                     "over the contact area printed beside); the map's peak also against the "
                     "quasi-static limit when the contact lasted beyond 0.5 s (conservative)",
         f"{PACKAGE}: the Table A.2 pressures come from a 1.4 cm x 1.4 cm probe; {PAS}"),
        ("Speed axis", CONTACT_SPEED_AXIS if speed_axis.is_contact() else
                       "per trial the lower of the commanded motor speed and the encoder "
                       "speed over the last 20 ms before contact (conservative: a motor "
                       "slower than commanded steepens the line); a trial without an encoder "
                       "record (device only) at its commanded speed; more than 3 % apart "
                       "flagged, more than 10 % not assessed; a cap at a tested speed is the "
                       "lowest speed its trials were driven at; the permissible speed holds at "
                       "the tested contact radius and direction only", PACKAGE),
        ("Body location", "the trial's Table A.2 location; without one the region's most "
                          "conservative (lowest pressure limit)", f"{STANDARD} Table A.2; "
                                                                   f"{PACKAGE}"),
        ("Decision rule", RULES.get(settings.decision_rule, settings.decision_rule), ILAC),
        ("Validation", VALIDATION_RULES.get(settings.validation_rule, settings.validation_rule),
         "the practice of the measuring labs (each repetition); [analysis] validation_rule"),
        ("Head regions", f"permissible speed against the {settings.head_transient_limit} "
                         "limit", f"{STANDARD} (transient contact with skull, forehead and face "
                                  "is not permissible, A.3.2); [analysis] head_transient_limit"),
        ("Limits", f"{settings.limits_edition or STANDARD}, "
                   f"{settings.limits_file or 'built in'}", "[analysis] limits / --limits"),
        ("Repetitions", "fewer than 3 per measuring point (region and speed) flagged",
         f"lab practice; {PAS}"),
        ("Device spring", "flagged when more than 10 % from the region's K",
         f"{STANDARD} Table A.3"),
        ("Energy model", "not available: no actuator (Eq. 1-3 need the robot's effective "
                         "mass at the contact point, which a contact-speed campaign does not "
                         "state; the permissible speed stands on the measured forces alone)"
         if speed_axis.is_contact() else
         "Eq. 1-3 with J_hat and with J_d; the lower beside the measured speed "
         "(inertia shaping does not act within a short stiff impact)",
         f"{STANDARD} Annex A.3; source paper Eq. 27"),
        ("Energy-model force correction",
         "applied: F sqrt(K / k_device)" if settings.energy_model_correction else
         "not applied (measured forces as recorded)", f"{PACKAGE} (off)"),
        ("Measured force against the model", model_ratio_text(analysis),
         "source paper Eq. 16 (rigid model) and Section 5.4 (its twin within 8 % of the real "
         "rig); [analysis] force_model_tolerance"),
    )


def model_ratio_text(analysis: Analysis) -> str:
    """The campaign's measured-to-model force ratio (Eq. 16) with its scatter, and its check."""
    ratio = analysis.force_model_ratio
    if ratio is None:
        return "not computed: no trial has an impact and a model torque"
    verdict = "within" if ratio.within else "OUTSIDE: the campaign cannot pass"
    return (f"measured force x lever arm over the model's contact torque (from the encoder "
            f"and the motor torque), largest impact of each trial: mean {ratio.mean:.3f} "
            f"over {ratio.n} trials (sd {ratio.std:.3f}, {ratio.minimum:.3f} to "
            f"{ratio.maximum:.3f}; per trial on the region pages); accepted "
            f"{1.0 - ratio.tolerance:.2f} to {1.0 + ratio.tolerance:.2f}: {verdict}")
