"""Force-against-speed regression: closed-form OLS, inverse prediction, explicit states, coverage."""

from __future__ import annotations

import math

import numpy as np
import pytest
import statsmodels.api as sm
from scipy import stats

from iso15066_report.report.speed_reasons import note_words, provisional_words, reasons_words
from iso15066_report.report.region_reasons import (diagnostic_words, lack_of_fit_words,
                                                  model_reason_words)
from iso15066_report.assessment.record import ModelReason
from iso15066_report.assessment.bounds import regression, speed_basis

# A small campaign like the paper's Figure 8: abdomen, 220 N limit, 5 speeds x 3 repetitions.
SPEEDS = np.repeat([1000.0, 2000.0, 3000.0, 4000.0, 5000.0], 3)
LIMIT = 220.0


def _hand_ols(x: np.ndarray, y: np.ndarray, with_intercept: bool) -> dict[str, object]:
    """Closed-form OLS: normal equations, s^2 = SSR / (n - p), V = s^2 (X'X)^-1."""
    X = np.column_stack([np.ones_like(x), x]) if with_intercept else x[:, None]
    xtx_inv = np.linalg.inv(X.T @ X)
    beta = xtx_inv @ X.T @ y
    resid = y - X @ beta
    df = x.size - X.shape[1]
    s2 = float(resid @ resid / df)
    return {"beta": beta, "V": s2 * xtx_inv, "s2": s2, "df": df}


def _data(seed: int, intercept: float = 0.0, slope: float = 0.03, sigma: float = 6.0):
    rng = np.random.default_rng(seed)
    return SPEEDS, intercept + slope * SPEEDS + rng.normal(0.0, sigma, SPEEDS.size)


def test_intercept_fit_matches_closed_form_ols_and_t_quantile() -> None:
    x, y = _data(10, intercept=15.0, slope=0.028)
    fit = regression.fit_force_speed(x, y, model="intercept", limit=LIMIT, alpha=0.1)
    hand = _hand_ols(x, y, with_intercept=True)
    b0, b1 = hand["beta"]  # type: ignore[misc]
    # Closed form: b1 = Sxy / Sxx, b0 = ybar - b1 xbar (same numbers, another route).
    sxy = np.sum((x - x.mean()) * (y - y.mean()))
    sxx = np.sum((x - x.mean()) ** 2)
    assert b1 == pytest.approx(sxy / sxx, rel=1e-12)
    assert fit.slope == pytest.approx(sxy / sxx, rel=1e-10)
    assert fit.intercept == pytest.approx(y.mean() - b1 * x.mean(), rel=1e-10)
    assert fit.residual_variance == pytest.approx(hand["s2"], rel=1e-10)
    assert fit.df_resid == 13
    t = stats.t.ppf(0.95, 13)  # two-sided 90 %: t(1 - 0.1/2, n - 2)
    assert fit.t_quantile == pytest.approx(t, rel=1e-12)
    V = hand["V"]
    assert np.allclose(fit.covariance, V, rtol=1e-9, atol=0)  # type: ignore[arg-type]
    # Bands at every grid speed: mean +- t sqrt(x0' V x0 [+ s^2]).
    grid = np.array(fit.band.speed_rpm)  # type: ignore[union-attr]
    x0 = np.column_stack([np.ones_like(grid), grid])
    var_mean = np.einsum("ij,jk,ik->i", x0, V, x0)  # type: ignore[arg-type]
    mean = b0 + b1 * grid
    assert np.allclose(fit.band.mean, mean, rtol=1e-10)  # type: ignore[union-attr]
    assert np.allclose(fit.band.confidence_upper, mean + t * np.sqrt(var_mean), rtol=1e-10)
    assert np.allclose(fit.band.prediction_lower,  # type: ignore[union-attr]
                       mean - t * np.sqrt(var_mean + hand["s2"]), rtol=1e-10)
    # The speeds: the line, the upper confidence band and the upper prediction band reach L.
    assert fit.allowed_speed.speed_rpm == pytest.approx((LIMIT - b0) / b1, rel=1e-10)

    def upper(xs: float, q: float) -> float:
        v = np.array([1.0, xs])
        return b0 + b1 * xs + t * math.sqrt(v @ V @ v + q * hand["s2"])  # type: ignore[operator]

    assert upper(fit.confidence_speed.speed_rpm, 0.0) == pytest.approx(LIMIT, rel=1e-10)
    assert upper(fit.conservative_speed.speed_rpm, 1.0) == pytest.approx(LIMIT, rel=1e-10)
    assert (fit.conservative_speed.speed_rpm < fit.confidence_speed.speed_rpm
            < fit.allowed_speed.speed_rpm)  # wider band, lower speed


