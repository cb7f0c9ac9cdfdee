"""Observer estimates scored against the measured contact torque.

Built on :mod:`iso15066_report.assessment.impacts.metrics` (segmentation, peak error, half-width, Eq. 25, gamma).
Every function takes numpy arrays and floats.

- **Smoothed peaks.** The HOSM estimate chatters (standard deviation about 0.5 to 0.8 N m at
  N = 400 and 1 kHz), so its raw maximum over an impact is biased upwards. Peaks, peak times,
  half-widths and Eq. 25 are taken after a zero-phase (centred) moving average of
  ``W = SMOOTHING_FRACTION x H`` (H: the measured torque's half-width of that impact), rounded
  to an odd number of samples at the log's rate and at least 3 samples. The *same* average is
  applied to the measured torque, so a linear estimate error is unchanged by it. On a half-sine
  of half-width H (duration D = 3 H / 2) it lowers the peak by ``sin(x) / x`` with
  ``x = pi W / (2 D) = pi / 30``: 0.18 %. Raw peaks are kept beside the smoothed ones.
- **Transient window.** An impact's observer metrics are taken from onset to the earliest of
  its end + ``tail`` (the estimate's lag), the next impact's onset, and onset + 0.5 s (force
  after 0.5 s is quasi-static, ISO/TS 15066).
- **Transient or rest.** An impact is *transient* when the measured torque rises to a peak and
  falls below half of it again inside that window; otherwise it is a quasi-static *rest*
  segment (the link resting or pressing on the pad), reported but kept out of the averages.
- **Levant's condition** per impact: the HOSM differentiator Eq. 19 is exact while
  ``N >= max |d tau_d / dt| / J_hat`` (:mod:`iso15066_report.core.observers.estimators`, "Choice of N"); the
  rate is the largest slope of the smoothed measured torque over the transient window.
- **Free-motion residual** (model fit): in the approach before the first impact, with the device
  force at its noise floor, tau_d = 0, so an estimate should be near zero. Its RMS there (after a fixed
  :data:`~.free_motion.FREE_MOTION_SMOOTHING` average that removes chattering, not model
  error), relative to the trial's mean transient peak, is flagged above
  :data:`~.free_motion.FREE_MOTION_THRESHOLD` on the HOSM estimate (the unfiltered model Eq. 16;
  the simple DOB's is reported beside it); :mod:`.free_motion` computes it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Sequence

import numpy as np

from ...defaults import BASELINE_WINDOW, QUASI_STATIC_DELAY, TAIL_WINDOW
from ..record import ObserverAggregate, ObserverImpactMetrics
from ..impacts.metrics import (Impact, baseline, gamma, half_width, integral_error,
                               relative_peak_error)


#: [-] moving-average window as a fraction of the measured torque's half-width.
SMOOTHING_FRACTION = 0.1
#: Shortest moving average [samples] (odd).
MIN_SMOOTHING_SAMPLES = 3


ImpactKind = Literal["transient", "rest"]


def smoothing_samples(window: float, dt: float) -> int:
    """Odd number of samples (at least :data:`MIN_SMOOTHING_SAMPLES`) closest to ``window``.

    >>> smoothing_samples(0.020, 0.001), smoothing_samples(0.0, 0.001)
    (21, 3)
    """
    n = int(round(window / dt)) if window > 0 and dt > 0 else 0
    n = max(MIN_SMOOTHING_SAMPLES, n)
    return n if n % 2 else n + 1


def moving_average(signal: np.ndarray, samples: int) -> np.ndarray:
    """Centred (zero-phase) moving average over ``samples`` (odd); shorter, still centred
    where the record ends. ``samples`` <= 1 returns a copy.

    >>> moving_average(np.array([0.0, 0.0, 3.0, 0.0, 0.0]), 3).tolist()
    [0.0, 1.0, 1.0, 1.0, 0.0]
    """
    x = np.asarray(signal, dtype=np.float64)
    if samples <= 1 or x.size == 0:
        return x.copy()
    h = samples // 2
    n = x.size
    c = np.concatenate(([0.0], np.cumsum(x)))
    k = np.arange(n)
    # the largest centred window that fits: k - m .. k + m with m = min(h, k, n - 1 - k)
    m = np.minimum(h, np.minimum(k, n - 1 - k))
    return (c[k + m + 1] - c[k - m]) / (2 * m + 1)


def transient_window(t: np.ndarray, impact: Impact, next_onset: int | None = None,
                     tail: float = TAIL_WINDOW,
                     transient_duration: float | None = QUASI_STATIC_DELAY) -> tuple[int, int]:
    """(start, stop) indices, stop exclusive: onset to the earliest of end + ``tail``, the next
    onset and onset + ``transient_duration`` (None: no such cap)."""
    t = np.asarray(t, dtype=np.float64)
    stop = int(np.searchsorted(t, impact.end_time + tail, side="right"))
    if transient_duration is not None:
        stop = min(stop, int(np.searchsorted(t, impact.onset_time + transient_duration,
                                             side="right")))
    if next_onset is not None:
        stop = min(stop, next_onset)
    return impact.onset, max(stop, impact.onset + 1)


@dataclass(frozen=True)
class ImpactBasis:
    """What an impact's observer metrics stand on.

    Attributes
    ----------
    kind : str
        ``"transient"`` or ``"rest"`` (module notes).
    window : tuple of int
        (start, stop) of :func:`transient_window`.
    measured_half_width : float or None
        [s] of the measured torque in the window; None for a rest segment.
    smoothing_samples : int
        Moving-average length for this impact.
    smoothing_window : float
        [s] ``smoothing_samples x dt``.
    rest_window : float or None
        [s] a rest segment: the measured torque does not fall below half its peak within this
        long after onset (the window it was followed in); None for a transient impact.
    """

    kind: ImpactKind
    window: tuple[int, int]
    measured_half_width: float | None
    smoothing_samples: int
    smoothing_window: float
    rest_window: float | None = None


def impact_basis(t: np.ndarray, measured_torque: np.ndarray, impact: Impact, *,
                 next_onset: int | None = None, tail: float = TAIL_WINDOW,
                 transient_duration: float | None = QUASI_STATIC_DELAY,
                 fraction: float = SMOOTHING_FRACTION) -> ImpactBasis:
    """Window, kind and smoothing of one impact (module notes).

    >>> t = np.arange(0.0, 2.0, 0.001)
    >>> tau = np.where((t > 0.5) & (t < 0.8), 20 * np.sin(np.pi * (t - 0.5) / 0.3), 0.0)
    >>> from iso15066_report.assessment.impacts.metrics import segment_impacts
    >>> b = impact_basis(t, tau, segment_impacts(t, tau, noise_std=0.01)[0])
    >>> b.kind, round(b.measured_half_width, 3), b.smoothing_samples
    ('transient', 0.2, 21)
    """
    t = np.asarray(t, dtype=np.float64)
    measured = np.asarray(measured_torque, dtype=np.float64)
    dt = float(np.median(np.diff(t))) if t.size > 1 else 1.0
    start, stop = transient_window(t, impact, next_onset, tail, transient_duration)
    peak = start + int(np.argmax(measured[start:stop]))
    width = half_width(t, measured, peak, start, stop)
    if width is not None:
        n = smoothing_samples(fraction * width, dt)
        return ImpactBasis("transient", (start, stop), width, n, n * dt)
    n = smoothing_samples(fraction * (t[stop - 1] - t[start]) / 2.0, dt)
    return ImpactBasis("rest", (start, stop), None, n, n * dt, float(t[stop - 1] - t[start]))


def scoring_window(t: np.ndarray, impact: Impact, next_onset: int | None = None,
                   tail: float = TAIL_WINDOW,
                   transient_duration: float | None = None) -> tuple[int, int]:
    """(start, stop) indices, stop exclusive, an estimate is scored over: the
    :func:`transient_window`, and without a cap (``transient_duration`` None) at least up to the
    impact's end (and never past ``next_onset``)."""
    start, stop = transient_window(t, impact, next_onset, tail, transient_duration)
    if transient_duration is None:
        hi = len(t) if next_onset is None else next_onset
        stop = max(stop, min(impact.end + 1, hi))
    return start, stop


