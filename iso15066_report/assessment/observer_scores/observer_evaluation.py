"""Both observers re-run offline on one trial and scored against the measured contact torque.

What :func:`~iso15066_report.assessment.trials.trial_analysis.analyze_trial` and
:mod:`iso15066_report.assessment.tune.tune` share:

- :func:`observer_estimates`: the two estimates of a trial [N m] (also what a plausibility check
  that needs the observers' view of a trial calls);
- :func:`identically_filtered`: both estimates with the same low-passed current and speed fed
  to both observers (the paper's condition, :func:`iso15066_report.core.observers.estimators.lowpass`
  on the inputs, never on an output);
- :func:`impact_bases`, :func:`score_estimates`: window, kind (transient or rest), smoothing and
  the metrics of :mod:`iso15066_report.assessment.observer_scores.observer_metrics` for every impact, with the baseline of
  a re-impact taken from its cluster's first impact (:mod:`iso15066_report.assessment.impacts.metrics`);
- :func:`levant_check`, :func:`free_motion_residual`: the two diagnostics;
- :func:`observer_comparison`: both modes' aggregates and gamma over transient impacts.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from . import free_motion as fm
from . import observer_metrics as om
from ..record import (
    AnalysisSettings,
    Blocker,
    FilteringCode,
    FreeMotionResidual,
    FreeMotionSummary,
    Gamma,
    ImpactResult,
    LevantCheck,
    LevantSummary,
    LevantViolation,
    ObserverComparison,
    ObserverFiltering,
    ObserverImpactMetrics,
    ObserverMode,
    PeakSmoothing,
    RestSegment,
    Trace,
    TrialResult,
)
from ..impacts.metrics import Impact
from ...io.recordings.trial import Trial
from ...core.observers.estimators import OBSERVERS, ObserverParams, lowpass, run_observer

#: The two comparison modes (:data:`~iso15066_report.assessment.record.FilteringCode`).
AS_CONFIGURED: FilteringCode = "as_configured"
IDENTICAL: FilteringCode = "identical_filtering"


def filtering(mode: FilteringCode, observer: ObserverParams) -> ObserverFiltering:
    """Which signals each observer takes in comparison ``mode``, with its cut-off."""
    return ObserverFiltering(mode, observer.lowpass_cutoff)


#: How the peaks of every comparison are taken (:mod:`.observer_metrics`, "Smoothed peaks").
SMOOTHING = PeakSmoothing("zero_phase_moving_average", om.SMOOTHING_FRACTION,
                          om.MIN_SMOOTHING_SAMPLES)


def sample_period(trial: Trial) -> float:
    """[s] median control-loop period."""
    return float(np.median(np.diff(trial.t)))


class Estimates(dict):
    """[N m] a trial's estimates by observer name, and (``identical``) the same observers fed
    the low-passed inputs of the identical-filtering comparison (:func:`identically_filtered`)."""

    identical: dict[str, np.ndarray]


def observer_estimates(trial: Trial, observer: ObserverParams = ObserverParams(),
                       names: Sequence[str] = OBSERVERS) -> Estimates:
    """[N m] load-side disturbance estimates of ``trial``, one per control sample, by observer.

    Both observers run offline on the recorded motor position and torque with the trial's
    actuator parameters (no baseline removed, no smoothing). ``.identical`` holds them under
    identical filtering (seed Sections 5.3, 5.4): the same first-order low-pass on the current
    and the speed measurement fed to both observers. The simple DOB already takes the
    low-passed torque and the low-passed encoder speed (Eq. 18, ``lowpass_cutoff``): its
    estimate is the same. The HOSM takes the encoder angle, not a speed: it is re-run on the
    low-passed angle (whose backward difference is exactly the simple DOB's low-passed speed:
    the filter is linear and starts at rest) and the low-passed torque, with the same cut-off.
    Nothing filters an observer's output.
    """
    dt = sample_period(trial)
    out = Estimates({name: run_observer(name, trial.motor_position, trial.motor_torque, dt,  # type: ignore[arg-type]
                                        trial.actuator, observer).estimate for name in names})
    out.identical = dict(out)
    if "hosm" in out:
        cutoff = observer.lowpass_cutoff
        out.identical["hosm"] = run_observer(
            "hosm", lowpass(trial.motor_position, cutoff, dt),
            lowpass(trial.motor_torque, cutoff, dt), dt, trial.actuator, observer).estimate
    return out


def identically_filtered(estimates: Estimates, observer: ObserverParams,
                         dt: float) -> dict[str, np.ndarray]:
    """Both estimates under *identical filtering* (:func:`observer_estimates`: the same
    low-passed current and speed fed to both observers; ``observer`` and ``dt`` are those the
    estimates were made with)."""
    return dict(estimates.identical)


def impact_bases(t: np.ndarray, measured: np.ndarray, control: Sequence[Impact | None],
                 settings: AnalysisSettings) -> list[om.ImpactBasis | None]:
    """:func:`~iso15066_report.assessment.observer_scores.observer_metrics.impact_basis` of every impact (None where the
    impact lies outside the control record)."""
    kept = [i for i, c in enumerate(control) if c is not None]
    out: list[om.ImpactBasis | None] = [None] * len(control)
    for k, position in enumerate(kept):
        following = control[kept[k + 1]] if k + 1 < len(kept) else None
        out[position] = om.impact_basis(
            t, measured, control[position],  # type: ignore[arg-type]
            next_onset=following.onset if following is not None else None,
            tail=settings.tail_window, transient_duration=settings.quasi_static_delay)
    return out


def score_estimates(t: np.ndarray, measured: np.ndarray, estimates: Mapping[str, np.ndarray],
                    control: Sequence[Impact | None], bases: Sequence[om.ImpactBasis | None],
                    settings: AnalysisSettings) -> dict[str, list[ObserverImpactMetrics | None]]:
    """Metrics of every estimate over every impact (None outside the control record).

    A re-impact whose pre-onset window overlaps the previous impact's window (onset to end +
    tail) keeps the baseline of its cluster's first impact (the estimate has not settled).
    """
    kept = [i for i, c in enumerate(control) if c is not None]
    out: dict[str, list[ObserverImpactMetrics | None]] = {key: [] for key in estimates}
    cluster: dict[str, float] = {}
    for position, ctl in enumerate(control):
        basis = bases[position]
        if ctl is None or basis is None:
            for key in estimates:
                out[key].append(None)
            continue
        k = kept.index(position)
        previous = control[kept[k - 1]] if k > 0 else None
        following = control[kept[k + 1]] if k + 1 < len(kept) else None
        settled = previous is None or (previous.end_time + settings.tail_window
                                       <= ctl.onset_time - settings.baseline_window)
        for key, estimate in estimates.items():
            m = om.estimate_metrics(
                t, measured, estimate, ctl, observer=key,
                previous_end=previous.end if previous is not None else None,
                next_onset=following.onset if following is not None else None,
                baseline_window=settings.baseline_window, tail=settings.tail_window,
                baseline_value=None if settled else cluster[key],
                smoothing_samples=basis.smoothing_samples,
                transient_duration=settings.quasi_static_delay,
            )
            if settled:
                cluster[key] = m.baseline
            out[key].append(m)
    return out


def levant_check(t: np.ndarray, measured: np.ndarray, basis: om.ImpactBasis,
                 reflected_inertia: float, hosm_gain: float) -> LevantCheck:
    """Levant's condition ``N >= max |d tau_d/dt| / J_hat`` for one impact."""
    rate = om.max_torque_rate(t, measured, basis.window, basis.smoothing_samples)
    required = rate / reflected_inertia
    return LevantCheck(max_torque_rate=rate, required_gain=required, hosm_gain=hosm_gain,
                       satisfied=bool(hosm_gain >= required))


