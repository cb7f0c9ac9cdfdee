"""How the two observers did, per region and over the campaign: aggregates of the metrics,
gamma (Eq. 26), a representative trace, the rest segments, Levant and free-motion summaries.
"""

from __future__ import annotations

from dataclasses import dataclass

from .serialisation import Serialisable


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
        The sign convention in words (Eq. 26 as printed is the negative of ``value``).
    absolute_value : float or None
        [-] the same ratio with the amplitude ``1 - |nu|`` instead of ``1 + nu``: an
        overestimated peak costs as much as an underestimated one (the signed ``value``
        rewards overestimation). The report's headline; equal to ``value`` when every peak
        is underestimated.
    """

    value: float | None
    n_impacts: int
    convention: str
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
    filtering : str
        How the estimates were filtered, in words.
    aggregates : tuple of ObserverAggregate
    gamma : Gamma
    """

    filtering: str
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
    note : str
        Why it is a rest segment.
    """

    trial_id: str
    impact_index: int
    onset_time: float
    duration: float
    peak_force: float
    note: str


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
    violated : tuple of str
        ``"<trial> impact <k>"`` for each violation, in table order.
    """

    hosm_gain: float
    n_impacts: int
    n_violated: int
    max_required_gain: float | None
    violated: tuple[str, ...] = ()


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
        As configured (``filtering``): the simple DOB on low-passed inputs, the HOSM on
        unfiltered ones.
    gamma : Gamma
        Eq. 26 on the same basis as ``aggregates``.
    trace : Trace or None
        A representative impact (None for the campaign-wide comparison).
    filtering : str
        How the estimates of ``aggregates`` were filtered, in words.
    identical_filtering : ObserverMode or None
        The same impacts with both observers fed the same low-passed current and speed
        (the paper's condition; the HOSM re-run on the low-passed inputs).
    smoothing : str
        How the peaks were taken (the moving average), in words.
    rest_segments : tuple of RestSegment
        Impacts kept out of the averages (quasi-static rests), reported here.
    levant : LevantSummary or None
    free_motion : FreeMotionSummary or None
    """

    aggregates: tuple[ObserverAggregate, ...]
    gamma: Gamma
    trace: Trace | None
    filtering: str = ""
    identical_filtering: ObserverMode | None = None
    smoothing: str = ""
    rest_segments: tuple[RestSegment, ...] = ()
    levant: LevantSummary | None = None
    free_motion: FreeMotionSummary | None = None
