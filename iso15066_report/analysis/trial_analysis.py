"""One trial, pure (a :class:`~iso15066_report.logs.trial.Trial` in, a :class:`TrialOutcome`
out, so it runs in worker processes): segment the measured force into impacts on the device
clock, re-run both observers offline on the recorded motor position and torque, compare each
estimate with the measured contact torque (force x lever arm on the control clock), check the
limits (force, pressure), flag implausible measurements.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
import warnings
from dataclasses import dataclass

import numpy as np

from . import contact_speed, force_filter, plausibility, plausibility_verdicts, recording_coverage
from . import metrics
from . import observer_evaluation as oe
from ..actuator.model import ActuatorParams, ControllerParams
from ..errors import CampaignConfigError, UnknownBodyRegionError
from ..logs.pressure_map import PressureMap, heat_map, pressure_map_figures
from ..logs.trial import Trial
from ..observers.estimators import OBSERVERS, ObserverParams
from ..record import (
    NOT_ASSESSED, AnalysisSettings, Check, DeviceInfo, FilterFinding, ImpactResult,
    ObserverImpactMetrics, PressureHeatMap, Trace, TrialResult,
)
from ..standard.iso import LimitsTable, body_region
from .limit_checks import (
    QUASI_STATIC_FORCE, TRANSIENT_FORCE, combine_checks, force_check, judged_area,
    not_assessed_check, pressure_checks, resolve_location, worst_check,
)
from .duplicate_evidence import RecordingPrint, recording_print
from .lab_rules import correction_note, energy_model_correction


#: Points a representative trace keeps at most (JSON size).
TRACE_POINTS = 400
#: [s] a trace starts this long before onset and ends this long after the impact's end.
TRACE_BEFORE, TRACE_AFTER = 0.2, 0.5


@dataclass(frozen=True)
class TrialOutcome:
    """What :func:`analyze_trial` returns: the trial's row, its largest impact's trace, and the
    actuator and controller parameters it was analysed with."""

    result: TrialResult
    trace: Trace | None
    actuator: ActuatorParams = ActuatorParams()
    controller: ControllerParams = ControllerParams()
    force_sha256: str = ""  # SHA-256 of the force samples: duplicates under other names
    heat_map: PressureHeatMap | None = None
    #: What the near-duplicate comparison across trials needs (:mod:`.duplicate_evidence`).
    recording: RecordingPrint | None = None


def _median_rate(t: np.ndarray) -> float:
    if t.size < 2:
        return 0.0
    return float(1.0 / np.median(np.diff(t)))


def _to_control(t: np.ndarray, measured: np.ndarray, impact: metrics.Impact,
                offset: float) -> metrics.Impact | None:
    """The same impact as indices on the control clock (None when outside its record)."""
    onset = int(np.searchsorted(t, impact.onset_time + offset, side="left"))
    end = int(np.searchsorted(t, impact.end_time + offset, side="right")) - 1
    if onset >= t.size or end < 0 or end < onset:
        return None
    peak = onset + int(np.argmax(measured[onset : end + 1]))
    return metrics.Impact(onset, peak, end, float(t[onset]), float(t[peak]), float(t[end]),
                          float(measured[peak]), impact.threshold)


def _trace(trial: Trial, measured: np.ndarray, corrected: dict[str, np.ndarray],
           impact: metrics.Impact, index: int) -> Trace:
    t = trial.t
    start = int(np.searchsorted(t, impact.onset_time - TRACE_BEFORE))
    stop = int(np.searchsorted(t, impact.end_time + TRACE_AFTER, side="right"))
    step = max(1, math.ceil((stop - start) / TRACE_POINTS))
    sl = slice(start, stop, step)

    def pack(a: np.ndarray) -> tuple[float, ...]:
        return tuple(float(v) for v in a[sl])

    return Trace(trial_id=trial.meta.trial_id, source_file=trial.meta.source_file,
                 impact_index=index, time=pack(t), measured_torque=pack(measured),
                 simple_estimate=pack(corrected["simple"]), hosm_estimate=pack(corrected["hosm"]),
                 decimation=step)


def _model_ratio(trial: Trial, impacts: list[ImpactResult]) -> float | None:
    """[-] measured over model contact torque (Eq. 16) on the largest impact inside the
    control record (:func:`.plausibility.model_factor`), None without one."""
    inside = [i for i in impacts if trial.t[0] <= i.onset_time <= trial.t[-1]]
    if not inside:
        return None
    largest = max(inside, key=lambda i: i.peak_force)
    return plausibility.model_factor(trial, largest.onset_time, largest.end_time)


def analyze_trial(trial: Trial, observer: ObserverParams = ObserverParams(),
                  settings: AnalysisSettings = AnalysisSettings(),
                  limits: LimitsTable | None = None, device: DeviceInfo = DeviceInfo(),
                  pressure_map: PressureMap | None = None) -> TrialOutcome:
    """Impacts, observer metrics and limit checks of one trial (no files, no plotting).

    Parameters
    ----------
    trial : Trial
        A validated, clock-aligned trial (``clock_offset`` None means equal clocks).
    observer : ObserverParams
        Gains of both observers, re-run offline on the recorded motor signals.
    settings : AnalysisSettings
        Segmentation and window settings, the decision rule.
    limits : LimitsTable, optional
        The limits table (default: the package's ISO/TS 15066:2016 table).
    device : DeviceInfo
        The measuring device: its expanded uncertainties are the guard band.
    pressure_map : PressureMap, optional
        The trial's pressure map (read by :func:`process_file`).
    """
    region = body_region(trial.meta.body_region, limits)
    try:
        area, location_note = resolve_location(region, trial.meta.location)
    except UnknownBodyRegionError as error:
        raise CampaignConfigError(f"{trial.meta.source_file}: {error}") from None
    # Head regions: the checks use the same (quasi-static) limit as the permissible speed.
    area, head_note = judged_area(region, area, settings.head_transient_limit)
    rule = settings.decision_rule
    correction = energy_model_correction(region, device, settings.energy_model_correction)
    map_figures = (pressure_map_figures(pressure_map, settings.pressure_smoothing_area)
                   if pressure_map is not None else None)
    if map_figures is not None:
        peak_pressure: float | None = map_figures.smoothed_peak
        pressure_source = f"pressure map {map_figures.file} (peak over 1 cm^2)"
    elif trial.meta.peak_pressure is not None:
        peak_pressure, pressure_source = trial.meta.peak_pressure, "[trials] peak_pressure"
    else:
        peak_pressure, pressure_source = None, ""
    contact_area = trial.meta.contact_area if peak_pressure is None else None
    if contact_area is not None:
        pressure_source = "force / contact area"
    actuator = trial.actuator
    offset = 0.0 if trial.clock_offset is None else float(trial.clock_offset)
    t = trial.t
    dt = oe.sample_period(trial)
    raw_force = trial.force
    noise = metrics.device_noise_std(raw_force)  # the device's noise, whatever the filter
    device_rate = _median_rate(trial.force_t)
    filtered = settings.force_filter != force_filter.NONE
    if filtered:
        # The chosen low-pass replaces the measured force for everything below (segmentation,
        # peaks, quasi-static force, fit, observers' reference); zero phase keeps every time.
        assert settings.force_filter_order is not None and settings.force_filter_cutoff is not None
        force_filter.check_cutoff(settings.force_filter_cutoff, device_rate,
                                  trial.meta.source_file)
        trial = dataclasses.replace(trial, force=force_filter.lowpass(
            raw_force, device_rate, settings.force_filter_order, settings.force_filter_cutoff))
    findings: list[FilterFinding] = []
    device_impacts = metrics.segment_impacts(
        trial.force_t, trial.force, noise_std=noise,
        threshold_fraction=settings.threshold_fraction, noise_factor=settings.noise_factor,
        merge_gap=settings.merge_gap, min_duration=settings.min_impact_duration,
    )
    # The contacts in the device's own samples: what the device resolved (its rate against
    # the rise, the cut-off against each contact's half-width) is judged on these, because a
    # low-pass widens and merges contacts.
    recorded_impacts = (metrics.segment_impacts(
        trial.force_t, raw_force, noise_std=noise,
        threshold_fraction=settings.threshold_fraction, noise_factor=settings.noise_factor,
        merge_gap=settings.merge_gap, min_duration=settings.min_impact_duration,
    ) if filtered else device_impacts)
    measured = trial.force_on_control_clock * actuator.lever_arm
    if trial.motor_signals:
        estimates = oe.observer_estimates(trial, observer)
        control = [_to_control(t, measured, imp, offset) for imp in device_impacts]
        bases = oe.impact_bases(t, measured, control, settings)
        scored = {
            oe.AS_CONFIGURED: oe.score_estimates(t, measured, estimates, control, bases,
                                                 settings),
            oe.IDENTICAL: oe.score_estimates(t, measured,
                                             oe.identically_filtered(estimates, observer, dt),
                                             control, bases, settings),
        }
    else:  # device-only: the verdict from the force; no observers, no control clock
        estimates, scored = {}, {oe.AS_CONFIGURED: {}, oe.IDENTICAL: {}}
        control, bases = [None] * len(device_impacts), [None] * len(device_impacts)
    warnings: list[str] = list(trial.warnings)
    impacts: list[ImpactResult] = []
    trace: Trace | None = None
    largest = -1.0
    for position, (imp, ctl) in enumerate(zip(device_impacts, control)):
        qs = metrics.quasi_static_force(trial.force_t, trial.force, imp,
                                        settings.quasi_static_delay)
        raw_peak = (float(np.max(raw_force[imp.onset : imp.end + 1])) if filtered else None)
        judged_peak = imp.peak_force * correction
        transient = force_check(TRANSIENT_FORCE, judged_peak, area.transient_force_limit,
                                note="; ".join(n for n in (correction_note(
                                    imp.peak_force, correction), head_note) if n),
                                uncertainty=device.force_u(judged_peak), rule=rule)
        qs_judged = None if qs is None else qs * correction
        # No force after 0.5 s passes only when the contact ended; a force record that ends
        # while still in contact has not measured it (a salvaged truncated file).
        measured_qs = qs is not None or imp.end < trial.force.size - 1
        qs_note = ("contact ended within 0.5 s of onset" if measured_qs else
                   f"the force record ends in contact {imp.duration:.3f} s after onset: the "
                   "force after 0.5 s is not measured")
        quasi = (force_check(QUASI_STATIC_FORCE, qs_judged, area.quasi_static_force_limit,
                             note=(correction_note(qs, correction) if qs is not None
                                   else qs_note),
                             uncertainty=device.force_u(qs_judged) if qs_judged is not None
                             else 0.0, rule=rule) if measured_qs else
                 not_assessed_check(QUASI_STATIC_FORCE, area.quasi_static_force_limit, "N",
                                    qs_note))
        # Per impact only from a contact area; a map or a peak pressure is one per trial.
        pressures: tuple[Check, ...] = ()
        if contact_area is not None:
            pressures = pressure_checks(
                area, imp.peak_force / contact_area,
                None if qs is None else qs / contact_area, source=pressure_source,
                quasi_static_note=qs_note, quasi_static_measured=measured_qs,
                uncertainty=device.pressure_u, rule=rule)
        per_mode: dict[str, tuple[ObserverImpactMetrics, ...]] = {mode: () for mode in scored}
        basis = bases[position]
        levant = None
        if not trial.motor_signals:
            pass  # said once for the campaign: "not assessed: no motor signals"
        elif ctl is None or basis is None:
            warnings.append(f"impact {position} at {imp.onset_time:.3f} s (device clock) lies "
                            "outside the control record: no observer metrics")
        else:
            per_mode = {mode: tuple(by_name[name][position]  # type: ignore[misc]
                                    for name in OBSERVERS)
                        for mode, by_name in scored.items()}
            levant = oe.levant_check(t, measured, basis, actuator.reflected_inertia,
                                     observer.hosm_gain)
            if basis.kind == "transient" and imp.peak_force > largest:
                largest = imp.peak_force
                corrected = {m.observer: estimates[m.observer] - m.baseline
                             for m in per_mode[oe.AS_CONFIGURED]}
                trace = _trace(trial, measured, corrected, ctl, position)
        checks = [transient, quasi, *pressures]
        impacts.append(ImpactResult(
            index=position, onset_time=ctl.onset_time if ctl else imp.onset_time + offset,
            peak_time=ctl.peak_time if ctl else imp.peak_time + offset,
            end_time=ctl.end_time if ctl else imp.end_time + offset, duration=imp.duration,
            threshold=imp.threshold, peak_force=imp.peak_force, quasi_static_force=qs,
            transient=transient, quasi_static=quasi, pressures=pressures,
            verdict=combine_checks([c.verdict for c in checks]),
            observers=per_mode[oe.AS_CONFIGURED],
            kind=basis.kind if basis is not None else "transient",
            kind_note=basis.note if basis is not None else "",
            smoothing_window=basis.smoothing_window if basis is not None else None,
            levant=levant, identical_filtering=per_mode[oe.IDENTICAL],
            raw_peak_force=raw_peak,
        ))
    if filtered and impacts:
        findings = list(force_filter.trial_findings(
            [(i.raw_peak_force or 0.0, i.peak_force) for i in impacts],
            [force_filter.recorded_half_width(raw_force, device_rate, d.onset, d.end,
                                              [(r.onset, r.end) for r in recorded_impacts])
             for d in device_impacts],
            [f"impact {i.index} at {d.onset_time:.3f} s (device clock)"
             for i, d in zip(impacts, device_impacts)],
            float(settings.force_filter_cutoff or 0.0), device_rate,
            area.transient_force_limit))
    warnings.extend(f.message for f in findings)
    note = ""
    first_force = impacts[0].peak_force if impacts else None
    reimpact = max((i.peak_force for i in impacts[1:]), default=None)
    if first_force is not None and reimpact is not None and reimpact > first_force:
        # The fit takes the first impact; a harder re-impact is checked and said in words.
        warnings.append(f"re-impact of {reimpact:.1f} N above the first impact's "
                        f"{first_force:.1f} N: the controller drives into the body again")
    if impacts:
        peak_force = max(i.peak_force for i in impacts)
        qs_values = [i.quasi_static_force for i in impacts if i.quasi_static_force is not None]
        quasi_static = max(qs_values) if qs_values else None
        transient = worst_check([i.transient for i in impacts], TRANSIENT_FORCE,
                                area.transient_force_limit, "N")
        quasi = worst_check([i.quasi_static for i in impacts], QUASI_STATIC_FORCE,
                            area.quasi_static_force_limit, "N")
        measured_qs = all(i.quasi_static.verdict != NOT_ASSESSED for i in impacts)
        if contact_area is not None:
            trial_peak: float | None = peak_force / contact_area
            trial_qs = None if quasi_static is None else quasi_static / contact_area
        else:
            # A map (or a measured peak) holds the highest pressure of the whole contact: the
            # same value is compared with the quasi-static limit when the contact lasted
            # beyond 0.5 s (conservative).
            trial_peak = peak_pressure
            trial_qs = None if quasi_static is None else peak_pressure
        pressures = pressure_checks(area, trial_peak, trial_qs, source=pressure_source,
                                    quasi_static_note=quasi.note,
                                    quasi_static_measured=measured_qs,
                                    uncertainty=device.pressure_u, rule=rule)
        force_verdict = combine_checks([combine_checks([i.transient.verdict,
                                                        i.quasi_static.verdict])
                                        for i in impacts])
        pressure_verdict = combine_checks([c.verdict for c in pressures])
        # Without any pressure input the verdict covers force only (pressure_verdict says
        # NOT ASSESSED, and the campaign cannot PASS); otherwise both.
        verdict = (combine_checks([force_verdict, pressure_verdict]) if pressure_source
                   else force_verdict)
    else:
        peak_force = float(np.max(trial.force)) if trial.force.size else 0.0
        quasi_static = None
        threshold = metrics.impact_threshold(trial.force, noise=noise,
                                             threshold_fraction=settings.threshold_fraction,
                                             noise_factor=settings.noise_factor)
        note = (f"no impact detected: the force never stays above {threshold:.3g} N for "
                f"{settings.min_impact_duration * 1000:g} ms")
        warnings.append(note)
        transient = not_assessed_check(TRANSIENT_FORCE, area.transient_force_limit, "N", note)
        quasi = not_assessed_check(QUASI_STATIC_FORCE, area.quasi_static_force_limit, "N",
                                   note)
        pressures = ()
        verdict = force_verdict = pressure_verdict = NOT_ASSESSED
    transient_peaks = [m.measured_peak for i in impacts if i.kind == "transient"
                       for m in i.observers if m.observer == "hosm"]
    free_motion = (oe.free_motion_residual(trial, control, noise, estimates,
                                           float(np.mean(transient_peaks)), settings)
                   if transient_peaks else None)
    if free_motion is not None and free_motion.flagged:
        warnings.append(f"model fit: {free_motion.note}")
    limit = area.transient_force_limit
    # The margin column: after U under guarded acceptance (the transient check's margin).
    margin = transient.margin if transient.margin is not None else limit - peak_force
    result = TrialResult(
        trial_id=trial.meta.trial_id, source_file=trial.meta.source_file,
        sha256=trial.meta.sha256, body_region=region.key, speed_rpm=float(trial.meta.speed_rpm),
        repetition=int(trial.meta.repetition), online_observer=trial.meta.online_observer,
        start_time_ns=trial.meta.start_time_ns, clock_offset=trial.clock_offset,
        sample_rate=_median_rate(t), device_sample_rate=_median_rate(trial.force_t),
        noise_std=noise, peak_force=peak_force, quasi_static_force=quasi_static,
        transient=transient, quasi_static=quasi, pressures=pressures,
        margin=margin, margin_percent=100.0 * margin / limit,
        verdict=verdict, impacts=tuple(impacts), warnings=tuple(warnings), note=note,
        free_motion=free_motion,
        location=area.number, location_name=area.name, location_note=location_note,
        force_verdict=force_verdict, pressure_verdict=pressure_verdict,
        pressure_source=pressure_source, pressure_map=map_figures,
        first_impact_force=first_force, reimpact_force=reimpact,
        actuator=trial.meta.actuator,
        raw_peak_force=(None if not filtered else
                        max((i.raw_peak_force or 0.0 for i in impacts),
                            default=float(np.max(raw_force)) if raw_force.size else 0.0)),
        force_filter_findings=tuple(findings),
        motor_signals=trial.motor_signals,
        contact_point=trial.meta.contact_point,
        contact_speed_rpm=(contact_speed.contact_speed_rpm(trial, control[0].onset_time)
                           if trial.motor_signals and control and control[0] is not None
                           else None),
    )
    result = dataclasses.replace(result, model_force_ratio=_model_ratio(trial, impacts))
    result = plausibility_verdicts.apply_flags(
        dataclasses.replace(result, alignment_correlation=trial.alignment_correlation),
        plausibility.trial_flags(trial, device_impacts, control,
                                  recorded_force=raw_force, recorded_impacts=recorded_impacts)
        + tuple(f for f in [plausibility.pressure_map_flag(
            map_figures.force if map_figures is not None else None, peak_force)] if f)
        + recording_coverage.recording_flags(trial, impacts[0].onset_time if impacts else None))
    return TrialOutcome(result=result, trace=trace, actuator=trial.actuator,
                        controller=trial.controller,
                        force_sha256=hashlib.sha256(raw_force.tobytes()).hexdigest(),
                        heat_map=(heat_map(trial.meta.trial_id, pressure_map)
                                  if pressure_map is not None else None),
                        recording=recording_print(trial, raw_force))