def estimate_metrics(
    t: np.ndarray, measured_torque: np.ndarray, estimate: np.ndarray, impact: Impact, *,
    observer: str, previous_end: int | None = None, next_onset: int | None = None,
    baseline_window: float = BASELINE_WINDOW, tail: float = TAIL_WINDOW,
    baseline_value: float | None = None, smoothing_samples: int = 1,
    transient_duration: float | None = None,
) -> ObserverImpactMetrics:
    """nu, peak lag, half-width and Eq. 25 of one estimate over one impact, over the
    :func:`scoring_window`.

    Parameters
    ----------
    t, measured_torque, estimate : ndarray
        [s] control-clock times; [N m] the measured contact torque (force x lever arm) and
        the observer's estimate on the same clock.
    impact : Impact
        From :func:`~iso15066_report.assessment.impacts.metrics.segment_impacts` on the same clock.
    observer : str
        The observer whose estimate it is (``"simple"`` or ``"hosm"``), named in the result.
    previous_end, next_onset : int, optional
        Indices of neighbouring impacts; the window and the half-width search stay between them.
    baseline_window, tail : float
        [s] see :data:`~iso15066_report.defaults.BASELINE_WINDOW`, ``TAIL_WINDOW``.
    baseline_value : float, optional
        [N m] use this baseline instead of the median before onset (for a re-impact whose
        pre-onset window still holds the previous impact's decaying estimate).
    smoothing_samples : int
        Centred moving average applied alike to both signals before the peaks (1: raw).
    transient_duration : float, optional
        [s] cap the window at onset + this (:func:`transient_window`); None: no cap.

    Returns
    -------
    ObserverImpactMetrics
        The numbers after the moving average (raw when ``smoothing_samples`` is 1), and raw.

    >>> from iso15066_report.assessment.impacts.metrics import segment_impacts
    >>> t = np.arange(0.0, 2.0, 0.001)
    >>> tau = np.where((t > 0.5) & (t < 0.8), 20 * np.sin(np.pi * (t - 0.5) / 0.3), 0.0)
    >>> est = 0.5 + 0.9 * np.interp(t - 0.02, t, tau)        # offset 0.5, 10 % low, 20 ms late
    >>> imp = segment_impacts(t, tau, noise_std=0.01)[0]
    >>> m = estimate_metrics(t, tau, est, imp, observer="hosm", smoothing_samples=21)
    >>> round(m.baseline, 3), round(m.nu, 3), round(m.peak_lag, 3), round(m.half_width, 2)
    (0.5, -0.1, 0.02, 0.2)
    """
    t = np.asarray(t, dtype=np.float64)
    measured_torque = np.asarray(measured_torque, dtype=np.float64)
    estimate = np.asarray(estimate, dtype=np.float64)
    base = (baseline(estimate, t, impact.onset_time, baseline_window)
            if baseline_value is None else float(baseline_value))
    lo = 0 if previous_end is None else previous_end + 1
    hi = estimate.size if next_onset is None else next_onset
    start, stop = scoring_window(t, impact, next_onset, tail, transient_duration)
    # Smooth the stretch between the neighbouring impacts only (cheap, and no neighbour leaks in).
    raw_measured = measured_torque[lo:hi]
    raw_corrected = estimate[lo:hi] - base
    measured_s = moving_average(raw_measured, smoothing_samples)
    corrected_s = moving_average(raw_corrected, smoothing_samples)
    a, b = start - lo, stop - lo
    measured_peak = a + int(np.argmax(measured_s[a:b]))
    estimated_peak = a + int(np.argmax(corrected_s[a:b]))
    a_meas = float(measured_s[measured_peak])
    a_est = float(corrected_s[estimated_peak])
    nu = relative_peak_error(a_est, a_meas)
    a_meas_raw = float(np.max(raw_measured[a:b]))
    a_est_raw = float(np.max(raw_corrected[a:b]))
    tt = t[lo:hi]
    return ObserverImpactMetrics(
        observer=observer, baseline=base, measured_peak=a_meas, estimated_peak=a_est, nu=nu,
        abs_nu=abs(nu), peak_lag=float(tt[estimated_peak] - tt[measured_peak]),
        half_width=half_width(tt, corrected_s, estimated_peak),
        integral_error=integral_error(tt[a:b], measured_s[a:b], corrected_s[a:b]),
        measured_peak_raw=a_meas_raw, estimated_peak_raw=a_est_raw,
        nu_raw=relative_peak_error(a_est_raw, a_meas_raw),
    )


