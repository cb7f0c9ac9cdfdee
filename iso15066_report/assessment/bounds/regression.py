"""Peak force against motor speed: OLS fits, bands, inverse prediction.

Per body region the peak force F [N] of each trial is regressed on the commanded motor speed
x [rpm] by ordinary least squares (statsmodels), with an intercept (``F = b0 + b1 x``) and
through the origin (``F = b1 x``, the proportionality of Eq. 27). For each fit:

- the (1 - alpha) confidence band of the mean and prediction band of one new test over a speed
  grid (statsmodels ``get_prediction(X).summary_frame(alpha)``: ``mean_ci_*``, ``obs_ci_*``);
- the speed at which the fit reaches the transient limit L (point estimate), the speed at which
  the upper confidence band reaches it, and the conservative speed at which the upper
  prediction band reaches it (:mod:`.limit_crossing`). A band ``b0 + b1 x + t sqrt(V00 + 2 V01 x + V11 x^2 + q s^2)``
  reaches L where

      (b1^2 - t^2 V11) x^2 - 2 ((L - b0) b1 + t^2 V01) x + (L - b0)^2 - t^2 (V00 + q s^2) = 0,

  b = params, V = cov_params, s^2 = scale, t = t(1 - alpha/2, df_resid), q = 0 for the
  confidence band and 1 for the prediction band; through the origin b0 = V00 = V01 = 0. The
  upper band is convex in x: below L at 0 rpm and with ``b1 + t sqrt(V11) > 0`` it reaches L
  exactly once, at the root on the branch ``L - b0 - b1 x >= 0`` (also when
  ``t^2 V11 / b1^2 >= 1``); only ``b1 + t sqrt(V11) <= 0`` leaves it "not bounded".
  The upper end of a two-sided (1 - alpha) band is a one-sided (1 - alpha/2) bound.
- the lack-of-fit F test (:mod:`.fit_diagnostics`) and the one-sided upper (p, 1 - alpha)
  tolerance bound with the speed where it reaches L (:mod:`.tolerance`), the basis of the
  maximum permissible speed; :func:`choose_model` (:mod:`.speed_basis`) picks the basis
  conservatively;
- fewer than three distinct speeds: "insufficient data", no numbers at all.

Examples
--------
Through the origin the slope is sum(x y) / sum(x^2) = 910000 / 30e6 = 0.030333 N/rpm, and it
reaches 220 N at 220 / 0.030333 = 7253 rpm:

>>> fit = fit_force_speed([1000, 2000, 3000, 4000], [31.0, 62.0, 89.0, 122.0], model="origin",
...                       limit=220.0)
>>> round(fit.slope, 6), fit.allowed_speed.status, round(fit.allowed_speed.speed_rpm)
(0.030333, 'bounded', 7253)
>>> fit.conservative_speed.speed_rpm < fit.confidence_speed.speed_rpm < 7253
True
>>> fit_force_speed([3000, 3000, 5000], [90.0, 92.0, 150.0], model="origin",
...                 limit=220.0).allowed_speed.status
'insufficient data'
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from typing import Callable, Sequence

import numpy as np

from ..record import EXTRAPOLATED, Band, ForceSpeedFit, ModelName, SpeedBound, SpeedReason
from .fit_diagnostics import lack_of_fit, residual_diagnostics
from .limit_crossing import band_crossing_speed, point_speed
from ...defaults import ALPHA, DEFAULT_CONFIDENCE, DEFAULT_COVERAGE
from .tolerance import (
    check_levels,
    design_inverse,
    tolerance_bound,
    tolerance_bound_speed,
)

__all__ = ["extrapolation_reason", "fit_both", "fit_force_speed", "mark_extrapolation", "speed_grid"]

#: Fewer distinct speeds than this give "insufficient data".
MIN_DISTINCT_SPEEDS = 3
#: Points of the band grid.
GRID_POINTS = 101


def extrapolation_reason(speed_rpm: float, lowest_rpm: float, highest_rpm: float,
                         region: str = "") -> SpeedReason | None:
    """The ``"extrapolated"`` reason of a speed outside the tested range [``lowest_rpm``,
    ``highest_rpm``] (None inside it); ``region`` names whose tested speeds they are.

    >>> r = extrapolation_reason(1500.0, 2000.0, 6000.0, "Skull and forehead")
    >>> r.code, r.side, r.speed_rpm, r.region
    ('extrapolated', 'below', 2000.0, 'Skull and forehead')
    >>> extrapolation_reason(3000.0, 2000.0, 6000.0) is None
    True
    """
    if speed_rpm < lowest_rpm:
        return SpeedReason(EXTRAPOLATED, speed_rpm=lowest_rpm, side="below", region=region)
    if speed_rpm > highest_rpm:
        return SpeedReason(EXTRAPOLATED, speed_rpm=highest_rpm, side="above", region=region)
    return None


def mark_extrapolation(bound: SpeedBound, lowest_rpm: float, highest_rpm: float) -> SpeedBound:
    """``bound`` flagged ``extrapolated`` (with an ``"extrapolated"`` reason) when its speed
    lies outside the tested range [``lowest_rpm``, ``highest_rpm``].

    >>> [r.side for r in mark_extrapolation(SpeedBound("bounded", 7253.0), 1000.0,
    ...                                     4000.0).reasons]
    ['above']
    >>> mark_extrapolation(SpeedBound("bounded", 3000.0), 1000.0, 4000.0).extrapolated
    False
    """
    if bound.status != "bounded" or bound.speed_rpm is None:
        return bound
    reason = extrapolation_reason(bound.speed_rpm, lowest_rpm, highest_rpm)
    if reason is None:
        return bound
    return dataclasses.replace(bound, extrapolated=True, reasons=(*bound.reasons, reason))


def _insufficient(model: ModelName, n: int, distinct: int, alpha: float, coverage: float,
                  confidence: float) -> ForceSpeedFit:
    bound = SpeedBound("insufficient data", None, (SpeedReason(
        "too_few_speeds", distinct_speeds=distinct, needed_speeds=MIN_DISTINCT_SPEEDS),))
    return ForceSpeedFit(
        model=model, status="insufficient data", n=n, distinct_speeds=distinct, alpha=alpha,
        intercept=None, intercept_se=None, slope=None, slope_se=None, intercept_p_value=None,
        covariance=(), residual_variance=None, residual_std_error=None, df_resid=None,
        t_quantile=None, r_squared=None, diagnostics=(), band=None,
        allowed_speed=bound, confidence_speed=bound, conservative_speed=bound,
        lack_of_fit=None, coverage=coverage, confidence=confidence, design_inverse=(),
        tolerance_speed=bound,
    )


def speed_grid(speed_rpm: np.ndarray, bounds: Sequence[SpeedBound],
               points: int = GRID_POINTS) -> np.ndarray:
    """[rpm] grid from 0 to 1.25x the highest tested speed or 1.1x the highest bounded speed
    (at most 4x the highest tested speed), for the bands."""
    top_tested = float(np.max(speed_rpm))
    top = 1.25 * top_tested
    numbers = [b.speed_rpm for b in bounds if b.speed_rpm is not None]
    if numbers:
        top = max(top, min(1.1 * max(numbers), 4.0 * top_tested))
    return np.linspace(0.0, top, points)


def fit_force_speed(
    speed_rpm: Sequence[float] | np.ndarray,
    peak_force: Sequence[float] | np.ndarray,
    *,
    model: ModelName,
    limit: float,
    alpha: float = ALPHA,
    coverage: float = DEFAULT_COVERAGE,
    confidence: float = DEFAULT_CONFIDENCE,
    grid_rpm: np.ndarray | None = None,
) -> ForceSpeedFit:
    """OLS of peak force on motor speed with bands, lack of fit and the four speeds at ``limit``.

    Parameters
    ----------
    speed_rpm : array_like
        [rpm] commanded motor speed of each trial.
    peak_force : array_like
        [N] measured peak force of each trial's first impact.
    model : {"intercept", "origin"}
        With an intercept, or through the origin (Eq. 27).
    limit : float
        [N] the region's transient force limit.
    alpha : float
        Bands at level 1 - alpha (0.1: the paper's 90 %, two-sided), and the lack-of-fit test.
    coverage, confidence : float
        p and 1 - alpha of the upper tolerance bound (:mod:`iso15066_report.assessment.bounds.tolerance`).
    grid_rpm : ndarray, optional
        [rpm] where to evaluate the bands; default :func:`speed_grid`.
    """
    fitted = _fit_bounds(speed_rpm, peak_force, model, limit, alpha, coverage, confidence)
    return fitted if isinstance(fitted, ForceSpeedFit) else fitted[1](grid_rpm)


def _check_fit_inputs(x: np.ndarray, y: np.ndarray, alpha: float, coverage: float,
                      confidence: float) -> None:
    """Raise ``ValueError`` unless speed ``x`` [rpm] and force ``y`` [N] are 1-D of equal length,
    the band level ``alpha`` lies in (0, 1) and the tolerance levels are valid
    (:func:`~.tolerance.check_levels`)."""
    if x.shape != y.shape or x.ndim != 1:
        raise ValueError(f"speed and force must be 1-D of equal length, got {x.shape}, {y.shape}")
    if not 0 < alpha < 1:
        raise ValueError(f"alpha must be in (0, 1), got {alpha}")
    check_levels(coverage, confidence)


def _line_coefficients(result, model: ModelName, y: np.ndarray
                       ) -> tuple[float, float | None, float | None, float, float]:
    """The fitted line of an OLS ``result``: b0 [N], its standard error [N] and p-value [-], b1
    [N/rpm] and its standard error [N/rpm].

    Through the origin b0 = 0 with neither error nor test. A fit exact to round-off (residual
    standard error at most 1e-10 of the largest force ``y`` [N]) has no meaningful test of the
    intercept: its p-value is None, not noise.
    """
    params = np.asarray(result.params, dtype=np.float64)
    bse = np.asarray(result.bse, dtype=np.float64)
    if model != "intercept":
        return 0.0, None, None, float(params[0]), float(bse[0])
    p_value = float(result.pvalues[0])
    exact = math.sqrt(float(result.scale)) <= 1e-10 * float(np.max(np.abs(y)))
    b0_p = p_value if math.isfinite(p_value) and not exact else None
    return float(params[0]), float(bse[0]), b0_p, float(params[1]), float(bse[1])


def _limit_speeds(b0: float, b1: float, cov: np.ndarray, scale: float, t_q: float,
                  inverse: np.ndarray, df: float, limit: float, coverage: float,
                  confidence: float, x: np.ndarray) -> tuple[SpeedBound, ...]:
    """[rpm] the four speeds at which the fit reaches ``limit`` [N]: the line (point estimate),
    the upper confidence band, the upper prediction band (conservative) and the upper tolerance
    bound; each marked extrapolated outside the tested speeds ``x`` [rpm].

    ``b0`` [N], ``b1`` [N/rpm], ``cov`` their ``cov_params``, ``scale`` [N^2] s^2, ``t_q`` the
    bands' t quantile, ``inverse`` (X'X)^-1, ``df`` the residual degrees of freedom.
    """
    lowest, highest = float(x.min()), float(x.max())
    s = math.sqrt(scale)
    return tuple(
        mark_extrapolation(bound, lowest, highest)
        for bound in (
            point_speed(b0, b1, limit),
            band_crossing_speed(b0, b1, cov, scale, t_q, limit, prediction=False),
            band_crossing_speed(b0, b1, cov, scale, t_q, limit, prediction=True),
            tolerance_bound_speed(b0, b1, inverse, s, df, limit, coverage, confidence,
                                  start_rpm=highest),
        )
    )


def _bands(result, model: ModelName, grid: np.ndarray, alpha: float, b0: float, b1: float,
           inverse: np.ndarray, df: float, coverage: float, confidence: float) -> Band:
    """The fit's mean with its (1 - ``alpha``) confidence and prediction bands
    (statsmodels ``summary_frame``) and its upper tolerance bound, in [N] over the speed
    ``grid`` [rpm]."""
    from statsmodels.tools.tools import add_constant  # lazy: start-up time

    grid = np.asarray(grid, dtype=np.float64)
    grid_exog = add_constant(grid, has_constant="add") if model == "intercept" else grid[:, None]
    frame = result.get_prediction(grid_exog).summary_frame(alpha=alpha)
    s = math.sqrt(float(result.scale))
    tolerance = np.atleast_1d(tolerance_bound(grid, b0, b1, inverse, s, df, coverage,
                                              confidence))
    return Band(
        speed_rpm=tuple(float(v) for v in grid),
        mean=tuple(float(v) for v in frame["mean"]),
        confidence_lower=tuple(float(v) for v in frame["mean_ci_lower"]),
        confidence_upper=tuple(float(v) for v in frame["mean_ci_upper"]),
        prediction_lower=tuple(float(v) for v in frame["obs_ci_lower"]),
        prediction_upper=tuple(float(v) for v in frame["obs_ci_upper"]),
        tolerance_upper=tuple(float(v) for v in tolerance),
    )


def _fit_bounds(speed_rpm: Sequence[float] | np.ndarray, peak_force: Sequence[float] | np.ndarray,
                model: ModelName, limit: float, alpha: float, coverage: float, confidence: float,
                groups: Sequence[float] | np.ndarray | None = None
                ) -> ForceSpeedFit | tuple[tuple[SpeedBound, ...], Callable[[np.ndarray | None],
                                                                       ForceSpeedFit]]:
    """The fit and its four speeds at ``limit``; the insufficient fit, or (the speeds, a
    function of the band's grid giving the whole :class:`ForceSpeedFit`), so
    :func:`fit_both` finds both models' speeds, then draws both bands on one grid without
    fitting and searching the speeds again."""
    x = np.asarray(speed_rpm, dtype=np.float64)
    y = np.asarray(peak_force, dtype=np.float64)
    _check_fit_inputs(x, y, alpha, coverage, confidence)
    n = int(x.size)
    # distinct tested speeds (the groups' when x is the speed really driven)
    distinct = int(np.unique(x if groups is None else np.asarray(groups, dtype=np.float64)).size)
    if distinct < MIN_DISTINCT_SPEEDS:
        return _insufficient(model, n, distinct, alpha, coverage, confidence)
    # Imported here, not at the top: a campaign too small to fit never loads them (start-up).
    from scipy import stats
    from statsmodels.regression.linear_model import OLS  # not statsmodels.api
    from statsmodels.tools.tools import add_constant

    exog = add_constant(x, has_constant="add") if model == "intercept" else x[:, None]
    result = OLS(y, exog).fit()
    cov = np.asarray(result.cov_params(), dtype=np.float64)
    scale = float(result.scale)
    df = float(result.df_resid)
    t_q = float(stats.t.ppf(1.0 - alpha / 2.0, df))
    b0, b0_se, b0_p, b1, b1_se = _line_coefficients(result, model, y)
    inverse = design_inverse(x, model)
    speeds = _limit_speeds(b0, b1, cov, scale, t_q, inverse, df, limit, coverage, confidence, x)
    allowed, confidence_bound, conservative, tolerance_speed = speeds

    def with_band(grid_rpm: np.ndarray | None) -> ForceSpeedFit:
        grid = speed_grid(x, speeds) if grid_rpm is None else grid_rpm
        band = _bands(result, model, grid, alpha, b0, b1, inverse, df, coverage, confidence)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # rsquared of a perfect fit divides 0 by 0
            r2 = float(result.rsquared)
        fitted = np.asarray(result.fittedvalues, dtype=np.float64)
        return ForceSpeedFit(
            model=model, status="fitted", n=n, distinct_speeds=distinct, alpha=float(alpha),
            intercept=b0, intercept_se=b0_se, slope=b1, slope_se=b1_se, intercept_p_value=b0_p,
            covariance=tuple(tuple(float(v) for v in row) for row in cov),
            residual_variance=scale, residual_std_error=math.sqrt(scale), df_resid=df,
            t_quantile=t_q, r_squared=r2 if math.isfinite(r2) else None,
            diagnostics=residual_diagnostics(x, np.asarray(result.resid, dtype=np.float64)),
            band=band, allowed_speed=allowed, confidence_speed=confidence_bound,
            conservative_speed=conservative,
            lack_of_fit=lack_of_fit(x, y, fitted, n_params=exog.shape[1], alpha=alpha,
                                    groups=groups),
            coverage=float(coverage), confidence=float(confidence),
            design_inverse=tuple(tuple(float(v) for v in row) for row in inverse),
            tolerance_speed=tolerance_speed,
        )

    return speeds, with_band


def fit_both(
    speed_rpm: Sequence[float] | np.ndarray,
    peak_force: Sequence[float] | np.ndarray,
    *,
    limit: float,
    alpha: float = ALPHA,
    coverage: float = DEFAULT_COVERAGE,
    confidence: float = DEFAULT_CONFIDENCE,
    groups: Sequence[float] | np.ndarray | None = None,
) -> tuple[ForceSpeedFit, ForceSpeedFit]:
    """The intercept and through-origin fits on one common speed grid (for one plot).

    ``groups``: each trial's tested (commanded) speed when ``speed_rpm`` is the speed really
    driven (the repetitions and distinct speeds of the lack-of-fit test,
    :func:`~.fit_diagnostics.lack_of_fit`); default ``speed_rpm``."""
    x = np.asarray(speed_rpm, dtype=np.float64)
    first = [_fit_bounds(x, peak_force, m, limit, alpha, coverage, confidence, groups)  # type: ignore[arg-type]
             for m in ("intercept", "origin")]
    if any(isinstance(f, ForceSpeedFit) for f in first):  # not both fitted: each on its own grid
        return tuple(f if isinstance(f, ForceSpeedFit) else f[1](None)  # type: ignore[return-value]
                     for f in first)
    grid = speed_grid(x, [b for f in first for b in f[0]])  # type: ignore[union-attr]
    return first[0][1](grid), first[1][1](grid)  # type: ignore[index]
