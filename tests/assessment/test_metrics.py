"""Impact metrics against hand computations and the paper's figures (Section 5.3, Eq. 25-26)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from iso15066_report.assessment.impacts import metrics
from iso15066_report.assessment.observer_scores import observer_metrics
from iso15066_report.assessment.record import ObserverImpactMetrics

DT = 0.001  # [s] 1 kHz control clock


def _pulse(t: np.ndarray, start: float, width: float, amplitude: float) -> np.ndarray:
    """Half-sine contact pulse: the shape of a soft impact (hand-checkable peaks and widths)."""
    inside = (t > start) & (t < start + width)
    return np.where(inside, amplitude * np.sin(np.pi * (t - start) / width), 0.0)


def test_gamma_is_plus_0350_from_the_papers_four_figures() -> None:
    # Section 5.3: nu_HOSM = 8.5 %, nu_simple = 21.8 %, t_peak 0.26 s and 0.30 s, "35 %".
    # (1 - 0.085) * 0.30 / ((1 - 0.218) * 0.26) - 1 = 0.2745 / 0.20332 - 1 = 0.35009
    value = metrics.gamma_from_errors(0.085, 0.26, 0.218, 0.30)
    assert value == pytest.approx(0.2745 / 0.20332 - 1.0, rel=1e-12)
    assert round(value, 3) == 0.350
    # Eq. 26 as printed gives the opposite sign (DESIGN.md erratum 7).
    assert metrics.eq26_as_printed(0.085, 0.26, 0.218, 0.30) == pytest.approx(-value, rel=1e-15)
    # The amplitude form with A_hat = (1 - nu) A is the same number whatever A is.
    assert metrics.gamma(0.915 * 12.0, 0.26, 0.782 * 12.0, 0.30) == pytest.approx(value, 1e-12)


def test_gamma_is_zero_for_identical_observers_and_negative_when_hosm_is_worse() -> None:
    assert metrics.gamma(10.0, 0.3, 10.0, 0.3) == 0.0
    # Half the amplitude at the same width: HOSM delivers 50 % less amplitude per width.
    assert metrics.gamma(5.0, 0.3, 10.0, 0.3) == pytest.approx(-0.5, abs=1e-15)


def test_segmentation_finds_three_separate_impacts_with_hand_computed_onsets() -> None:
    t = np.arange(0.0, 6.0, DT)
    force = sum(_pulse(t, s, 0.3, a) for s, a in ((1.0, 200.0), (2.5, 150.0), (4.0, 100.0)))
    impacts = metrics.segment_impacts(t, force, noise_std=0.2)
    assert len(impacts) == 3
    # Threshold = 5 % of 200 N = 10 N (3 sigma = 0.6 N is lower).
    assert impacts[0].threshold == pytest.approx(10.0)
    # Onset of pulse k: first sample where A sin(pi (t - s)/w) > 10 N, i.e.
    # t > s + w asin(10/A)/pi, rounded up to the 1 ms grid.
    for impact, (s, a) in zip(impacts, ((1.0, 200.0), (2.5, 150.0), (4.0, 100.0))):
        expected_onset = s + 0.3 * math.asin(10.0 / a) / math.pi
        assert impact.onset_time == pytest.approx(math.ceil(expected_onset / DT) * DT, abs=1.1e-3)
        assert impact.peak_time == pytest.approx(s + 0.15, abs=DT)  # sine peak at mid-width
        assert impact.peak_force == pytest.approx(a, rel=1e-4)  # grid hits the peak within 1e-4


def test_bounce_that_recrosses_the_threshold_is_one_impact() -> None:
    # A 200 N impact, contact lost for 30 ms, then a 60 N re-contact: one impact (gap < 0.1 s).
    t = np.arange(0.0, 3.0, DT)
    force = _pulse(t, 1.0, 0.25, 200.0) + _pulse(t, 1.28, 0.1, 60.0)
    impacts = metrics.segment_impacts(t, force, noise_std=0.2)
    assert len(impacts) == 1
    assert impacts[0].peak_force == pytest.approx(200.0, rel=1e-4)
    # It ends where the bounce falls below 10 N: 1.28 + 0.1 (1 - asin(10/60)/pi) = 1.37464 s.
    bounce_end = 1.28 + 0.1 * (1 - math.asin(10.0 / 60.0) / math.pi)
    assert impacts[0].end_time == pytest.approx(bounce_end, abs=DT)
    # With a 20 ms merge gap the bounce is its own impact.
    assert len(metrics.segment_impacts(t, force, noise_std=0.2, merge_gap=0.02)) == 2


def test_noise_only_trial_has_no_impact() -> None:
    # 20 s of 0.5 N white noise: single samples exceed 3 sigma (~27 of 20 000 by the Gaussian
    # tail), but no span lasts 10 ms (10 consecutive > 3 sigma: p ~ 1e-29), so nothing is
    # reported, and spikes are dropped before merging so they never chain into an "impact".
    rng = np.random.default_rng(1)
    t = np.arange(0.0, 20.0, DT)
    force = rng.normal(0.0, 0.5, t.size)
    assert metrics.segment_impacts(t, force) == ()
    assert metrics.segment_impacts(t, np.zeros_like(t)) == ()


def test_threshold_is_at_least_three_noise_sigmas_for_a_weak_impact() -> None:
    rng = np.random.default_rng(2)
    t = np.arange(0.0, 3.0, DT)
    force = _pulse(t, 1.0, 0.3, 40.0) + rng.normal(0.0, 2.0, t.size)
    impacts = metrics.segment_impacts(t, force)
    # 5 % of ~40 N = 2 N < 3 x 2 N noise: the noise floor sets the threshold.
    assert len(impacts) == 1
    assert impacts[0].threshold == pytest.approx(6.0, rel=0.05)  # sigma estimate within 5 %


def test_noise_estimate_ignores_the_impact_itself() -> None:
    # MAD of differences: the impact's flanks are a few samples among 10 000; sigma within 3 %
    # (sampling error of a MAD over 10 000 samples is ~1 %).
    rng = np.random.default_rng(3)
    t = np.arange(0.0, 10.0, DT)
    force = _pulse(t, 4.0, 0.3, 300.0) + rng.normal(0.0, 0.8, t.size)
    assert metrics.device_noise_std(force) == pytest.approx(0.8, rel=0.03)


def test_quasi_static_force_is_the_force_after_half_a_second() -> None:
    # A clamping contact: 250 N transient peak, then held at 90 N until 2.0 s.
    t = np.arange(0.0, 3.0, DT)
    force = np.where((t >= 1.0) & (t < 2.0), 90.0, 0.0) + _pulse(t, 1.0, 0.2, 160.0)
    impact = metrics.segment_impacts(t, force, noise_std=0.1)[0]
    assert impact.peak_force == pytest.approx(250.0, rel=1e-4)
    assert metrics.quasi_static_force(t, force, impact) == pytest.approx(90.0)
    # A short transient impact has no quasi-static phase.
    short = _pulse(t, 1.0, 0.3, 200.0)
    assert metrics.quasi_static_force(t, short, metrics.segment_impacts(t, short)[0]) is None


def test_half_width_of_a_gaussian_is_its_fwhm() -> None:
    # FWHM = 2 sqrt(2 ln 2) sigma; linear interpolation on a 1 ms grid errs < 1e-5 s here.
    sigma = 0.05
    t = np.arange(0.0, 1.0, DT)
    y = 3.0 * np.exp(-0.5 * ((t - 0.5) / sigma) ** 2)
    assert metrics.half_width(t, y, 500) == pytest.approx(2 * math.sqrt(2 * math.log(2)) * sigma,
                                                          abs=1e-5)
    # A signal that never falls to half on the right has no half-width.
    assert metrics.half_width(t, np.minimum(y, 3.0) + (t > 0.5) * 3.0, 500) is None


def test_estimate_metrics_of_a_scaled_shifted_offset_estimate() -> None:
    # The estimate: 1.3 N m offset + 0.782 x measured, 25 ms late (the simple DOB's -21.8 %).
    t = np.arange(0.0, 3.0, DT)
    tau = _pulse(t, 1.0, 0.3, 30.0)
    lag = 0.025
    est = 1.3 + 0.782 * _pulse(t, 1.0 + lag, 0.3, 30.0)
    impact = metrics.segment_impacts(t, tau, noise_std=0.01)[0]
    m = observer_metrics.estimate_metrics(t, tau, est, impact, observer="simple")
    assert m.baseline == pytest.approx(1.3, abs=1e-12)  # flat before onset
    assert m.nu == pytest.approx(-0.218, abs=1e-4)  # peaks sampled within 1e-4 relative
    assert m.abs_nu == pytest.approx(0.218, abs=1e-4)
    assert m.peak_lag == pytest.approx(lag, abs=DT)
    # Half-sine of width w: half height at w/6 and 5w/6, so the half-width is 2w/3 = 0.2 s.
    assert m.half_width == pytest.approx(0.2, abs=2e-5)
    # Eq. 25 by hand with a fine quadrature of the same functions over the same window.
    start, stop = observer_metrics.scoring_window(t, impact)
    tf = np.linspace(t[start], t[stop - 1], 400_001)
    meas_f = _pulse(tf, 1.0, 0.3, 30.0)
    est_f = 0.782 * _pulse(tf, 1.0 + lag, 0.3, 30.0)
    expected = np.trapezoid(np.abs(meas_f - est_f), tf) / np.trapezoid(meas_f, tf)
    assert m.integral_error == pytest.approx(expected, rel=2e-3)  # 1 ms grid vs fine grid


def test_integral_error_is_the_papers_eq25_on_a_sinusoid() -> None:
    # Eq. 25 for tau = 100 sin(2 pi t) and tau_hat = 0.95 tau over 10 s: exactly 0.05.
    t = np.arange(0.0, 10.0 + DT / 2, DT)
    tau = 100.0 * np.sin(2 * np.pi * t)
    assert metrics.integral_error(t, tau, 0.95 * tau) == pytest.approx(0.05, rel=1e-12)
    assert metrics.integral_error(t, np.zeros_like(t), tau) is None


def test_aggregate_and_paired_gamma_reproduce_the_papers_figures() -> None:
    # Three impacts per observer whose mean |nu| and half-width are the paper's figures.
    def make(nu: float, hw: float) -> ObserverImpactMetrics:
        return ObserverImpactMetrics("hosm", 0.0, 10.0, 10.0 * (1 + nu), nu, abs(nu), 0.0, hw, 0.1)

    hosm = [make(-0.085 + d, 0.26 + d / 10) for d in (-0.02, 0.0, 0.02)]
    simple = [make(-0.218 + d, 0.30 + d / 10) for d in (-0.03, 0.0, 0.03)]
    a = observer_metrics.aggregate("hosm", hosm)
    assert a.n_impacts == 3 and a.n_half_width == 3
    assert a.mean_abs_nu == pytest.approx(0.085, abs=1e-15)
    assert a.std_abs_nu == pytest.approx(0.02, rel=1e-12)  # ddof 1 of (-0.02, 0, 0.02)
    assert a.mean_half_width == pytest.approx(0.26, abs=1e-15)
    value, n = observer_metrics.paired_gamma(hosm, simple)
    assert n == 3
    assert value == pytest.approx(metrics.gamma_from_errors(0.085, 0.26, 0.218, 0.30), rel=1e-12)
    # An impact without a half-width drops out of gamma but not out of the nu mean.
    hosm[0] = make(-0.105, None)  # type: ignore[arg-type]
    assert observer_metrics.aggregate("hosm", hosm).n_half_width == 2
    assert observer_metrics.paired_gamma(hosm, simple)[1] == 2
    with pytest.raises(ValueError, match="unpaired"):
        observer_metrics.paired_gamma(hosm[:2], simple)


def test_gamma_on_one_minus_abs_nu_does_not_reward_an_overestimate() -> None:
    def make(nu: float, hw: float) -> ObserverImpactMetrics:
        return ObserverImpactMetrics("hosm", 0.0, 10.0, 10.0 * (1 + nu), nu, abs(nu), 0.0, hw, 0.1)

    # The paper's impacts are underestimates (nu 8.5 % and 21.8 % low): both forms agree, 0.350.
    hosm, simple = [make(-0.085, 0.26)], [make(-0.218, 0.30)]
    signed = observer_metrics.paired_gamma(hosm, simple)[0]
    absolute = observer_metrics.paired_gamma(hosm, simple, absolute=True)[0]
    assert absolute == pytest.approx(signed, rel=1e-12)
    assert absolute == pytest.approx(0.3501, abs=1e-4)
    # A HOSM 25 % high against a simple DOB 20 % low, equal widths: the signed form reads
    # 1.25 / 0.80 - 1 = +56.25 % "better", the accuracy form 0.75 / 0.80 - 1 = -6.25 %.
    hosm, simple = [make(0.25, 0.2)], [make(-0.20, 0.2)]
    assert observer_metrics.paired_gamma(hosm, simple)[0] == pytest.approx(0.5625, rel=1e-12)
    assert observer_metrics.paired_gamma(hosm, simple, absolute=True)[0] == pytest.approx(
        -0.0625, rel=1e-12)


def test_relative_peak_error_of_zero_measured_peak_is_an_error() -> None:
    with pytest.raises(ValueError, match="undefined"):
        metrics.relative_peak_error(1.0, 0.0)


def test_baseline_override_replaces_the_pre_onset_median() -> None:
    t = np.arange(0.0, 3.0, DT)
    tau = _pulse(t, 1.0, 0.3, 30.0)
    est = 2.0 + tau  # perfect estimate on a 2 N m offset
    impact = metrics.segment_impacts(t, tau, noise_std=0.01)[0]
    assert observer_metrics.estimate_metrics(t, tau, est, impact, observer="hosm").nu == pytest.approx(
        0.0, abs=1e-12)
    # A 1 N m baseline given from outside leaves 1 N m of the offset in the peak: nu = 1/30.
    m = observer_metrics.estimate_metrics(t, tau, est, impact, observer="hosm", baseline_value=1.0)
    assert m.baseline == 1.0 and m.nu == pytest.approx(1.0 / 30.0, rel=1e-4)