def test_band_crossing_agrees_with_statsmodels_prediction_at_that_speed() -> None:
    # statsmodels' obs_ci_upper evaluated at the conservative speed is the limit (to 1e-9).
    x, y = _data(11)
    for model in ("intercept", "origin"):
        fit = regression.fit_force_speed(x, y, model=model, limit=LIMIT)
        exog = sm.add_constant(x) if model == "intercept" else x[:, None]
        result = sm.OLS(y, exog).fit()
        for bound, column in ((fit.conservative_speed, "obs_ci_upper"),
                              (fit.confidence_speed, "mean_ci_upper")):
            xs = np.array([bound.speed_rpm])
            row = np.column_stack([np.ones(1), xs]) if model == "intercept" else xs[:, None]
            frame = result.get_prediction(row).summary_frame(alpha=0.1)
            assert frame[column].iloc[0] == pytest.approx(LIMIT, rel=1e-9)


def test_origin_fit_matches_closed_form() -> None:
    x, y = _data(12)
    fit = regression.fit_force_speed(x, y, model="origin", limit=LIMIT)
    slope = float(x @ y / (x @ x))  # Eq. 27 proportional model: b1 = sum xy / sum x^2
    s2 = float(np.sum((y - slope * x) ** 2) / (x.size - 1))
    assert fit.slope == pytest.approx(slope, rel=1e-12)
    assert fit.intercept == 0.0 and fit.intercept_se is None
    assert fit.residual_variance == pytest.approx(s2, rel=1e-10)
    assert fit.covariance[0][0] == pytest.approx(s2 / (x @ x), rel=1e-10)
    assert fit.df_resid == 14
    assert fit.allowed_speed.speed_rpm == pytest.approx(LIMIT / slope, rel=1e-12)
    # The prediction band through the origin is t s wide at 0 rpm, not 0.
    t = stats.t.ppf(0.95, 14)
    assert fit.band.prediction_upper[0] == pytest.approx(t * math.sqrt(s2), rel=1e-10)
    assert fit.band.confidence_upper[0] == pytest.approx(0.0, abs=1e-12)


def test_fewer_than_three_distinct_speeds_is_insufficient_data_never_a_number() -> None:
    x = np.array([3000.0, 3000.0, 3000.0, 5000.0, 5000.0, 5000.0])
    y = 0.03 * x + np.array([1.0, -1.0, 0.5, 2.0, -2.0, 0.0])
    for model in ("intercept", "origin"):
        fit = regression.fit_force_speed(x, y, model=model, limit=LIMIT)
        assert fit.status == "insufficient data"
        assert (fit.n, fit.distinct_speeds) == (6, 2)
        for bound in (fit.allowed_speed, fit.confidence_speed, fit.conservative_speed):
            assert bound.status == "insufficient data" and bound.speed_rpm is None
        assert fit.slope is None and fit.band is None


def test_issue_9_example_reaches_the_limit_where_statsmodels_bands_do() -> None:
    # Issue 9 point 1: t^2 V11 / b1^2 = 3.9 >= 1, which the old rule called "not bounded"; the
    # convex upper band still reaches 220 N once. statsmodels' obs_ci_upper reaches it at
    # 4881.8 rpm and mean_ci_upper at 5293.6 rpm (root-found in the issue).
    x = np.array([1000.0, 1000.0, 2000.0, 2000.0, 3000.0, 3000.0])
    y = np.array([60.0, 20.0, 30.0, 90.0, 50.0, 95.0])
    fit = regression.fit_force_speed(x, y, model="intercept", limit=220.0, alpha=0.1)
    assert fit.t_quantile**2 * fit.covariance[1][1] / fit.slope**2 == pytest.approx(3.906,
                                                                                    abs=1e-3)
    assert fit.conservative_speed.status == "bounded"
    assert round(fit.conservative_speed.speed_rpm, 1) == 4881.8
    assert round(fit.confidence_speed.speed_rpm, 1) == 5293.6
    assert fit.allowed_speed.speed_rpm == pytest.approx(12000.0, rel=1e-12)  # (220-25)/0.01625