def free_motion_residual(trial: Trial, control: Sequence[Impact | None], noise: float,
                         estimates: Mapping[str, np.ndarray], reference_peak: float | None,
                         settings: AnalysisSettings) -> FreeMotionResidual | None:
    """The model-fit diagnostic of one trial (:mod:`iso15066_report.assessment.observer_scores.observer_metrics`).

    None when the trial has no free-motion sample.
    """
    t = trial.t
    mask = fm.free_motion_mask(t, trial.force_on_control_clock,
                               [c for c in control if c is not None], noise,
                               noise_factor=settings.noise_multiple)
    n = int(np.count_nonzero(mask))
    if n == 0:
        return None
    dt = sample_period(trial)
    samples = om.smoothing_samples(fm.FREE_MOTION_SMOOTHING, dt)
    rms = {name: fm.residual_rms(estimates[name], mask, samples) for name in OBSERVERS}

    def relative(value: float | None) -> float | None:
        if value is None or reference_peak is None or not reference_peak > 0:
            return None
        return value / reference_peak

    hosm_relative = relative(rms["hosm"])
    threshold = fm.FREE_MOTION_THRESHOLD
    flagged = hosm_relative is not None and hosm_relative > threshold
    return FreeMotionResidual(
        n_samples=n, duration=n * dt, smoothing_window=samples * dt,
        reference_peak=reference_peak, simple_rms=rms["simple"], hosm_rms=rms["hosm"],
        simple_relative=relative(rms["simple"]), hosm_relative=hosm_relative,
        threshold=threshold, flagged=bool(flagged),
    )


