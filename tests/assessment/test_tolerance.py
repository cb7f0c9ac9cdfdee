"""One-sided regression tolerance bound: factor tables, coverage by simulation, the speed root."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from iso15066_report.assessment.bounds import regression
from iso15066_report.assessment.bounds.tolerance import (design_inverse, leverage, tolerance_bound,
                                                         tolerance_bound_speed, tolerance_factor)

SPEEDS = np.repeat([1000.0, 2000.0, 3000.0, 4000.0, 5000.0], 3)
LIMIT = 220.0


def test_factor_at_leverage_one_over_n_is_the_tabulated_normal_tolerance_factor() -> None:
    # A regression on a constant alone has h0 = 1/n and df = n - 1: the one-sided normal
    # tolerance factor (NIST/SEMATECH e-Handbook 7.2.6.3; Natrella 1963, Table A-7):
    # n = 10, 90 % confidence, 95 % coverage: 2.568; n = 20, 95 %, 95 %: 2.396.
    assert tolerance_factor(1 / 10, 9, coverage=0.95, confidence=0.90) == pytest.approx(
        2.568, abs=5e-4)
    assert tolerance_factor(1 / 20, 19, coverage=0.95, confidence=0.95) == pytest.approx(
        2.396, abs=5e-4)
    # Vectorised over h0, and h0 -> 0 joins its limit z_p sqrt(df / chi2(alpha; df)).
    k = tolerance_factor(np.array([1e-12, 1 / 10]), 9)
    assert k[1] == pytest.approx(2.568, abs=5e-4)
    assert k[0] == pytest.approx(stats.norm.ppf(0.95) * math.sqrt(9 / stats.chi2.ppf(0.1, 9)),
                                 rel=1e-9)
    # Wider coverage or more confidence: a larger factor.
    assert tolerance_factor(0.2, 8, 0.99, 0.90) > tolerance_factor(0.2, 8, 0.95, 0.90)
    assert tolerance_factor(0.2, 8, 0.95, 0.95) > tolerance_factor(0.2, 8, 0.95, 0.90)
    with pytest.raises(ValueError, match="coverage"):
        tolerance_factor(0.2, 8, coverage=1.0)


def test_leverage_is_the_statsmodels_variance_of_the_mean_over_s2() -> None:
    # h0 = x0' (X'X)^-1 x0 = var(mean at x0) / s^2 (statsmodels' cov_params = s^2 (X'X)^-1).
    rng = np.random.default_rng(3)
    y = 0.03 * SPEEDS + rng.normal(0.0, 5.0, SPEEDS.size)
    for model in ("intercept", "origin"):
        fit = regression.fit_force_speed(SPEEDS, y, model=model, limit=LIMIT)
        inverse = design_inverse(SPEEDS, model)
        assert np.allclose(np.array(fit.covariance) / fit.residual_variance, inverse,
                           rtol=1e-9)
        x0 = 3500.0
        v = np.array([1.0, x0]) if model == "intercept" else np.array([x0])
        assert leverage(x0, inverse) == pytest.approx(
            v @ np.array(fit.covariance) @ v / fit.residual_variance, rel=1e-9)


def test_tolerance_bound_covers_p_of_new_contacts_at_the_nominal_confidence() -> None:
    # Known truth F = 20 N + 0.028 N/rpm x + N(0, 6^2). At x0 the true 95 % quantile of force is
    # 20 + 0.028 x0 + 1.645 * 6; the (0.95, 0.90) bound lies above it in 90 % of campaigns
    # (exact under normality). 400 seeds: binomial s.e. sqrt(0.9 * 0.1 / 400) = 0.015; stated
    # Monte Carlo margin 0.045 (3 s.e.). The same campaigns: the fraction p of new contacts
    # below the bound is >= 0.95 in 90 % of them.
    seeds, sigma, b0, b1 = 400, 6.0, 20.0, 0.028
    x0 = np.array([0.0, 3000.0, 6500.0])
    quantile = b0 + b1 * x0 + stats.norm.ppf(0.95) * sigma
    covered = np.zeros(x0.size)
    for seed in range(seeds):
        rng = np.random.default_rng(7000 + seed)
        y = b0 + b1 * SPEEDS + rng.normal(0.0, sigma, SPEEDS.size)
        fit = regression.fit_force_speed(SPEEDS, y, model="intercept", limit=LIMIT,
                                         grid_rpm=np.array([0.0]))
        bound = tolerance_bound(x0, fit.intercept, fit.slope, design_inverse(SPEEDS,
                                                                             "intercept"),
                                fit.residual_std_error, fit.df_resid)
        content = stats.norm.cdf((bound - (b0 + b1 * x0)) / sigma)  # share of contacts below
        assert np.array_equal(content >= 0.95, bound >= quantile)
        covered += bound >= quantile
    assert covered / seeds == pytest.approx([0.90, 0.90, 0.90], abs=0.045)


def test_tolerance_speed_is_below_the_true_quantile_speed_at_the_nominal_rate() -> None:
    # Truth through the origin F = 0.03 x + N(0, 6^2): the true 95 % quantile reaches 220 N at
    # x* = (220 - 1.645 * 6) / 0.03 = 7004 rpm. The tolerance speed is at or below x* with
    # confidence >= 90 % (T(x*) >= L with probability 0.90 and T rises); 400 seeds, margin 0.045.
    seeds, sigma = 400, 6.0
    x_star = (LIMIT - stats.norm.ppf(0.95) * sigma) / 0.03
    below = 0
    for seed in range(seeds):
        rng = np.random.default_rng(9000 + seed)
        y = 0.03 * SPEEDS + rng.normal(0.0, sigma, SPEEDS.size)
        fit = regression.fit_force_speed(SPEEDS, y, model="origin", limit=LIMIT,
                                         grid_rpm=np.array([0.0]))
        bound = tolerance_bound_speed(0.0, fit.slope, design_inverse(SPEEDS, "origin"),
                                      fit.residual_std_error, fit.df_resid, LIMIT)
        below += bound.speed_rpm <= x_star
    assert below / seeds >= 0.90 - 0.045
    assert below / seeds == pytest.approx(0.90, abs=0.045)  # and not needlessly low


def test_tolerance_speed_is_the_root_and_below_the_prediction_bound() -> None:
    # The speed solves T(x) = L; covering 95 % of contacts with 90 % confidence is stricter than
    # one new test with a one-sided 95 % prediction bound, so it is lower.
    rng = np.random.default_rng(21)
    y = 10.0 + 0.03 * SPEEDS + rng.normal(0.0, 6.0, SPEEDS.size)
    fit = regression.fit_force_speed(SPEEDS, y, model="intercept", limit=LIMIT)
    inverse = design_inverse(SPEEDS, "intercept")
    bound = tolerance_bound_speed(fit.intercept, fit.slope, inverse, fit.residual_std_error,
                                  fit.df_resid, LIMIT)
    assert tolerance_bound(bound.speed_rpm, fit.intercept, fit.slope, inverse,
                           fit.residual_std_error, fit.df_resid) == pytest.approx(LIMIT,
                                                                                  rel=1e-10)
    assert bound.speed_rpm < fit.conservative_speed.speed_rpm < fit.allowed_speed.speed_rpm


def test_tolerance_speed_states_when_there_is_no_number() -> None:
    inverse = design_inverse(SPEEDS, "intercept")
    # Above the limit at 0 rpm already: 0 rpm, "exceeded at zero speed", never negative.
    high = tolerance_bound_speed(230.0, 0.01, inverse, 2.0, 13, LIMIT)
    assert (high.status, high.speed_rpm) == ("exceeded at zero speed", 0.0)
    # Falling steeply with little noise: the bound never rises to the limit.
    falling = tolerance_bound_speed(150.0, -0.01, inverse, 1.0, 13, LIMIT)
    assert (falling.status, falling.speed_rpm) == ("not bounded", None)


def test_one_sample_factor_is_the_noncentral_t_quantile_over_root_n() -> None:
    # k = t'(1 - alpha; n - 1, z_p sqrt(n)) / sqrt(n), computed here independently with
    # scipy.stats.nct; n = 3, 95 %/90 %: 5.311 (issue 22). NIST/SEMATECH 7.2.6.3 tabulates
    # n = 10, 95 %/90 %: 2.568.
    from iso15066_report.assessment.bounds.tolerance import (one_sample_tolerance_bound,
                                                             one_sample_tolerance_factor)
    z = stats.norm.ppf(0.95)
    for n in (2, 3, 5, 10, 45):
        expected = stats.nct.ppf(0.90, n - 1, z * math.sqrt(n)) / math.sqrt(n)
        assert one_sample_tolerance_factor(n) == pytest.approx(expected, rel=1e-12)
    assert one_sample_tolerance_factor(3) == pytest.approx(5.311, abs=5e-4)
    assert one_sample_tolerance_factor(10) == pytest.approx(2.568, abs=5e-4)
    # 119.5 / 121 / 118 N: mean 119.5, s = 1.5 (hand), bound 119.5 + 5.3115 * 1.5 = 127.47 N.
    assert one_sample_tolerance_bound([119.5, 121.0, 118.0]) == pytest.approx(
        119.5 + 1.5 * stats.nct.ppf(0.90, 2, z * math.sqrt(3)) / math.sqrt(3), rel=1e-12)
    assert one_sample_tolerance_bound([119.5, 121.0, 118.0]) == pytest.approx(127.47, abs=0.01)
    with pytest.raises(ValueError, match="at least 2"):
        one_sample_tolerance_factor(1)