def _statsmodels_crossing(result, model: str, column: str, limit: float, alpha: float) -> float:
    """[rpm] where statsmodels' own band column reaches ``limit``: brentq on get_prediction."""
    from scipy import optimize

    def band(xs: float) -> float:
        row = np.array([[1.0, xs]]) if model == "intercept" else np.array([[xs]])
        return float(result.get_prediction(row).summary_frame(alpha=alpha)[column].iloc[0])

    high = 1000.0
    while band(high) < limit:
        high *= 2.0
    return optimize.brentq(lambda xs: band(xs) - limit, 0.0, high, xtol=1e-6)


def test_band_crossing_equals_statsmodels_root_for_random_campaigns() -> None:
    # Property (issue 9 point 1): for random campaigns, noisy ones included (t^2 V11 / b1^2
    # above 1 in several), the returned speed is where statsmodels' band equals the limit,
    # within 0.01 rpm.
    rng = np.random.default_rng(909)
    wide = 0
    for case in range(12):
        speeds = np.repeat(rng.choice(np.arange(500.0, 6500.0, 500.0), size=rng.integers(3, 6),
                                      replace=False), rng.integers(1, 4))
        sigma = (3.0, 20.0, 60.0, 120.0)[case % 4]
        forces = rng.uniform(0.0, 30.0) + 0.03 * speeds + rng.normal(0.0, sigma, speeds.size)
        alpha = rng.choice([0.05, 0.1, 0.2])
        for model in ("intercept", "origin"):
            fit = regression.fit_force_speed(speeds, forces, model=model, limit=LIMIT,
                                             alpha=alpha)
            exog = sm.add_constant(speeds) if model == "intercept" else speeds[:, None]
            result = sm.OLS(forces, exog).fit()
            wide += fit.t_quantile**2 * fit.covariance[-1][-1] >= fit.slope**2
            for bound, column in ((fit.conservative_speed, "obs_ci_upper"),
                                  (fit.confidence_speed, "mean_ci_upper")):
                if bound.status == "exceeded at zero speed":  # the band starts above L
                    zero = np.array([[1.0, 0.0]]) if model == "intercept" else np.zeros((1, 1))
                    frame = result.get_prediction(zero).summary_frame(alpha=alpha)
                    assert frame[column].iloc[0] >= LIMIT
                    continue
                assert bound.status == "bounded", (case, model, column)
                expected = _statsmodels_crossing(result, model, column, LIMIT, alpha)
                assert bound.speed_rpm == pytest.approx(expected, abs=0.01), (case, model)
    assert wide >= 2  # the cases the old rule called "not bounded" are in the sample


def test_band_is_not_bounded_only_when_it_falls_with_speed() -> None:
    # Force falling with speed, 1 N noise: b1 + t sqrt(V11) < 0, the upper bands fall too and
    # never reach 220 N; nothing is bounded, not even the point estimate.
    fit = regression.fit_force_speed(SPEEDS, 200.0 - 0.01 * SPEEDS + np.tile([1, -1, 0], 5),
                                     model="intercept", limit=LIMIT)
    assert fit.slope < 0
    assert fit.slope + fit.t_quantile * math.sqrt(fit.covariance[1][1]) < 0
    assert fit.allowed_speed.status == "not bounded" and fit.allowed_speed.speed_rpm is None
    assert fit.conservative_speed.status == "not bounded"
    assert fit.conservative_speed.speed_rpm is None
    assert fit.confidence_speed.status == "not bounded"
    # A falling fit buried in noise: the upper band still rises (b1 + t sqrt(V11) > 0) and
    # reaches the limit; the speed is where it does (b0 + b1 x + t sqrt(x' V x + s^2) = L).
    x, y = _data(16, intercept=100.0, slope=-0.002, sigma=40.0)  # fitted b1 = -0.0061
    fit = regression.fit_force_speed(x, y, model="intercept", limit=LIMIT)
    assert fit.slope < 0 < fit.slope + fit.t_quantile * math.sqrt(fit.covariance[1][1])
    assert fit.allowed_speed.status == "not bounded"
    xs = fit.conservative_speed.speed_rpm
    v = np.array([1.0, xs])
    upper = (fit.intercept + fit.slope * xs
             + fit.t_quantile * math.sqrt(v @ np.array(fit.covariance) @ v
                                          + fit.residual_variance))
    assert upper == pytest.approx(LIMIT, rel=1e-9)