def max_torque_rate(t: np.ndarray, measured_torque: np.ndarray, window: tuple[int, int],
                    smoothing_samples: int) -> float:
    """[N m/s] largest |d tau / dt| of the smoothed measured torque over ``window``.

    >>> t = np.arange(0.0, 1.0, 0.001)
    >>> round(max_torque_rate(t, 5.0 * t, (100, 900), 3), 6)   # a 5 N m/s ramp
    5.0
    """
    start, stop = window
    lo, hi = max(0, start - smoothing_samples), min(len(t), stop + smoothing_samples)
    smooth = moving_average(np.asarray(measured_torque, dtype=np.float64)[lo:hi],
                            smoothing_samples)
    slope = np.abs(np.diff(smooth) / np.diff(np.asarray(t, dtype=np.float64)[lo:hi]))
    a, b = start - lo, stop - lo
    return float(np.max(slope[a:max(a + 1, b - 1)])) if slope.size else 0.0


def _mean(values: Sequence[float | None]) -> tuple[float | None, int]:
    kept = [v for v in values if v is not None]
    return (float(np.mean(kept)) if kept else None), len(kept)


def aggregate(observer: str, metrics: Sequence[ObserverImpactMetrics]) -> ObserverAggregate:
    """Mean and spread of one observer's metrics over several impacts, with the counts behind
    them.

    ``std_abs_nu`` is the sample standard deviation (ddof 1), None for fewer than 2 impacts.

    >>> ms = [ObserverImpactMetrics("hosm", 0, 1, 1 + nu, nu, abs(nu), 0.01, 0.3, 0.1)
    ...       for nu in (-0.1, -0.3)]
    >>> a = aggregate("hosm", ms)
    >>> a.n_impacts, round(a.mean_abs_nu, 3), round(a.std_abs_nu, 4), a.mean_half_width
    (2, 0.2, 0.1414, 0.3)
    """
    n = len(metrics)
    abs_nu = np.array([m.abs_nu for m in metrics], dtype=np.float64)
    mean_hw, n_hw = _mean([m.half_width for m in metrics])
    return ObserverAggregate(
        observer=observer,
        n_impacts=n,
        mean_abs_nu=float(abs_nu.mean()) if n else None,
        std_abs_nu=float(abs_nu.std(ddof=1)) if n >= 2 else None,
        mean_nu=float(np.mean([m.nu for m in metrics])) if n else None,
        n_half_width=n_hw,
        mean_half_width=mean_hw,
        mean_peak_lag=_mean([m.peak_lag for m in metrics])[0],
        mean_integral_error=_mean([m.integral_error for m in metrics])[0],
    )


