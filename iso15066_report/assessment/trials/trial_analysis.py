"""One trial, pure (a :class:`~iso15066_report.io.recordings.trial.Trial` in, a :class:`TrialOutcome`
out, so it runs in worker processes): segment the measured force into impacts on the device
clock, re-run both observers offline on the recorded motor position and torque, compare each
estimate with the measured contact torque (force x lever arm on the control clock), check the
limits (force, pressure), flag implausible measurements.

The force the verdict is judged on (a chosen low-pass, the impacts) is :mod:`.trial_force`,
the limit checks of the contacts :mod:`.contact_checks`.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from ..impacts import contact_speed, plausibility
from ..verdicts import plausibility_verdicts
from ..bounds import recording_coverage
from ..impacts import metrics
from ..observer_scores import observer_evaluation as oe
from ...core.actuator.model import ActuatorParams, ControllerParams
from ...io.recordings.pressure_map import PressureMap
from ..impacts.pressure_figures import heat_map
from ...io.recordings.trial import Trial
from ...core.observers.estimators import OBSERVERS, ObserverParams
from ..record import (
    AnalysisSettings, DeviceInfo, FilterFinding, FreeMotionResidual, ImpactResult, LevantCheck,
    ObserverImpactMetrics, PressureHeatMap, Trace, TrialResult,
)
from ...core.standard.iso import LimitsTable, body_region
from .contact_checks import (ContactJudging, contact_judging, impact_checks, no_impact_checks,
                             trial_checks)
from .duplicate_evidence import RecordingPrint, recording_print
from ..impacts.limit_checks import combine_checks
from ..observer_scores.observer_metrics import ImpactBasis
from ..impacts.trial_force import (JudgedForce, filter_findings, judged_force, median_rate,
                                   no_impact_reason)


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
    judging = contact_judging(trial, region, settings, device, pressure_map)
    trial, force = judged_force(trial, settings)
    measured = trial.force_on_control_clock * trial.actuator.lever_arm
    scoring = _observer_scoring(trial, observer, settings, measured, force.impacts)
    impacts, trace = _impact_results(trial, judging, force, scoring, measured, observer,
                                     settings)
    findings = filter_findings(force, impacts, settings, judging.area.transient_force_limit)
    no_impact = None if impacts else no_impact_reason(trial, force.noise, settings)
    free_motion = _free_motion(trial, scoring, force.noise, impacts, settings)
    row = _row_fields(trial, region.key, force, scoring, impacts, findings, free_motion)
    result = (trial_checks(judging, impacts, **row) if impacts else
              no_impact_checks(judging, float(np.max(trial.force)) if trial.force.size
                               else 0.0, no_impact, **row))
    result = plausibility_verdicts.apply_flags(
        result,
        plausibility.trial_flags(trial, force.impacts, scoring.control,
                                  recorded_force=force.raw,
                                  recorded_impacts=force.recorded_impacts)
        + tuple(f for f in [plausibility.pressure_map_flag(
            judging.map_figures.force if judging.map_figures is not None else None,
            result.peak_force)] if f)
        + recording_coverage.recording_flags(trial, impacts[0].onset_time if impacts else None))
    return TrialOutcome(result=result, trace=trace, actuator=trial.actuator,
                        controller=trial.controller,
                        force_sha256=hashlib.sha256(force.raw.tobytes()).hexdigest(),
                        heat_map=(heat_map(trial.meta.trial_id, pressure_map)
                                  if pressure_map is not None else None),
                        recording=recording_print(trial, force.raw))


def _clock_offset(trial: Trial) -> float:
    """[s] the control clock minus the device clock (0 when the clocks are equal)."""
    return 0.0 if trial.clock_offset is None else float(trial.clock_offset)


@dataclass(frozen=True)
class _ObserverScoring:
    """Both observers re-run offline on a trial and scored per impact (:func:`_observer_scoring`).

    Attributes
    ----------
    estimates : Estimates or dict
        [N m] the observers' estimates by name (empty for a device-only trial).
    scored : dict
        Per filtering mode (as configured, identical), per observer, the metrics of each
        impact (None outside the control record).
    control : list of metrics.Impact or None
        Each impact on the control clock (None outside the control record, or device-only).
    bases : list of ImpactBasis or None
        Each impact's kind, window and smoothing (None where ``control`` is).
    """

    estimates: Mapping[str, np.ndarray]
    scored: dict[str, dict[str, list[ObserverImpactMetrics | None]]]
    control: list[metrics.Impact | None]
    bases: list[ImpactBasis | None]


def _observer_scoring(trial: Trial, observer: ObserverParams, settings: AnalysisSettings,
                      measured: np.ndarray, impacts: list[metrics.Impact]) -> _ObserverScoring:
    """Both observers' estimates of ``trial`` compared with the ``measured`` contact torque
    [N m] (force x lever arm on the control clock) over each impact, as configured and under
    identical filtering; device-only: no observers, no control clock (the verdict from the
    force)."""
    if not trial.motor_signals:
        return _ObserverScoring({}, {oe.AS_CONFIGURED: {}, oe.IDENTICAL: {}},
                                [None] * len(impacts), [None] * len(impacts))
    t = trial.t
    estimates = oe.observer_estimates(trial, observer)
    control = [metrics.impact_on_control_clock(t, measured, imp, _clock_offset(trial))
               for imp in impacts]
    bases = oe.impact_bases(t, measured, control, settings)
    scored = {
        oe.AS_CONFIGURED: oe.score_estimates(t, measured, estimates, control, bases, settings),
        oe.IDENTICAL: oe.score_estimates(t, measured,
                                         oe.identically_filtered(estimates, observer,
                                                                 oe.sample_period(trial)),
                                         control, bases, settings),
    }
    return _ObserverScoring(estimates, scored, control, bases)


def _impact_observers(trial: Trial, scoring: _ObserverScoring, position: int,
                      measured: np.ndarray, observer: ObserverParams
                      ) -> tuple[dict[str, tuple[ObserverImpactMetrics, ...]], LevantCheck] | None:
    """Both observers' metrics of impact ``position`` per filtering mode, and its Levant
    check; None when the impact has none (device-only, or outside the control record)."""
    basis = scoring.bases[position]
    if not trial.motor_signals or scoring.control[position] is None or basis is None:
        return None
    per_mode = {mode: tuple(by_name[name][position]  # type: ignore[misc]
                            for name in OBSERVERS)
                for mode, by_name in scoring.scored.items()}
    levant = oe.levant_check(trial.t, measured, basis, trial.actuator.reflected_inertia,
                             observer.hosm_gain)
    return per_mode, levant


def _impact_results(trial: Trial, judging: ContactJudging, force: JudgedForce,
                    scoring: _ObserverScoring, measured: np.ndarray, observer: ObserverParams,
                    settings: AnalysisSettings) -> tuple[list[ImpactResult], Trace | None]:
    """Every impact's row (times on the control clock [s], checks, observer metrics; its
    device-clock onset when it lies outside the control record) and the trace of the largest
    transient impact with observer metrics."""
    offset = _clock_offset(trial)
    impacts: list[ImpactResult] = []
    trace: Trace | None = None
    largest = -1.0
    for position, (imp, ctl) in enumerate(zip(force.impacts, scoring.control)):
        qs = metrics.quasi_static_force(trial.force_t, trial.force, imp,
                                        settings.quasi_static_delay)
        raw_peak = float(np.max(force.raw[imp.onset : imp.end + 1])) if force.filtered else None
        transient, quasi, pressures = impact_checks(judging, imp, qs, trial.force.size)
        basis = scoring.bases[position]
        observed = _impact_observers(trial, scoring, position, measured, observer)
        per_mode: dict[str, tuple[ObserverImpactMetrics, ...]] = (
            observed[0] if observed is not None else {mode: () for mode in scoring.scored})
        # device-only: said once for the campaign ("not assessed: no motor signals")
        outside = float(imp.onset_time) if observed is None and trial.motor_signals else None
        if observed is not None and basis is not None and ctl is not None and (
                basis.kind == "transient" and imp.peak_force > largest):
            largest = imp.peak_force
            corrected = {m.observer: scoring.estimates[m.observer] - m.baseline
                         for m in per_mode[oe.AS_CONFIGURED]}
            trace = _trace(trial, measured, corrected, ctl, position)
        impacts.append(ImpactResult(
            index=position, onset_time=ctl.onset_time if ctl else imp.onset_time + offset,
            peak_time=ctl.peak_time if ctl else imp.peak_time + offset,
            end_time=ctl.end_time if ctl else imp.end_time + offset, duration=imp.duration,
            threshold=imp.threshold, peak_force=imp.peak_force, quasi_static_force=qs,
            transient=transient, quasi_static=quasi, pressures=pressures,
            verdict=combine_checks([c.verdict for c in (transient, quasi, *pressures)]),
            observers=per_mode[oe.AS_CONFIGURED],
            kind=basis.kind if basis is not None else "transient",
            rest_window=basis.rest_window if basis is not None else None,
            smoothing_window=basis.smoothing_window if basis is not None else None,
            levant=observed[1] if observed is not None else None,
            identical_filtering=per_mode[oe.IDENTICAL], raw_peak_force=raw_peak,
            outside_control_onset=outside,
        ))
    return impacts, trace


def _first_and_reimpact(impacts: list[ImpactResult]) -> tuple[float | None, float | None]:
    """[N] the first impact's peak force (the fit's) and the highest of the later ones."""
    first = impacts[0].peak_force if impacts else None
    return first, max((i.peak_force for i in impacts[1:]), default=None)


def _free_motion(trial: Trial, scoring: _ObserverScoring, noise: float,
                 impacts: list[ImpactResult], settings: AnalysisSettings
                 ) -> FreeMotionResidual | None:
    """The model-fit diagnostic against the mean measured peak torque [N m] of the transient
    impacts (HOSM's metrics); None without any."""
    transient_peaks = [m.measured_peak for i in impacts if i.kind == "transient"
                       for m in i.observers if m.observer == "hosm"]
    return (oe.free_motion_residual(trial, scoring.control, noise, scoring.estimates,
                                    float(np.mean(transient_peaks)), settings)
            if transient_peaks else None)


def _row_fields(trial: Trial, region_key: str, force: JudgedForce, scoring: _ObserverScoring,
                impacts: list[ImpactResult], findings: list[FilterFinding],
                free_motion: FreeMotionResidual | None) -> dict[str, Any]:
    """The fields of the trial's :class:`TrialResult` that its checks do not set
    (:func:`.contact_checks.trial_checks` sets those), before its plausibility flags."""
    first_force, reimpact = _first_and_reimpact(impacts)
    control = scoring.control
    meta = trial.meta
    return dict(
        trial_id=meta.trial_id, source_file=meta.source_file,
        sha256=meta.sha256, body_region=region_key, speed_rpm=float(meta.speed_rpm),
        repetition=int(meta.repetition), online_observer=meta.online_observer,
        start_time_ns=meta.start_time_ns, clock_offset=trial.clock_offset,
        sample_rate=median_rate(trial.t), device_sample_rate=force.rate,
        noise_std=force.noise, impacts=tuple(impacts), warnings=trial.warnings,
        free_motion=free_motion, first_impact_force=first_force, reimpact_force=reimpact,
        actuator=meta.actuator,
        raw_peak_force=(None if not force.filtered else
                        max((i.raw_peak_force or 0.0 for i in impacts),
                            default=float(np.max(force.raw)) if force.raw.size else 0.0)),
        force_filter_findings=tuple(findings),
        motor_signals=trial.motor_signals,
        contact_point=meta.contact_point,
        contact_speed_rpm=(contact_speed.contact_speed_rpm(trial, control[0].onset_time)
                           if trial.motor_signals and control and control[0] is not None
                           else None),
        model_force_ratio=_model_ratio(trial, impacts),
        alignment_correlation=trial.alignment_correlation,
    )
