"""Checks every decoded trial passes before it is analysed.

Each failure is a :class:`~iso15066_report.errors.LogFormatError` naming the file, the signal
and the first bad index and time. Limits come from ``[validation]`` of ``campaign.toml``
(:class:`~.campaign_sections.ValidationSettings`).
"""

from __future__ import annotations

import numpy as np

from ...defaults import NOISE_FACTOR, THRESHOLD_FRACTION
from ...errors import LogFormatError
from ..campaign.campaign_sections import ValidationSettings
from ..recordings.decoded import DecodedLog

MIN_SAMPLES = 10
"""Fewer samples than this on either clock cannot hold an impact."""

_MAD_TO_SIGMA = 1.4826  # sigma of a normal distribution per median absolute deviation


def _first(hits: np.ndarray) -> int | None:
    """The first index where ``hits`` is true, else None."""
    index = int(np.argmax(hits)) if hits.size else 0
    return index if hits.size and hits[index] else None


def check_times(path: str, name: str, t: np.ndarray, settings: ValidationSettings) -> None:
    """Strictly increasing, finite, a plausible rate, no period more than the tolerance off.

    Two tests of the rate: every sample period must lie within ``max_period_deviation`` (a
    fraction) of the median period (gaps, bursts), and the mean rates of the first and the last
    quarter of the record must agree within ``max_rate_drift`` (a slowly drifting clock).
    """
    if t.size < MIN_SAMPLES:
        raise LogFormatError(f"{path}: {name} has {t.size} samples; at least {MIN_SAMPLES} needed")
    _check_finite(path, name, t, None)
    periods = np.diff(t)
    bad = _first(periods <= 0.0)
    if bad is not None:
        i = bad + 1
        kind = "duplicated" if t[i] - t[i - 1] == 0.0 else "non-monotonic"
        raise LogFormatError(
            f"{path}: {name} timestamps are {kind} at index {i} (t = {t[i]:.6f} s after "
            f"{t[i - 1]:.6f} s)"
        )
    period = float(np.median(periods))
    rate = 1.0 / period
    if not settings.min_rate <= rate <= settings.max_rate:
        raise LogFormatError(
            f"{path}: {name} sample rate {rate:.4g} Hz is outside {settings.min_rate:g} to "
            f"{settings.max_rate:g} Hz (check the time unit of the mapping)"
        )
    tolerance = settings.max_period_deviation
    worst = _first(np.abs(periods - period) / period > tolerance)
    if worst is not None:
        i = worst + 1
        raise LogFormatError(
            f"{path}: {name} sample period drifts: {(t[i] - t[i - 1]) * 1e3:.4g} ms at index {i} "
            f"(t = {t[i]:.6f} s) against the median {period * 1e3:.4g} ms (tolerance "
            f"{settings.max_period_deviation:.0%})"
        )
    quarter = (t.size - 1) // 4
    if quarter >= MIN_SAMPLES:
        early = quarter / float(t[quarter] - t[0])
        late = quarter / float(t[-1] - t[-1 - quarter])
        if abs(late - early) > settings.max_rate_drift * early:
            raise LogFormatError(
                f"{path}: {name} sample rate drifts from {early:.6g} Hz (first quarter, up to "
                f"t = {t[quarter]:.3f} s) to {late:.6g} Hz (last quarter), more than "
                f"{settings.max_rate_drift:.1%}"
            )


def _check_finite(path: str, name: str, values: np.ndarray, t: np.ndarray | None) -> None:
    i = _first(~np.isfinite(values))
    if i is not None:
        when = f" (t = {t[i]:.6f} s)" if t is not None and i < t.size else ""
        raise LogFormatError(f"{path}: signal '{name}' is {values[i]} at index {i}{when}")


def force_noise(force: np.ndarray) -> float:
    """[N] noise sigma of the force from its sample-to-sample differences (robust to impacts).

    sigma = 1.4826 MAD(diff(force)) / sqrt(2): differencing removes the slow impact shape and
    doubles the variance of white noise.
    """
    steps = np.diff(force)  # each median partitions it in place: the median of the absolute
    median = np.median(steps, overwrite_input=True)  # deviations does not depend on the order
    np.subtract(steps, median, out=steps)
    np.abs(steps, out=steps)
    return float(_MAD_TO_SIGMA * np.median(steps, overwrite_input=True) / np.sqrt(2.0))


def check_decoded(log: DecodedLog, settings: ValidationSettings) -> None:
    """Validate the signals of a decoded trial (raises ``LogFormatError``)."""
    path, trial = log.path, log.trial
    check_times(path, "control clock 't'", trial.t, settings)
    check_times(path, "force clock 'force_t'", trial.force_t, settings)
    signals = {
        "motor_position": trial.motor_position,
        "motor_torque": trial.motor_torque,
        "motor_velocity": trial.motor_velocity,
        "load_position": trial.load_position,
        "online_estimate": trial.online_estimate,
    }
    for name, values in signals.items():
        if values is None:
            continue
        if values.shape != trial.t.shape:
            raise LogFormatError(
                f"{path}: signal '{name}' has {values.size} samples, the control clock {trial.t.size}"
            )
        _check_finite(path, name, values, trial.t)
    if trial.force.shape != trial.force_t.shape:
        raise LogFormatError(
            f"{path}: signal 'force' has {trial.force.size} samples, its clock {trial.force_t.size}"
        )
    _check_finite(path, "force", trial.force, trial.force_t)
    _check_range(path, "force", trial.force, trial.force_t, settings.max_abs_force, "N")
    _check_range(path, "motor_torque", trial.motor_torque, trial.t, settings.max_abs_motor_torque, "N m")
    baseline = float(np.median(trial.force))
    rise = float(np.max(trial.force)) - baseline
    sigma = force_noise(trial.force)
    needed = max(settings.force_noise_multiple * sigma, settings.min_force_rise)
    if not rise > needed:
        raise LogFormatError(
            f"{path}: signal 'force' never rises above its noise: peak {rise:.4g} N above the "
            f"baseline {baseline:.4g} N, needed {needed:.4g} N ({settings.force_noise_multiple:g} x "
            f"noise {sigma:.3g} N, at least {settings.min_force_rise:g} N)"
            + (f"; {log.force_source}" if log.force_source else "")
        )


def _check_range(path: str, name: str, values: np.ndarray, t: np.ndarray, limit: float, unit: str) -> None:
    i = _first(np.abs(values) > limit)
    if i is not None:
        raise LogFormatError(
            f"{path}: signal '{name}' is {values[i]:.4g} {unit} at index {i} (t = {t[i]:.6f} s), "
            f"beyond the plausible {limit:g} {unit}: units out of range (check the mapping)"
        )


def impact_is_complete(force: np.ndarray, fraction: float = THRESHOLD_FRACTION,
                       noise_multiple: float = NOISE_FACTOR) -> bool:
    """True when the force falls back below the impact threshold after its peak.

    The threshold is the impact definition's (the ``[analysis]`` settings the metrics use):
    ``fraction`` of the peak above baseline and at least ``noise_multiple`` times the force
    noise. A truncated
    file is salvaged only when this holds for its intact part.
    """
    if force.size < MIN_SAMPLES:
        return False
    baseline = float(np.median(force))
    peak_index = int(np.argmax(force))
    rise = float(force[peak_index]) - baseline
    threshold = max(fraction * rise, noise_multiple * force_noise(force))
    after = force[peak_index:] - baseline
    return bool(rise > 0 and np.any(after < threshold))
