"""How the two observers did, per region and over the campaign: aggregates of the metrics,
gamma (Eq. 26), a representative trace, the rest segments, Levant and free-motion summaries.

The method of a comparison is codes and numbers (:class:`ObserverFiltering`,
:class:`PeakSmoothing`, :data:`GammaConvention`, :class:`LevantViolation`); the report puts
them in words (:mod:`iso15066_report.report.observer_words`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from .serialisation import Serialisable

#: Which signals each observer of a comparison takes (:class:`ObserverFiltering`).
FilteringCode = Literal["as_configured", "identical_filtering"]
#: What each :data:`FilteringCode` means (published in metrics.schema.json and
#: docs/metrics-json.md).
FILTERING_CODES: dict[str, str] = {
    "as_configured": "each observer on its own inputs: the simple DOB (Eq. 18) on the current "
                     "and the encoder speed, both low-passed at `lowpass_cutoff_hz`; the HOSM on "
                     "the unfiltered current and encoder angle",
    "identical_filtering": "the paper's condition (Sections 5.3 and 5.4): both observers fed the "
                           "same first-order low-pass at `lowpass_cutoff_hz` of the current and "
                           "the speed measurement (the HOSM re-run on the low-passed encoder "
                           "angle and current, Eq. 16, 19, 20); no estimate is filtered",
}

#: How the peaks of a comparison were taken (:class:`PeakSmoothing`).
SmoothingCode = Literal["zero_phase_moving_average"]
#: What each :data:`SmoothingCode` means (published in metrics.schema.json).
SMOOTHING_CODES: dict[str, str] = {
    "zero_phase_moving_average": "peaks, peak times, half-widths and Eq. 25 taken after a "
                                 "centred moving average over `half_width_fraction` of each "
                                 "impact's measured half-width (at least `min_samples` "
                                 "samples), the same on the measured torque and the estimates; "
                                 "the raw peaks are kept in the impacts' metrics",
}

#: The sign convention of gamma (:attr:`Gamma.convention`).
GammaConvention = Literal["ratio_minus_one"]
#: What each :data:`GammaConvention` means (published in metrics.schema.json).
GAMMA_CONVENTIONS: dict[str, str] = {
    "ratio_minus_one": "(A_hat_HOSM / t_peak_HOSM) / (A_hat_simple / t_peak_simple) - 1: above "
                       "0 when the HOSM does better than the simple DOB; Eq. 26 as printed "
                       "in the paper (1 - that ratio) is its negative",
}


@dataclass(frozen=True)
class ObserverFiltering(Serialisable):
    """Which signals each observer of a comparison takes: a code and its cut-off.

    Attributes
    ----------
    code : str
        :data:`FilteringCode` (:data:`FILTERING_CODES` gives each code's meaning).
    lowpass_cutoff_hz : float
        [Hz] cut-off of the first-order low-pass on the current and the speed measurement
        (``ObserverParams.lowpass_cutoff``).
    """

    code: FilteringCode
    lowpass_cutoff_hz: float


@dataclass(frozen=True)
class PeakSmoothing(Serialisable):
    """How the peaks of a comparison were taken: a code and its numbers.

    Attributes
    ----------
    code : str
        :data:`SmoothingCode` (:data:`SMOOTHING_CODES` gives its meaning).
    half_width_fraction : float
        [-] the moving average's window over the impact's measured half-width (0.1).
    min_samples : int
        The shortest window, in samples.
    """

    code: SmoothingCode
    half_width_fraction: float
    min_samples: int


@dataclass(frozen=True)
class ObserverAggregate(Serialisable):
    """Accuracy of one observer over a set of impacts (a region or the whole campaign).

    Attributes
    ----------
    observer : str
    n_impacts : int
        Impacts the nu numbers stand on.
    mean_abs_nu, std_abs_nu : float or None
        [-] mean and sample standard deviation (ddof 1; None for n < 2) of |nu|.
    mean_nu : float or None
        [-] mean signed nu.
    n_half_width : int
        Impacts with a measurable half-width.
    mean_half_width : float or None
        [s] mean t_peak.
    mean_peak_lag : float or None
        [s]
    mean_integral_error : float or None
        [-] mean Eq. 25 error.
    """

    observer: str
    n_impacts: int
    mean_abs_nu: float | None
    std_abs_nu: float | None
    mean_nu: float | None
    n_half_width: int
    mean_half_width: float | None
    mean_peak_lag: float | None
    mean_integral_error: float | None


@dataclass(frozen=True)
class Gamma(Serialisable):
    """gamma of Eq. 26 in the positive convention: HOSM's amplitude-per-width over simple's, - 1.

    Attributes
    ----------
    value : float or None
        [-] positive when HOSM outperforms simple (the paper's "+35 %"); None when either
        observer lacks a half-width.
    n_impacts : int
        Paired impacts it stands on.
    convention : str
        :data:`GammaConvention`, the sign convention (:data:`GAMMA_CONVENTIONS` gives its
        meaning; Eq. 26 as printed is the negative of ``value``).
    absolute_value : float or None
        [-] the same ratio with the amplitude ``1 - |nu|`` instead of ``1 + nu``: an
        overestimated peak costs as much as an underestimated one (the signed ``value``
        rewards overestimation). The report's headline; equal to ``value`` when every peak
        is underestimated.
    """

    value: float | None
    n_impacts: int
    convention: GammaConvention = "ratio_minus_one"
    absolute_value: float | None = None


@dataclass(frozen=True)
class Trace(Serialisable):
    """Signals of one representative impact, downsampled for the observer-comparison plot.

    Attributes
    ----------
    trial_id, source_file : str
    impact_index : int
    time : tuple of float
        [s] control-clock times.
    measured_torque : tuple of float
        [N m] force x lever arm.
    simple_estimate, hosm_estimate : tuple of float
        [N m] baseline-corrected observer estimates.
    decimation : int
        Keep-every-n factor applied to the 1 kHz signals.
    """

    trial_id: str
    source_file: str
    impact_index: int
    time: tuple[float, ...]
    measured_torque: tuple[float, ...]
    simple_estimate: tuple[float, ...]
    hosm_estimate: tuple[float, ...]
    decimation: int


@dataclass(frozen=True)
class ObserverMode(Serialisable):
    """Aggregates and gamma of both observers under one filtering of their estimates.

    Attributes
    ----------
    filtering : ObserverFiltering
        Which signals each observer takes.
    aggregates : tuple of ObserverAggregate
    gamma : Gamma
    """

    filtering: ObserverFiltering
    aggregates: tuple[ObserverAggregate, ...]
    gamma: Gamma


@dataclass(frozen=True)
class RestSegment(Serialisable):
    """An impact kept out of the observer averages: a quasi-static rest on the pad.

    Attributes
    ----------
    trial_id : str
    impact_index : int
        0-based, as in the trial's impacts.
    onset_time, duration : float
        [s] control clock.
    peak_force : float
        [N]
    window : float or None
        [s] why it is a rest: the measured torque does not fall below half its peak within
        this long after onset (the impact's ``rest_window``; the report words it).
    """

    trial_id: str
    impact_index: int
    onset_time: float
    duration: float
    peak_force: float
    window: float | None


@dataclass(frozen=True)
class LevantViolation(Serialisable):
    """A transient impact on which Levant's condition fails (``required_gain > hosm_gain``).

    Attributes
    ----------
    trial_id : str
        The trial (its ``TrialResult.trial_id``).
    impact_index : int
        0-based, as in the trial's impacts.
    required_gain : float
        [rad/s^3] the ``max |d tau_d/dt| / J_hat`` of the impact (its ``LevantCheck``).
    """

    trial_id: str
    impact_index: int
    required_gain: float


@dataclass(frozen=True)
class LevantSummary(Serialisable):
    """Levant's condition over the transient impacts of a comparison.

    Attributes
    ----------
    hosm_gain : float
        [rad/s^3] N used.
    n_impacts, n_violated : int
        Transient impacts checked, and those with ``required_gain > hosm_gain``.
    max_required_gain : float or None
        [rad/s^3] the largest ``max |d tau_d/dt| / J_hat`` of them.
    violated : tuple of LevantViolation
        Each violation, in table order.
    """

    hosm_gain: float
    n_impacts: int
    n_violated: int
    max_required_gain: float | None
    violated: tuple[LevantViolation, ...] = ()


@dataclass(frozen=True)
class FreeMotionSummary(Serialisable):
    """The free-motion model-fit diagnostic over the trials of a comparison.

    Attributes
    ----------
    n_trials : int
        Trials with a free-motion residual.
    threshold : float
        [-] HOSM residual over the mean transient peak flagged above this.
    min_relative, max_relative : float or None
        [-] range of the HOSM relative residual over those trials.
    flagged : tuple of str
        Trial ids flagged (the report names the probable cause when any is).
    """

    n_trials: int
    threshold: float
    min_relative: float | None
    max_relative: float | None
    flagged: tuple[str, ...] = ()


@dataclass(frozen=True)
class ObserverComparison(Serialisable):
    """Both observers on the same transient impacts (paired): aggregates, gamma and a trace.

    Attributes
    ----------
    aggregates : tuple of ObserverAggregate
        As configured (``filtering``, ``"as_configured"``): the simple DOB on low-passed
        inputs, the HOSM on unfiltered ones.
    gamma : Gamma
        Eq. 26 on the same basis as ``aggregates``.
    trace : Trace or None
        A representative impact (None for the campaign-wide comparison).
    filtering : ObserverFiltering or None
        Which signals each observer of ``aggregates`` takes.
    identical_filtering : ObserverMode or None
        The same impacts with both observers fed the same low-passed current and speed
        (the paper's condition; the HOSM re-run on the low-passed inputs).
    smoothing : PeakSmoothing or None
        How the peaks were taken (the moving average).
    rest_segments : tuple of RestSegment
        Impacts kept out of the averages (quasi-static rests), reported here.
    levant : LevantSummary or None
    free_motion : FreeMotionSummary or None
    """

    aggregates: tuple[ObserverAggregate, ...]
    gamma: Gamma
    trace: Trace | None
    filtering: ObserverFiltering | None = None
    identical_filtering: ObserverMode | None = None
    smoothing: PeakSmoothing | None = None
    rest_segments: tuple[RestSegment, ...] = ()
    levant: LevantSummary | None = None
    free_motion: FreeMotionSummary | None = None