# --------------------------------------------------------------------------- aggregation


def _mode(impacts: Sequence[ImpactResult], mode: FilteringCode,
          observer: ObserverParams) -> ObserverMode:
    """Aggregates per observer and gamma over ``impacts`` (paired by impact) in one mode."""
    def metrics_of(impact: ImpactResult) -> tuple[ObserverImpactMetrics, ...]:
        return impact.observers if mode == AS_CONFIGURED else impact.identical_filtering

    paired = [i for i in impacts if {m.observer for m in metrics_of(i)} >= set(OBSERVERS)]
    by_name = {name: [next(m for m in metrics_of(i) if m.observer == name) for i in paired]
               for name in OBSERVERS}
    aggregates = [om.aggregate(name, by_name[name]) for name in OBSERVERS]
    value, n = om.paired_gamma(by_name["hosm"], by_name["simple"])
    absolute, _ = om.paired_gamma(by_name["hosm"], by_name["simple"], absolute=True)
    return ObserverMode(filtering(mode, observer), tuple(aggregates),
                        Gamma(value, n, "ratio_minus_one", absolute))


def observer_comparison(trials: Sequence[TrialResult], trace: Trace | None,
                        observer: ObserverParams = ObserverParams()) -> ObserverComparison:
    """Both modes' aggregates and gamma over the *transient* impacts of ``trials``, the rest
    segments kept out of them, Levant's condition and the free-motion diagnostic."""
    transient = [i for t in trials for i in t.impacts if i.kind == "transient"]
    configured = _mode(transient, AS_CONFIGURED, observer)
    identical = _mode(transient, IDENTICAL, observer)
    rest = tuple(RestSegment(t.trial_id, i.index, i.onset_time, i.duration, i.peak_force,
                             i.rest_window)
                 for t in trials for i in t.impacts if i.kind == "rest")
    checked = [(t, i) for t in trials for i in t.impacts
               if i.kind == "transient" and i.levant is not None]
    violated = tuple(LevantViolation(t.trial_id, i.index, i.levant.required_gain)  # type: ignore[union-attr]
                     for t, i in checked if not i.levant.satisfied)  # type: ignore[union-attr]
    levant = LevantSummary(
        hosm_gain=observer.hosm_gain, n_impacts=len(checked), n_violated=len(violated),
        max_required_gain=max((i.levant.required_gain for _, i in checked),  # type: ignore[union-attr]
                              default=None),
        violated=violated)
    residuals = [t.free_motion for t in trials
                 if t.free_motion is not None and t.free_motion.hosm_relative is not None]
    flagged = tuple(t.trial_id for t in trials if t.free_motion is not None
                    and t.free_motion.flagged)
    relative = [r.hosm_relative for r in residuals]
    free = FreeMotionSummary(
        n_trials=len(residuals), threshold=fm.FREE_MOTION_THRESHOLD,
        min_relative=min(relative) if relative else None,  # type: ignore[type-var]
        max_relative=max(relative) if relative else None,  # type: ignore[type-var]
        flagged=flagged)
    return ObserverComparison(
        aggregates=configured.aggregates, gamma=configured.gamma, trace=trace,
        filtering=configured.filtering, identical_filtering=identical,
        smoothing=SMOOTHING, rest_segments=rest, levant=levant, free_motion=free)


#: Blocker kind of a flagged free-motion residual (the campaign is INCOMPLETE, not PASS).
MODEL_MISMATCH_KIND = "model_mismatch"


def model_mismatch_blockers(trials: Sequence[TrialResult]) -> tuple[Blocker, ...]:
    """One ``model_mismatch`` blocker when any trial's free-motion residual is flagged.

    The limits are checked on the device's force, but parameters that do not describe the
    tested hardware leave open what was tested, and the observer figures stand on them.
    """
    flagged = [t for t in trials if t.free_motion is not None and t.free_motion.flagged]
    if not flagged:
        return ()
    worst = max(flagged, key=lambda t: t.free_motion.hosm_relative or 0.0)  # type: ignore[union-attr]
    return (Blocker(MODEL_MISMATCH_KIND, trials=tuple(t.trial_id for t in flagged),
                    count=len(flagged), of=len(trials),
                    value=worst.free_motion.hosm_relative or 0.0,  # type: ignore[union-attr]
                    threshold=fm.FREE_MOTION_THRESHOLD),)