def test_limit_already_exceeded_at_zero_speed_gives_zero_not_a_negative_speed() -> None:
    x, y = _data(14, intercept=230.0, slope=0.01, sigma=1.0)
    fit = regression.fit_force_speed(x, y, model="intercept", limit=LIMIT)
    assert fit.allowed_speed.status == "exceeded at zero speed"
    assert fit.allowed_speed.speed_rpm == 0.0
    assert fit.conservative_speed.status == "exceeded at zero speed"


def test_band_level_follows_alpha() -> None:
    # A 95 % band (alpha 0.05) is wider, so its conservative speed is lower than the 90 % one.
    x, y = _data(15)
    f90 = regression.fit_force_speed(x, y, model="origin", limit=LIMIT, alpha=0.1)
    f95 = regression.fit_force_speed(x, y, model="origin", limit=LIMIT, alpha=0.05)
    assert f95.t_quantile == pytest.approx(stats.t.ppf(0.975, 14), rel=1e-12)
    assert f95.conservative_speed.speed_rpm < f90.conservative_speed.speed_rpm


def test_bands_cover_the_truth_at_the_nominal_rate_over_many_seeds() -> None:
    # Known truth F = 0.03 x + N(0, 6^2): the true speed at 220 N is 7333.3 rpm.
    # Fieller: the speed where the upper 90 % confidence band reaches L is a one-sided 95 %
    # lower confidence bound of the true speed. At a fixed grid speed the 90 % confidence band
    # covers the true mean and the 90 % prediction band a new test, each 90 % of the time.
    # 300 seeds: binomial standard error 0.013 (95 %) and 0.017 (90 %); margin 0.045, ~3 s.e.
    seeds = 300
    true_speed = LIMIT / 0.03
    grid = np.array([0.0, 3000.0, 7000.0])
    below, mean_cov, new_cov = 0, np.zeros(3), np.zeros(3)
    rng_new = np.random.default_rng(999)
    for seed in range(seeds):
        x, y = _data(1000 + seed)
        fit = regression.fit_force_speed(x, y, model="origin", limit=LIMIT, grid_rpm=grid)
        below += fit.confidence_speed.speed_rpm <= true_speed
        band = fit.band
        truth = 0.03 * grid
        mean_cov += (np.array(band.confidence_lower) <= truth) & (
            truth <= np.array(band.confidence_upper))
        new = truth + rng_new.normal(0.0, 6.0, grid.size)
        new_cov += (np.array(band.prediction_lower) <= new) & (
            new <= np.array(band.prediction_upper))
    assert below / seeds == pytest.approx(0.95, abs=0.045)
    # At 0 rpm the origin model's confidence band is exactly 0 and covers the true 0 always.
    assert mean_cov[0] == seeds
    assert mean_cov[1:] / seeds == pytest.approx([0.90, 0.90], abs=0.045)
    assert new_cov / seeds == pytest.approx([0.90, 0.90, 0.90], abs=0.045)


def test_intercept_model_lower_bound_covers_at_the_nominal_rate() -> None:
    # Same Fieller argument with an intercept: truth 20 N + 0.028 N/rpm, 220 N at 7142.9 rpm.
    seeds = 300
    true_speed = (LIMIT - 20.0) / 0.028
    below = 0
    for seed in range(seeds):
        x, y = _data(5000 + seed, intercept=20.0, slope=0.028)
        fit = regression.fit_force_speed(x, y, model="intercept", limit=LIMIT,
                                         grid_rpm=np.array([0.0]))
        below += fit.confidence_speed.speed_rpm <= true_speed
    assert below / seeds == pytest.approx(0.95, abs=0.045)


