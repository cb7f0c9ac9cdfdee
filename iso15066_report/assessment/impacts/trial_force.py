"""A trial's force as the verdict judges it.

The chosen low-pass (``[analysis] force_filter``) replaces the recorded samples for everything
after it (segmentation, peaks, quasi-static force, fit, the observers' reference); the impacts
are segmented in the judged force and, with a filter, in the recorded samples too, because what
the device resolved is judged on its own samples (:func:`filter_findings`: what the filter did to
each impact). Without any impact the trial says why (:func:`no_impact_reason`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from . import force_filter, metrics
from ...io.recordings.trial import Trial
from ..record import AnalysisSettings, CheckReason, FilterFinding, ImpactResult


def median_rate(t: np.ndarray) -> float:
    """[Hz] the median sample rate of the times ``t`` [s] (0 with fewer than two samples)."""
    if t.size < 2:
        return 0.0
    return float(1.0 / np.median(np.diff(t)))


@dataclass(frozen=True)
class JudgedForce:
    """A trial's force as recorded and as judged, and the impacts segmented in each.

    Attributes
    ----------
    raw : numpy.ndarray
        [N] the device's samples as recorded.
    noise : float
        [N] the device's white measurement noise, estimated from the recorded samples.
    rate : float
        [Hz] the device's median sample rate.
    filtered : bool
        True when the chosen low-pass replaced the recorded samples in the trial.
    impacts : list of metrics.Impact
        The impacts of the judged (filtered or recorded) force.
    recorded_impacts : list of metrics.Impact
        The impacts of the recorded samples (``impacts`` without a filter).
    """

    raw: np.ndarray
    noise: float
    rate: float
    filtered: bool
    impacts: list[metrics.Impact]
    recorded_impacts: list[metrics.Impact]


def _segment(t: np.ndarray, force: np.ndarray, noise: float,
             settings: AnalysisSettings) -> list[metrics.Impact]:
    """The impacts of ``force`` [N] on the device's clock ``t`` [s] (the settings' threshold,
    merge gap and minimum duration; ``noise`` [N] the device's)."""
    return metrics.segment_impacts(
        t, force, noise_std=noise,
        threshold_fraction=settings.force_threshold_fraction, noise_factor=settings.noise_multiple,
        merge_gap=settings.merge_gap, min_duration=settings.min_impact_duration,
    )


def judged_force(trial: Trial, settings: AnalysisSettings) -> tuple[Trial, JudgedForce]:
    """``trial`` with the force the verdict is judged on, and that force's record.

    The chosen low-pass replaces the measured force for everything after (segmentation, peaks,
    quasi-static force, fit, observers' reference); zero phase keeps every time. The contacts
    in the device's own samples stay beside it: what the device resolved (its rate against the
    rise, the cut-off against each contact's half-width) is judged on these, because a
    low-pass widens and merges contacts.
    """
    raw_force = trial.force
    noise = metrics.device_noise_std(raw_force)  # the device's noise, whatever the filter
    device_rate = median_rate(trial.force_t)
    filtered = settings.force_filter != force_filter.NONE
    if filtered:
        assert (settings.force_filter_order is not None
                and settings.force_filter_cutoff_hz is not None)
        force_filter.check_cutoff(settings.force_filter_cutoff_hz, device_rate,
                                  trial.meta.source_file)
        trial = dataclasses.replace(trial, force=force_filter.lowpass(
            raw_force, device_rate, settings.force_filter_order, settings.force_filter_cutoff_hz))
    impacts = _segment(trial.force_t, trial.force, noise, settings)
    recorded = _segment(trial.force_t, raw_force, noise, settings) if filtered else impacts
    return trial, JudgedForce(raw=raw_force, noise=noise, rate=device_rate, filtered=filtered,
                              impacts=impacts, recorded_impacts=recorded)


def filter_findings(force: JudgedForce, impacts: list[ImpactResult],
                    settings: AnalysisSettings, limit: float) -> list[FilterFinding]:
    """What the chosen low-pass did to the impacts (peaks lowered against the transient limit
    ``limit`` [N], contacts narrower than the cut-off resolves); none without a filter."""
    if not (force.filtered and impacts):
        return []
    return list(force_filter.trial_findings(
        [(i.raw_peak_force or 0.0, i.peak_force) for i in impacts],
        [force_filter.recorded_half_width(force.raw, force.rate, d.onset, d.end,
                                          [(r.onset, r.end) for r in force.recorded_impacts])
         for d in force.impacts],
        [(i.index, float(d.onset_time)) for i, d in zip(impacts, force.impacts)],
        float(settings.force_filter_cutoff_hz or 0.0), force.rate, limit))


def no_impact_reason(trial: Trial, noise: float, settings: AnalysisSettings) -> CheckReason:
    """Why no impact was found (``"no_impact_detected"``): the force never stays above the
    threshold [N] for the shortest impact duration [s]."""
    threshold = metrics.impact_threshold(trial.force, noise=noise,
                                         threshold_fraction=settings.force_threshold_fraction,
                                         noise_factor=settings.noise_multiple)
    return CheckReason("no_impact_detected", threshold=float(threshold),
                       min_duration=float(settings.min_impact_duration))
