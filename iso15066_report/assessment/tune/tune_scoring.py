"""How the tuner scores one gain set on one trial (what :mod:`.tune` searches over): the trial
prepared once (impacts, their transient basis, the Levant bound each needs, the approach before
the first contact), then per observer and gain set |nu| of the smoothed peaks, |peak-time lag|
/ half-width and the chattering RMS [N m] before contact, and their aggregate :class:`Figures`.
The objective is the report's own (:mod:`iso15066_report.assessment.observer_scores.observer_metrics`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..observer_scores import observer_evaluation as oe
from ..observer_scores import free_motion as fm
from ..observer_scores import observer_metrics as om
from ...io.recordings.trial import Trial
from ...core.observers.estimators import ObserverParams, run_observer
from ..record import AnalysisSettings
from ..impacts.metrics import device_noise_std, impact_on_control_clock, segment_impacts


#: [-] chattering RMS at most this fraction of the smallest transient peak.
CHATTER_LIMIT = 0.10
#: [-] weight of |lag| / half-width against |nu| in the objective.
LAG_WEIGHT = 1.0


@dataclass(frozen=True)
class PreparedTrial:
    """One trial prepared for scoring: everything that does not depend on the gains
    (:func:`prepare`), computed once for the whole search.

    Attributes
    ----------
    trial : Trial
        The trial.
    t : numpy.ndarray
        [s] the control loop's sample times.
    dt : float
        [s] the control loop's sample period.
    measured : numpy.ndarray
        [N m] the measured contact torque on the control clock (force x lever arm).
    control : tuple of Impact or None
        The device's impacts on the control clock (None: outside the control record).
    bases : tuple of ImpactBasis or None
        Each impact's basis of comparison (transient or quasi-static, its window).
    transient : tuple of int
        Indices into ``control`` of the transient impacts, the ones scored.
    half_widths : numpy.ndarray
        [s] the measured torque's half-width of each transient impact.
    peaks : numpy.ndarray
        [N m] the smoothed measured peak of each transient impact.
    required_gains : numpy.ndarray
        [rad/s^3] the HOSM gain N each transient impact needs by Levant's condition
        (largest torque rate over the reflected inertia).
    approach : numpy.ndarray
        Boolean mask of the control samples in free motion before the first contact.
    """

    trial: Trial
    t: np.ndarray
    dt: float
    measured: np.ndarray
    control: tuple
    bases: tuple
    transient: tuple[int, ...]
    half_widths: np.ndarray
    peaks: np.ndarray
    required_gains: np.ndarray
    approach: np.ndarray


@dataclass(frozen=True)
class TrialScore:
    """One observer with one gain set on one trial, per transient impact
    (:func:`score_trial`; aggregated over trials by :func:`accuracy_figures`).

    Attributes
    ----------
    abs_nu : numpy.ndarray
        [-] |nu| of each transient impact's smoothed peak.
    abs_lag : numpy.ndarray
        [s] |peak-time lag| of the estimate behind the measured torque.
    lag_ratio : numpy.ndarray
        [-] ``abs_lag`` over the impact's measured half-width.
    chatter : float or None
        [N m] RMS of the raw estimate in free motion before the first contact (None: no such
        samples).
    """

    abs_nu: np.ndarray
    abs_lag: np.ndarray
    lag_ratio: np.ndarray
    chatter: float | None


@dataclass(frozen=True)
class Figures:
    """Accuracy of one observer with one gain set over a set of impacts.

    Attributes
    ----------
    n_impacts : int
    mean_abs_nu : float or None
        [-]
    mean_abs_lag : float or None
        [s]
    objective : float or None
        [-] mean |nu| + LAG_WEIGHT x mean |lag| / half-width.
    chatter : float or None
        [N m] mean over the trials of the raw estimate's RMS before the first contact.
    levant_violations : int
        Impacts whose Levant bound exceeds N (HOSM only; 0 for the simple DOB).
    """

    n_impacts: int
    mean_abs_nu: float | None
    mean_abs_lag: float | None
    objective: float | None
    chatter: float | None
    levant_violations: int = 0


def prepare(trial: Trial, settings: AnalysisSettings = AnalysisSettings()) -> PreparedTrial | None:
    """The gain-independent part of scoring one trial; None without a transient impact."""
    t = trial.t
    dt = oe.sample_period(trial)
    offset = 0.0 if trial.clock_offset is None else float(trial.clock_offset)
    measured = trial.force_on_control_clock * trial.actuator.lever_arm
    noise = device_noise_std(trial.force)
    device = segment_impacts(trial.force_t, trial.force, noise_std=noise,
                             threshold_fraction=settings.force_threshold_fraction,
                             noise_factor=settings.noise_multiple, merge_gap=settings.merge_gap,
                             min_duration=settings.min_impact_duration)
    control = tuple(impact_on_control_clock(t, measured, imp, offset) for imp in device)
    bases = tuple(oe.impact_bases(t, measured, control, settings))
    transient = tuple(i for i, b in enumerate(bases) if b is not None and b.kind == "transient")
    if not transient:
        return None
    half_widths = np.array([bases[i].measured_half_width for i in transient])  # type: ignore[union-attr]
    peaks = np.array([float(np.max(om.moving_average(
        measured[bases[i].window[0]:bases[i].window[1]], bases[i].smoothing_samples)))  # type: ignore[union-attr]
        for i in transient])
    required = np.array([om.max_torque_rate(t, measured, bases[i].window,  # type: ignore[union-attr]
                                            bases[i].smoothing_samples)  # type: ignore[union-attr]
                         / trial.actuator.reflected_inertia for i in transient])
    approach = fm.free_motion_mask(t, trial.force_on_control_clock,
                                   [c for c in control if c is not None], noise,
                                   noise_factor=settings.noise_multiple)
    return PreparedTrial(trial, t, dt, measured, control, bases, transient, half_widths, peaks,
                     required, approach)


def score_trial(p: PreparedTrial, name: str, params: ObserverParams,
                settings: AnalysisSettings) -> TrialScore:
    """Run one observer with one gain set on a prepared trial and score its transient impacts
    as the report does (:func:`.observer_evaluation.score_estimates`).

    Parameters
    ----------
    p : PreparedTrial
        The trial, prepared once (:func:`prepare`).
    name : str
        The observer: ``"hosm"`` or ``"simple"``.
    params : ObserverParams
        The gain set tried.
    settings : AnalysisSettings
        The analysis settings (smoothing and windows of the scoring).

    Returns
    -------
    TrialScore
        |nu|, |lag| and lag / half-width per transient impact, the chattering RMS [N m].
    """
    trial = p.trial
    estimate = run_observer(name, trial.motor_position, trial.motor_torque, p.dt,  # type: ignore[arg-type]
                            trial.actuator, params).estimate
    scored = oe.score_estimates(p.t, p.measured, {name: estimate}, p.control, p.bases,
                                settings)[name]
    ms = [scored[i] for i in p.transient]
    abs_nu = np.array([m.abs_nu for m in ms])  # type: ignore[union-attr]
    abs_lag = np.array([abs(m.peak_lag) for m in ms])  # type: ignore[union-attr]
    chatter = None
    if np.any(p.approach):
        chatter = float(np.sqrt(np.mean(estimate[p.approach] ** 2)))
    return TrialScore(abs_nu, abs_lag, abs_lag / p.half_widths, chatter)


def accuracy_figures(scores: Sequence[TrialScore], required: np.ndarray | None = None,
                     gain: float | None = None) -> Figures:
    """The accuracy of one observer with one gain set over the impacts of several trials.

    Parameters
    ----------
    scores : sequence of TrialScore
        One per trial (:func:`score_trial`), pooled impact by impact.
    required : numpy.ndarray, optional
        [rad/s^3] the Levant gain each impact needs (:attr:`PreparedTrial.required_gains`
        of the same trials); with ``gain``, the impacts above it are counted.
    gain : float, optional
        [rad/s^3] the HOSM gain N the scores were run with.

    Returns
    -------
    Figures
        Means of |nu| and |lag|, the objective (mean |nu| + LAG_WEIGHT x mean lag ratio), the
        mean chattering RMS, the Levant violations; all None (0 impacts) without scores.
    """
    if not scores:
        return Figures(0, None, None, None, None)
    nu = np.concatenate([s.abs_nu for s in scores])
    lag = np.concatenate([s.abs_lag for s in scores])
    ratio = np.concatenate([s.lag_ratio for s in scores])
    chatter = [s.chatter for s in scores if s.chatter is not None]
    violations = int(np.count_nonzero(required > gain)) if required is not None and gain else 0
    return Figures(n_impacts=int(nu.size), mean_abs_nu=float(nu.mean()),
                   mean_abs_lag=float(lag.mean()),
                   objective=float(nu.mean() + LAG_WEIGHT * ratio.mean()),
                   chatter=float(np.mean(chatter)) if chatter else None,
                   levant_violations=violations)
