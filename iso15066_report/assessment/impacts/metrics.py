"""Impact metrics: segmentation, peaks, relative errors, half-width, gamma (Eq. 26), Eq. 25.

How an observer's estimate is scored against the measured torque over one impact (smoothing,
transient window, Levant check, free-motion residual, aggregates) is in
:mod:`iso15066_report.assessment.observer_scores.observer_metrics`, built on the functions here.

Definitions (one place for each):

- An impact is a contiguous span where the measured force exceeds a threshold: the larger of a
  fraction (default 5 %) of the trial's peak and a multiple (default 3) of the device noise.
  Spans shorter than ``min_duration`` are noise spikes and dropped; the remaining spans closer
  than ``merge_gap`` are one impact (a bounce that dips below and re-crosses the threshold).
- nu = (A_est - A_meas) / A_meas, signed (the report shows |nu|); the estimate's baseline (its
  median before onset) is subtracted first. For a re-impact whose pre-onset window overlaps the
  previous impact's window (onset to end + tail) the baseline of the first impact of that
  cluster is used, since the estimate has not yet settled.
- t_peak: the estimate's width at half its peak (the paper's half-width).
- gamma: Eq. 26 in the *positive* convention, see :func:`gamma`.
- Eq. 25: integral of the absolute error over the integral of the measured torque.

Every function takes numpy arrays and floats, so it works on any data, not just this package's
logs.

Examples
--------
>>> import numpy as np
>>> t = np.arange(0.0, 2.0, 0.001)
>>> force = np.where((t > 0.5) & (t < 0.8), 100 * np.sin(np.pi * (t - 0.5) / 0.3), 0.0)
>>> [(round(i.onset_time, 3), round(i.peak_time, 3), round(i.peak_force)) for i in
...  segment_impacts(t, force, noise_std=0.5)]
[(0.505, 0.65, 100)]
>>> round(gamma_from_errors(0.085, 0.26, 0.218, 0.30), 3)   # the paper's four figures
0.35
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...defaults import (BASELINE_WINDOW, MERGE_GAP, MIN_IMPACT_DURATION, NOISE_FACTOR,
                         QUASI_STATIC_DELAY, THRESHOLD_FRACTION)

@dataclass(frozen=True)
class Impact:
    """One impact found in a force record (indices into the arrays given).

    Attributes
    ----------
    onset, peak, end : int
        Sample index of the first sample above the threshold, of the peak, of the last sample
        above the threshold.
    onset_time, peak_time, end_time : float
        [s] the same as times.
    peak_force : float
        [N] peak of the force.
    threshold : float
        [N] the threshold used.
    """

    onset: int
    peak: int
    end: int
    onset_time: float
    peak_time: float
    end_time: float
    peak_force: float
    threshold: float

    @property
    def duration(self) -> float:
        """[s] ``end_time - onset_time``."""
        return self.end_time - self.onset_time


def device_noise_std(force: np.ndarray) -> float:
    """[N] robust estimate of white measurement noise: MAD of first differences / sqrt 2.

    Differences cancel the slow contact force and double the noise variance; the median
    absolute deviation ignores the few large differences at the impact's flanks.

    >>> rng = np.random.default_rng(0)
    >>> round(device_noise_std(rng.normal(0.0, 0.5, 20_000)), 2)
    0.5
    """
    force = np.asarray(force, dtype=np.float64)
    if force.size < 3:
        return 0.0
    d = np.diff(force)
    mad = np.median(np.abs(d - np.median(d)))
    return float(1.482602218505602 * mad / np.sqrt(2.0))


def impact_threshold(
    force: np.ndarray,
    *,
    noise: float | None = None,
    threshold_fraction: float = THRESHOLD_FRACTION,
    noise_factor: float = NOISE_FACTOR,
) -> float:
    """[N] the segmentation threshold ``max(fraction * peak, noise_factor * noise)``."""
    force = np.asarray(force, dtype=np.float64)
    sigma = device_noise_std(force) if noise is None else float(noise)
    peak = float(np.max(force)) if force.size else 0.0
    return max(threshold_fraction * peak, noise_factor * sigma)


def segment_impacts(
    t: np.ndarray,
    force: np.ndarray,
    *,
    noise_std: float | None = None,
    threshold_fraction: float = THRESHOLD_FRACTION,
    noise_factor: float = NOISE_FACTOR,
    merge_gap: float = MERGE_GAP,
    min_duration: float = MIN_IMPACT_DURATION,
) -> tuple[Impact, ...]:
    """Impacts in a force record: spans above the threshold.

    Parameters
    ----------
    t : ndarray
        [s] sample times, increasing.
    force : ndarray
        [N] measured force, >= 0 in compression.
    noise_std : float, optional
        [N] device noise; estimated with :func:`device_noise_std` when omitted.
    threshold_fraction, noise_factor : float
        Threshold ``max(threshold_fraction * max(force), noise_factor * noise_std)``.
    merge_gap : float
        [s] spans separated by less than this (a bounce re-crossing the threshold) are one.
    min_duration : float
        [s] spans shorter than this are dropped as noise spikes (before merging).

    Returns
    -------
    tuple of Impact
        In time order; empty when the force never rises above the threshold for long enough.
    """
    t = np.asarray(t, dtype=np.float64)
    force = np.asarray(force, dtype=np.float64)
    if t.shape != force.shape or t.ndim != 1:
        raise ValueError(f"t and force must be 1-D of equal length, got {t.shape}, {force.shape}")
    if force.size == 0:
        return ()
    sigma = device_noise_std(force) if noise_std is None else float(noise_std)
    threshold = impact_threshold(
        force, noise=sigma, threshold_fraction=threshold_fraction, noise_factor=noise_factor
    )
    above = force > threshold
    if not above.any():
        return ()
    edges = np.diff(above.astype(np.int8))
    starts = list(np.flatnonzero(edges == 1) + 1)
    ends = list(np.flatnonzero(edges == -1))
    if above[0]:
        starts.insert(0, 0)
    if above[-1]:
        ends.append(force.size - 1)
    spans: list[list[int]] = []
    for s, e in zip(starts, ends):
        if t[e] - t[s] < min_duration:
            continue  # a noise spike (dropped before merging, so spikes never chain up)
        if spans and t[s] - t[spans[-1][1]] < merge_gap:
            spans[-1][1] = e
        else:
            spans.append([s, e])
    impacts = []
    for s, e in spans:
        p = s + int(np.argmax(force[s : e + 1]))
        impacts.append(
            Impact(
                onset=int(s), peak=int(p), end=int(e),
                onset_time=float(t[s]), peak_time=float(t[p]), end_time=float(t[e]),
                peak_force=float(force[p]), threshold=float(threshold),
            )
        )
    return tuple(impacts)


def impact_on_control_clock(t: np.ndarray, measured: np.ndarray, impact: Impact,
                            offset: float) -> Impact | None:
    """An impact found on the force device's clock, as indices on the control loop's clock.

    Its span is moved by the clock offset and cut to the control samples inside it; the peak
    is the highest ``measured`` sample of that span.

    Parameters
    ----------
    t : numpy.ndarray
        [s] the control loop's sample times, increasing.
    measured : numpy.ndarray
        [N m] the measured contact torque on the control clock (force x lever arm), same
        length as ``t``.
    impact : Impact
        The impact on the device clock (its times are used, not its indices).
    offset : float
        [s] the control clock minus the device clock.

    Returns
    -------
    Impact or None
        Indices and times on the control clock, the peak of ``measured`` [N m] as its
        ``peak_force``, the device's ``threshold`` [N] kept; None when no control sample lies
        inside the moved span (the impact is outside the control record).

    >>> t = np.arange(0.0, 1.0, 0.1)  # control samples every 0.1 s
    >>> on_device = Impact(0, 0, 0, 0.2, 0.3, 0.6, 9.0, 1.0)  # 0.2 s to 0.6 s
    >>> moved = impact_on_control_clock(t, t * (1.0 - t), on_device, offset=0.05)
    >>> moved.onset, moved.peak, moved.end, round(moved.peak_force, 2)  # 0.3 s, 0.5 s, 0.6 s
    (3, 5, 6, 0.25)
    """
    onset = int(np.searchsorted(t, impact.onset_time + offset, side="left"))
    end = int(np.searchsorted(t, impact.end_time + offset, side="right")) - 1
    if onset >= t.size or end < 0 or end < onset:
        return None
    peak = onset + int(np.argmax(measured[onset : end + 1]))
    return Impact(onset, peak, end, float(t[onset]), float(t[peak]), float(t[end]),
                  float(measured[peak]), impact.threshold)


def quasi_static_force(
    t: np.ndarray, force: np.ndarray, impact: Impact, delay: float = QUASI_STATIC_DELAY
) -> float | None:
    """[N] highest force of the impact more than ``delay`` after its onset, None if none.

    >>> t = np.arange(0.0, 1.5, 0.001)
    >>> f = np.where(t > 0.2, 80.0, 0.0)
    >>> imp = segment_impacts(t, f, noise_std=0.1)[0]
    >>> quasi_static_force(t, f, imp)
    80.0
    """
    t = np.asarray(t, dtype=np.float64)
    sl = slice(impact.onset, impact.end + 1)
    mask = t[sl] > impact.onset_time + delay
    if not mask.any():
        return None
    return float(np.max(np.asarray(force, dtype=np.float64)[sl][mask]))


def baseline(estimate: np.ndarray, t: np.ndarray, onset_time: float,
             window: float = BASELINE_WINDOW) -> float:
    """[N m] median of the estimate over ``[onset - window, onset)`` (0 with no samples there)."""
    t = np.asarray(t, dtype=np.float64)
    mask = (t >= onset_time - window) & (t < onset_time)
    if not mask.any():
        return 0.0
    return float(np.median(np.asarray(estimate, dtype=np.float64)[mask]))


def relative_peak_error(estimated_peak: float, measured_peak: float) -> float:
    """Signed relative peak amplitude error nu = (A_est - A_meas) / A_meas [-].

    >>> relative_peak_error(18.0, 20.0)
    -0.1
    """
    if measured_peak == 0:
        raise ValueError("measured peak is 0: the relative error is undefined")
    return (estimated_peak - measured_peak) / measured_peak


def half_width(t: np.ndarray, signal: np.ndarray, peak_index: int,
               lo: int = 0, hi: int | None = None) -> float | None:
    """[s] width of ``signal`` at half its value at ``peak_index`` (t_peak of Eq. 26).

    The crossings on both sides of the peak are interpolated linearly between samples.
    ``lo``/``hi`` bound the search (indices, ``hi`` exclusive). Returns None when the signal
    does not fall to half on both sides within the bounds, or the peak is not positive.

    >>> t = np.arange(0.0, 1.0, 0.001)
    >>> tri = np.maximum(0.0, 1.0 - np.abs(t - 0.5) / 0.1)   # triangle, base 0.2 s
    >>> round(half_width(t, tri, 500), 6)
    0.1
    """
    t = np.asarray(t, dtype=np.float64)
    y = np.asarray(signal, dtype=np.float64)
    hi = y.size if hi is None else min(hi, y.size)
    half = 0.5 * y[peak_index]
    if not half > 0:
        return None
    left = np.flatnonzero(y[lo:peak_index] < half)
    right = np.flatnonzero(y[peak_index:hi] < half)
    if left.size == 0 or right.size == 0:
        return None
    i = lo + int(left[-1])  # y[i] < half <= y[i+1]
    j = peak_index + int(right[0])  # y[j-1] >= half > y[j]
    t_left = t[i] + (half - y[i]) * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    t_right = t[j - 1] + (y[j - 1] - half) * (t[j] - t[j - 1]) / (y[j - 1] - y[j])
    return float(t_right - t_left)


def integral_error(t: np.ndarray, measured: np.ndarray, estimate: np.ndarray) -> float | None:
    """Eq. 25: ``int |tau_d - tau_d_hat| dt / int |tau_d| dt`` over the samples given [-].

    Trapezoidal rule; None when the measured integral is 0.

    >>> t = np.linspace(0.0, 1.0, 101)
    >>> round(integral_error(t, np.ones(101), np.full(101, 0.9)), 12)
    0.1
    """
    t = np.asarray(t, dtype=np.float64)
    measured = np.asarray(measured, dtype=np.float64)
    estimate = np.asarray(estimate, dtype=np.float64)
    denominator = float(np.trapezoid(np.abs(measured), t))
    if denominator == 0:
        return None
    return float(np.trapezoid(np.abs(measured - estimate), t)) / denominator


def gamma(
    peak_hosm: float, half_width_hosm: float, peak_simple: float, half_width_simple: float
) -> float:
    """Observer performance gamma of Eq. 26, positive when HOSM outperforms simple [-].

    ``gamma = (A_hat_HOSM / t_peak_HOSM) / (A_hat_simple / t_peak_simple) - 1``: how much more
    estimated amplitude per unit of peak half-width the HOSM observer delivers. Eq. 26 as
    printed is ``1 - ratio``, which is -0.350 for the paper's figures although the text says
    "HOSM outperforms simple by 35 %"; this package reports the positive form
    (an erratum of the source paper, docs/paper-reproduction.md). The amplitudes may be
    absolute [N m] or relative to the measured peak.

    >>> round(gamma(0.915, 0.26, 0.782, 0.30), 3)
    0.35
    """
    if half_width_hosm <= 0 or half_width_simple <= 0 or peak_simple <= 0:
        raise ValueError("half-widths and the simple observer's peak must be positive")
    return (peak_hosm / half_width_hosm) / (peak_simple / half_width_simple) - 1.0


def gamma_from_errors(
    nu_hosm: float, t_peak_hosm: float, nu_simple: float, t_peak_simple: float
) -> float:
    """gamma from the paper's figures: relative peak *underestimation* nu and half-widths.

    Eq. 26 right-hand side with ``A_hat = (1 - nu) A`` and the sign of :func:`gamma`:
    ``(1 - nu_HOSM) t_peak,simple / ((1 - nu_simple) t_peak,HOSM) - 1``.

    >>> round(gamma_from_errors(0.085, 0.26, 0.218, 0.30), 4)   # Section 5.3: 35 %
    0.3501
    """
    return gamma(1.0 - nu_hosm, t_peak_hosm, 1.0 - nu_simple, t_peak_simple)


def eq26_as_printed(
    nu_hosm: float, t_peak_hosm: float, nu_simple: float, t_peak_simple: float
) -> float:
    """Eq. 26 exactly as printed, ``1 - (1 - nu_H) t_S / ((1 - nu_S) t_H)`` (= -gamma).

    >>> round(eq26_as_printed(0.085, 0.26, 0.218, 0.30), 3)
    -0.35
    """
    return -gamma_from_errors(nu_hosm, t_peak_hosm, nu_simple, t_peak_simple)