def test_heteroscedastic_residuals_are_flagged_not_hidden() -> None:
    # Noise standard deviation proportional to speed^2 over 40 trials: Breusch-Pagan rejects.
    rng = np.random.default_rng(20)
    x = np.repeat(np.linspace(500.0, 6000.0, 8), 5)
    y = 0.03 * x + rng.normal(0.0, 1.0, x.size) * (x / 1000.0) ** 2
    fit = regression.fit_force_speed(x, y, model="origin", limit=LIMIT)
    bp = {d.name: d for d in fit.diagnostics}["Breusch-Pagan heteroscedasticity"]
    assert bp.p_value < 0.05 and bp.passed is False
    assert bp.code == "variance_changes" and bp.level == 0.05
    assert diagnostic_words(bp) == (
        f"residual variance changes with speed (p = {bp.p_value:.3g} < 0.05)")
    # With n = 4 the Breusch-Pagan test is not run, and says so.
    small = regression.fit_force_speed([1e3, 2e3, 3e3, 4e3], [30.0, 61.0, 89.0, 121.0],
                                       model="origin", limit=LIMIT)
    bp = {d.name: d for d in small.diagnostics}["Breusch-Pagan heteroscedasticity"]
    assert bp.p_value is None and bp.passed is None
    assert (bp.code, bp.n, bp.n_needed) == ("too_few_residuals", 4, 6)
    assert diagnostic_words(bp) == "not run: n = 4 < 6"


def test_r_squared_and_residual_standard_error() -> None:
    x, y = _data(16, intercept=10.0)
    fit = regression.fit_force_speed(x, y, model="intercept", limit=LIMIT)
    resid = y - (fit.intercept + fit.slope * x)
    assert fit.r_squared == pytest.approx(1 - resid @ resid / np.sum((y - y.mean()) ** 2),
                                          rel=1e-10)
    assert fit.residual_std_error == pytest.approx(math.sqrt(resid @ resid / 13), rel=1e-10)


def test_lack_of_fit_f_is_statsmodels_anova_of_the_line_against_speed_as_a_factor() -> None:
    # The line (restricted) against one mean per speed (full, speed as a factor): anova_lm's F
    # and p are the lack-of-fit test, for both models, on a straight and on a bent campaign.
    from statsmodels.stats.anova import anova_lm

    x = SPEEDS
    dummies = (x[:, None] == np.unique(x)[None, :]).astype(float)
    full = sm.OLS
    rng = np.random.default_rng(31)
    for y in (0.03 * x + rng.normal(0.0, 6.0, x.size),            # straight: passes
              0.06 * x - 6e-6 * x**2 + rng.normal(0.0, 2.0, x.size)):  # bent: fails
        factor = full(y, dummies).fit()
        for model in ("intercept", "origin"):
            fit = regression.fit_force_speed(x, y, model=model, limit=LIMIT)
            exog = sm.add_constant(x) if model == "intercept" else x[:, None]
            table = anova_lm(sm.OLS(y, exog).fit(), factor)
            lof = fit.lack_of_fit
            assert lof.statistic == pytest.approx(table["F"].iloc[1], rel=1e-9)
            assert lof.p_value == pytest.approx(table["Pr(>F)"].iloc[1], rel=1e-9)
            assert (lof.df_lack_of_fit, lof.df_pure_error) == (
                int(table["df_diff"].iloc[1]), int(table["df_resid"].iloc[1]))
            assert lof.passed == (lof.p_value >= 0.1)
    assert fit.lack_of_fit.passed is False  # the bent campaign, through the origin
    lof = fit.lack_of_fit
    assert lof.code == "lack_of_fit" and lack_of_fit_words(lof) == (
        f"lack of fit (p = {lof.p_value:.3g} < 0.1): the straight line does not describe these "
        "data")
    # Without a repeated speed there is no pure error: not tested, and said so.
    once = regression.fit_force_speed([1e3, 2e3, 3e3, 4e3], [30.0, 61.0, 89.0, 121.0],
                                      model="origin", limit=LIMIT)
    assert once.lack_of_fit.passed is None and once.lack_of_fit.code == "no_repeated_speed"
    assert lack_of_fit_words(once.lack_of_fit) == (
        "not tested: no speed was repeated, so there is no pure error")


