"""Where a fitted line of peak force against speed, or its upper band, reaches the force limit.

For a fit ``F = b0 + b1 x`` of peak force F [N] on motor speed x [rpm] (:mod:`.regression`):

- :func:`point_speed`: the speed at which the line reaches the limit L (point estimate);
- :func:`band_crossing_speed`: the speed at which the upper end of the confidence band of the
  mean (q = 0) or of the prediction band of one new test (q = 1),
  ``U(x) = b0 + b1 x + t sqrt(V00 + 2 V01 x + V11 x^2 + q s^2)`` (:func:`upper_band`), reaches
  L: a closed-form root checked against a bracketed one. Through the origin b0 = V00 = V01 = 0.
"""

from __future__ import annotations

import math

import numpy as np

from ..record import SpeedBound, SpeedReason
from .tolerance import first_crossing

#: The fitted force does not rise with speed; the upper band falls with speed
#: (b1 + t sqrt(V11) <= 0): neither reaches the limit.
_NOT_BOUNDED_SLOPE = (SpeedReason("fit_not_rising"),)
_NOT_BOUNDED_BAND = (SpeedReason("band_not_rising"),)


def upper_band(
    speed_rpm: float | np.ndarray,
    intercept: float,
    slope: float,
    covariance: np.ndarray,
    residual_variance: float,
    t_quantile: float,
    *,
    prediction: bool,
) -> float | np.ndarray:
    """[N] the upper band ``U(x) = b0 + b1 x + t sqrt(V00 + 2 V01 x + V11 x^2 + q s^2)``.

    Parameters as :func:`band_crossing_speed`; ``speed_rpm`` [rpm] a speed or an array.

    >>> round(float(upper_band(1000.0, 0.0, 0.03, np.array([[1e-8]]), 4.0, 2.0,
    ...                        prediction=True)), 6)
    34.004997
    """
    v00, v01, v11 = _covariance_terms(covariance)
    q = 1.0 if prediction else 0.0
    x = np.asarray(speed_rpm, dtype=np.float64)
    variance = np.maximum(v00 + 2.0 * v01 * x + v11 * x * x + q * residual_variance, 0.0)
    value = intercept + slope * x + t_quantile * np.sqrt(variance)
    return float(value) if value.ndim == 0 else value


def _covariance_terms(covariance: np.ndarray) -> tuple[float, float, float]:
    """(V00, V01, V11) of a 2x2 ``cov_params``, or (0, 0, V11) of a 1x1 one (through the
    origin)."""
    cov = np.atleast_2d(np.asarray(covariance, dtype=np.float64))
    if cov.shape == (1, 1):
        return 0.0, 0.0, float(cov[0, 0])
    return float(cov[0, 0]), float(cov[0, 1]), float(cov[1, 1])


def band_crossing_speed(
    intercept: float,
    slope: float,
    covariance: np.ndarray,
    residual_variance: float,
    t_quantile: float,
    limit: float,
    *,
    prediction: bool,
) -> SpeedBound:
    """[rpm] speed at which the upper band reaches ``limit``.

    The upper band ``U(x)`` (:func:`upper_band`) is convex in x. When ``U(0) < L`` and
    ``b1 + t sqrt(V11) > 0`` (its slope at infinite speed) it reaches L exactly once, on the
    branch ``L - b0 - b1 x >= 0`` of the squared equation

        (b1^2 - t^2 V11) x^2 - 2 ((L - b0) b1 + t^2 V01) x + (L - b0)^2 - t^2 (V00 + q s^2) = 0,

    i.e. at ``x = c / (B + sqrt(B^2 - a c))`` with a, B, c the coefficients above (a x^2 - 2 B x
    + c): the smaller root when a > 0, the only positive one when a <= 0 (also when
    ``t^2 V11 / b1^2 >= 1``, and even with a falling fit b1 < 0). The closed form is checked
    against the bracketed root of ``U(x) - L`` (:func:`first_crossing`) and the bracketed root
    is returned when they differ by more than 1e-6 relative (round-off in the closed form).
    "not bounded" only when ``b1 + t sqrt(V11) <= 0``: the band never rises to L.

    Parameters
    ----------
    intercept, slope : float
        [N], [N/rpm] b0 (0 through the origin) and b1.
    covariance : ndarray
        ``cov_params``: 2x2 for (b0, b1), or 1x1 for b1 alone (through the origin).
    residual_variance : float
        [N^2] s^2.
    t_quantile : float
        t(1 - alpha/2, df_resid): the upper end of the two-sided (1 - alpha) band, a one-sided
        (1 - alpha/2) bound.
    limit : float
        [N] the force limit L.
    prediction : bool
        True for the prediction band of one new test (q = 1), False for the confidence band.

    Through the origin with b1 = 0.03 N/rpm, V11 = 1e-8, s^2 = 4 N^2, t = 2: solves
    (220 - 0.03 x)^2 = 4 (1e-8 x^2 + 4).

    >>> bound = band_crossing_speed(0.0, 0.03, np.array([[1e-8]]), 4.0, 2.0, 220.0,
    ...                             prediction=True)
    >>> bound.status, round(bound.speed_rpm, 2)
    ('bounded', 7191.64)
    """
    v00, v01, v11 = _covariance_terms(covariance)
    q = 1.0 if prediction else 0.0
    t2 = t_quantile**2
    at_zero = intercept + t_quantile * math.sqrt(max(v00 + q * residual_variance, 0.0))
    if at_zero >= limit:
        return SpeedBound("exceeded at zero speed", 0.0, (SpeedReason(
            "band_exceeded_at_zero", force=float(at_zero), limit=float(limit)),))
    if slope + t_quantile * math.sqrt(max(v11, 0.0)) <= 0:
        return SpeedBound("not bounded", None, _NOT_BOUNDED_BAND)
    d = limit - intercept
    a = slope**2 - t2 * v11
    b = d * slope + t2 * v01
    c = d**2 - t2 * (v00 + q * residual_variance)
    disc = max(b * b - a * c, 0.0)
    denominator = b + math.sqrt(disc)
    closed = float(c / denominator) if denominator > 0 else math.inf

    def band(x: float) -> float:
        return float(upper_band(x, intercept, slope, covariance, residual_variance, t_quantile,
                                prediction=prediction))

    start = closed if math.isfinite(closed) and closed > 0 else max(d / max(slope, 1e-12), 1.0)
    bracketed = first_crossing(band, limit, start)
    if bracketed is None:  # not reached within 2^60 x start: numerically unbounded
        return SpeedBound("not bounded", None, _NOT_BOUNDED_BAND)
    if math.isfinite(closed) and abs(closed - bracketed) <= 1e-6 * max(bracketed, 1.0):
        return SpeedBound("bounded", closed)
    return SpeedBound("bounded", bracketed)


def point_speed(intercept: float, slope: float, limit: float) -> SpeedBound:
    """[rpm] speed at which the fitted line ``b0 + b1 x`` reaches ``limit``.

    >>> round(point_speed(10.0, 0.03, 220.0).speed_rpm, 9)
    7000.0
    """
    if slope <= 0:
        return SpeedBound("not bounded", None, _NOT_BOUNDED_SLOPE)
    if intercept >= limit:
        return SpeedBound("exceeded at zero speed", 0.0, (SpeedReason(
            "fit_exceeded_at_zero", force=float(intercept), limit=float(limit)),))
    return SpeedBound("bounded", float((limit - intercept) / slope))