def paired_gamma(
    hosm: Sequence[ObserverImpactMetrics], simple: Sequence[ObserverImpactMetrics], *,
    absolute: bool = False,
) -> tuple[float | None, int]:
    """gamma over paired impacts (same impacts, both observers), and how many it stands on.

    Uses the mean relative amplitude of each observer and its mean half-width over the
    impacts where both half-widths exist; None when there is no such impact.

    - ``absolute=False`` (the paper's form): the amplitude is ``1 + nu`` (= A_hat / A_meas,
      the paper's ``1 - nu`` for an underestimate). A larger estimated amplitude scores
      higher, so an observer that *overestimates* the peak gains gamma.
    - ``absolute=True``: the amplitude is ``1 - |nu|``, the accuracy of the peak, so an
      overestimate costs what an underestimate of the same size costs. For underestimates
      (the paper's impacts: nu 8.5 % and 21.8 % low) both forms agree.

    >>> from types import SimpleNamespace as S
    >>> h, s = [S(nu=0.25, half_width=0.2)], [S(nu=-0.2, half_width=0.2)]
    >>> round(paired_gamma(h, s)[0], 4), round(paired_gamma(h, s, absolute=True)[0], 4)
    (0.5625, -0.0625)
    """
    if len(hosm) != len(simple):
        raise ValueError(f"unpaired metrics: {len(hosm)} HOSM against {len(simple)} simple")
    pairs = [(h, s) for h, s in zip(hosm, simple)
             if h.half_width is not None and s.half_width is not None]
    if not pairs:
        return None, 0

    def amplitude(m: ObserverImpactMetrics) -> float:
        return 1.0 - abs(m.nu) if absolute else 1.0 + m.nu

    amp_h = float(np.mean([amplitude(h) for h, _ in pairs]))
    amp_s = float(np.mean([amplitude(s) for _, s in pairs]))
    hw_h = float(np.mean([h.half_width for h, _ in pairs]))  # type: ignore[misc]
    hw_s = float(np.mean([s.half_width for _, s in pairs]))  # type: ignore[misc]
    if amp_s <= 0 or hw_h <= 0 or hw_s <= 0:
        return None, len(pairs)
    return gamma(amp_h, hw_h, amp_s, hw_s), len(pairs)