def test_model_choice_is_the_lower_tolerance_speed_among_models_passing_lack_of_fit() -> None:
    # Issue 9 point 4: no pre-test picks the less conservative model. Truly proportional data
    # with an insignificant intercept: both pass lack of fit, the lower tolerance speed wins,
    # even where the intercept's t-test would have picked the origin model.
    x, y = _data(17)
    both = regression.fit_both(x, y, limit=LIMIT)
    assert [f.model for f in both] == ["intercept", "origin"]
    assert both[0].band.speed_rpm == both[1].band.speed_rpm  # one grid for one plot
    assert both[0].intercept_p_value > 0.1  # seed 17: p = 0.59, intercept -2.5 N
    assert all(f.lack_of_fit.passed for f in both)
    model, speed, reason = speed_basis.choose_model(*both)
    lower = min(both, key=lambda f: f.tolerance_speed.speed_rpm)
    assert (model, speed) == (lower.model, lower.tolerance_speed)
    assert reason == ModelReason("lower_of_two_models", model=lower.model)
    words = model_reason_words(reason, both)
    assert "lower" in words and "passes lack of fit" in words
    # A clear 60 N offset: the line through the origin misses the speed means and fails lack
    # of fit, so it is left out; the intercept model passes and gives the speed.
    offset = 60.0 + 0.02 * SPEEDS + np.tile([1.0, -1.0, 0.0], 5)
    both = regression.fit_both(SPEEDS, offset, limit=LIMIT)
    assert both[0].lack_of_fit.passed and both[1].lack_of_fit.passed is False
    model, speed, reason = speed_basis.choose_model(*both)
    assert (model, speed) == ("intercept", both[0].tolerance_speed)
    assert reason == ModelReason("only_model_not_contradicted", model="intercept",
                                 left_out="origin")
    assert "through the origin left out" in model_reason_words(reason, both)
    # Strongly bent (a parabola): both fail, no straight line describes the data, so the
    # permissible speed is not determined (the conservative side: no number from a wrong model).
    parabola = 1e-5 * SPEEDS**2 + np.tile([1.0, -1.0, 0.0], 5)
    both = regression.fit_both(SPEEDS, parabola, limit=LIMIT)
    assert [f.lack_of_fit.passed for f in both] == [False, False]
    model, speed, reason = speed_basis.choose_model(*both)
    assert speed.status == "not determined" and speed.speed_rpm is None
    assert "no straight line describes these data" in note_words(speed)
    assert [r.code for r in speed.reasons] == ["lack_of_fit_failed"]
    assert reason.code == "no_line_fits"  # issue 22: the general line failing decides
    assert "no line is used" in model_reason_words(reason, both)


def test_speed_beyond_the_tested_range_is_flagged_extrapolated() -> None:
    # Hand case of the module doctest: through the origin the fit reaches 220 N at 7253 rpm,
    # above the highest tested 4000 rpm, so it rests on the line beyond the data.
    fit = regression.fit_force_speed([1000, 2000, 3000, 4000], [31.0, 62.0, 89.0, 122.0],
                                     model="origin",
                          limit=220.0)
    assert fit.allowed_speed.extrapolated and fit.conservative_speed.extrapolated
    assert "above the highest tested speed (4000 rpm)" in note_words(fit.allowed_speed)
    # The same data with a 100 N limit: 100 / 0.030333 = 3297 rpm lies inside 1000-4000 rpm.
    inside = regression.fit_force_speed([1000, 2000, 3000, 4000], [31.0, 62.0, 89.0, 122.0],
                             model="origin", limit=100.0)
    assert round(inside.allowed_speed.speed_rpm) == 3297
    assert not inside.allowed_speed.extrapolated and inside.allowed_speed.reasons == ()
