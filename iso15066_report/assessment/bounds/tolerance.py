"""One-sided upper regression tolerance bound of peak force, and the speed where it reaches a limit.

A prediction bound covers one future test; certification is about every contact. The upper
(p, 1 - alpha) tolerance bound at motor speed x0 lies, with confidence 1 - alpha, above the
fraction p (the coverage) of all contacts at that speed:

    T(x0) = b0 + b1 x0 + k s,    k = sqrt(h0) * t'(1 - alpha; df, z_p / sqrt(h0)),

with h0 = x0' (X'X)^-1 x0 the leverage of x0 (x0 = (1, x0) with an intercept, (x0) through the
origin), s the residual standard error on df degrees of freedom, z_p the standard normal
p-quantile and t'(q; df, delta) the q-quantile of the noncentral t distribution
(``scipy.stats.nct``). Sources: Wallis, W. A. (1951), "Tolerance intervals for linear
regression", Proc. Second Berkeley Symp. Math. Stat. Prob., 43-51; Krishnamoorthy, K. and
Mathew, T. (2009), *Statistical Tolerance Regions*, Wiley, ch. 3 (univariate linear regression,
one-sided tolerance factor); the same factor as R's ``tolerance::regtol.int`` (Young, D. S.
(2010), J. Stat. Software 36(5)), ``K = t'(1 - alpha; n - p, sqrt(n*) z_p) / sqrt(n*)`` with
n* = 1 / h0.

As h0 -> 0 (through the origin at 0 rpm) k tends to ``z_p sqrt(df / chi2(alpha; df))``, the
factor of a known mean with an estimated variance; it is used below ``h0 < (z_p / 1e4)^2``
where ``nct.ppf`` loses accuracy (it returns NaN for delta ~ 1e6).

The speed where T reaches the limit L is the first root of ``T(x) - L`` above 0 (a scan of T
over a fine grid, then ``brentq`` in the first bracket). Because T(x*) >= L with probability
1 - alpha at the speed x* where the true p-quantile of force equals L, that speed is, with
confidence at least 1 - alpha, at or below x* for a force that rises with speed: the basis of
the maximum permissible speed.

Examples
--------
With h0 = 0.25, df = 10, p = 0.95, 1 - alpha = 0.90: k = 0.5 t'(0.90; 10, 3.29) = 2.70,
and at h0 = 0 its limit 1.645 sqrt(10 / 4.865) = 2.36:

>>> round(tolerance_factor(0.25, 10, coverage=0.95, confidence=0.90), 4)
2.6993
>>> round(tolerance_factor(0.0, 10, coverage=0.95, confidence=0.90), 4)
2.3582
"""

from __future__ import annotations

import functools
import math
from typing import Callable, Sequence

import numpy as np

from ...defaults import DEFAULT_CONFIDENCE, DEFAULT_COVERAGE
from ..record import ModelName, SpeedBound, SpeedReason

#: Below this noncentrality the noncentral t quantile is used; above, its h0 -> 0 limit.
_MAX_NONCENTRALITY = 1e4
#: Points of the scan for the first crossing of the tolerance bound.
_SCAN_POINTS = 129

#: The upper tolerance bound never reaches the limit (it does not rise with speed).
_NOT_BOUNDED = (SpeedReason("tolerance_bound_not_rising"),)


def check_levels(coverage: float, confidence: float) -> None:
    """Raise ValueError unless 0.5 <= ``coverage`` < 1 and 0 < ``confidence`` < 1."""
    if not 0.5 <= coverage < 1.0:
        raise ValueError(f"coverage p must be in [0.5, 1), got {coverage}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence 1 - alpha must be in (0, 1), got {confidence}")


def tolerance_factor(h0: float | np.ndarray, df: float, coverage: float = DEFAULT_COVERAGE,
                     confidence: float = DEFAULT_CONFIDENCE) -> float | np.ndarray:
    """[-] k of the one-sided upper (p, 1 - alpha) regression tolerance bound ``b'x0 + k s``.

    Parameters
    ----------
    h0 : float or ndarray
        [-] leverage ``x0' (X'X)^-1 x0`` of the speed(s) x0 (>= 0).
    df : float
        Residual degrees of freedom (n minus the number of parameters), > 0.
    coverage : float
        p, the fraction of contacts the bound lies above (0.95).
    confidence : float
        1 - alpha, the confidence that it does (0.90).

    Notes
    -----
    ``k = sqrt(h0) nct.ppf(1 - alpha, df, z_p / sqrt(h0))`` (module docstring for the sources);
    for ``z_p / sqrt(h0) > 1e4`` its limit ``z_p sqrt(df / chi2.ppf(alpha, df))``.
    """
    check_levels(coverage, confidence)
    if not df > 0:
        raise ValueError(f"degrees of freedom must be > 0, got {df}")
    h = np.asarray(h0, dtype=np.float64)
    if np.any(h < 0):
        raise ValueError("leverage h0 must be >= 0")
    if h.ndim == 0:  # the root searches ask for the same speeds again: computed once
        return _scalar_factor(float(h), float(df), float(coverage), float(confidence))
    return _factor(h, df, coverage, confidence)


@functools.lru_cache(maxsize=8192)
def _scalar_factor(h0: float, df: float, coverage: float, confidence: float) -> float:
    """:func:`_factor` of one leverage, memoised (a fit and the planner's design search ask
    for the same k about 2.6 times each; ``nctdtrit`` is most of a region's fitting time)."""
    return float(_factor(np.asarray(h0, dtype=np.float64), df, coverage, confidence))


def _factor(h: np.ndarray, df: float, coverage: float, confidence: float) -> float | np.ndarray:
    """k of :func:`tolerance_factor` for checked arguments."""
    from scipy import special  # lazy: start-up time

    # scipy.special's inverses are stats.norm/chi2/nct.ppf without the per-call overhead.
    z_p = float(special.ndtri(coverage))
    limit = z_p * math.sqrt(df / float(special.chdtri(df, confidence)))  # chi2.ppf(alpha, df)
    root = np.sqrt(h)
    with np.errstate(divide="ignore"):
        delta = np.where(root > 0, z_p / np.where(root > 0, root, 1.0), np.inf)
    small = delta > _MAX_NONCENTRALITY
    k = np.full(h.shape, limit)
    if np.any(~small):
        k[~small] = root[~small] * special.nctdtrit(df, delta[~small], confidence)
    return float(k) if k.ndim == 0 else k


def one_sample_tolerance_factor(n: int, coverage: float = DEFAULT_COVERAGE,
                                confidence: float = DEFAULT_CONFIDENCE) -> float:
    """[-] k of the one-sided upper (p, 1 - alpha) tolerance bound ``mean + k s`` of n values.

    ``k = t'(1 - alpha; n - 1, z_p sqrt(n)) / sqrt(n)`` (noncentral t; NIST/SEMATECH
    e-Handbook 7.2.6.3; Krishnamoorthy and Mathew (2009), ch. 1): :func:`tolerance_factor` of a
    regression on a constant alone (h0 = 1/n, df = n - 1). Used where a speed stands on the
    repetitions at one tested speed (a cap speed, a validation) rather than on a fitted line.

    Parameters
    ----------
    n : int
        Number of values (>= 2: s needs one degree of freedom).
    coverage, confidence : float
        p and 1 - alpha.

    Three repetitions, 95 % of contacts, 90 % confidence:

    >>> round(one_sample_tolerance_factor(3), 3)
    5.311
    """
    if int(n) != n or n < 2:
        raise ValueError(f"a one-sample tolerance bound needs at least 2 values, got {n}")
    return float(tolerance_factor(1.0 / n, n - 1, coverage, confidence))


def one_sample_tolerance_bound(values: Sequence[float] | np.ndarray,
                               coverage: float = DEFAULT_COVERAGE,
                               confidence: float = DEFAULT_CONFIDENCE) -> float:
    """[N] the one-sided upper (p, 1 - alpha) tolerance bound ``mean + k s`` of ``values`` [N]
    (s the sample standard deviation, n - 1 degrees of freedom; k from
    :func:`one_sample_tolerance_factor`).

    119.5, 121 and 118 N: mean 119.5 N, s = 1.5 N, bound 119.5 + 5.311 * 1.5 = 127.5 N:

    >>> round(one_sample_tolerance_bound([119.5, 121.0, 118.0]), 1)
    127.5
    """
    x = np.asarray(values, dtype=np.float64)
    k = one_sample_tolerance_factor(x.size, coverage, confidence)
    return float(x.mean() + k * x.std(ddof=1))


def design_inverse(speed_rpm: Sequence[float] | np.ndarray, model: ModelName) -> np.ndarray:
    """[-] (X'X)^-1 of the tested speeds [rpm]: 2x2 for ``"intercept"`` (columns 1, x), 1x1
    for ``"origin"`` (column x). The planner evaluates designs not yet run with it.

    >>> float(design_inverse([1000.0, 2000.0], "origin")[0, 0]) == 1 / 5e6
    True
    """
    x = np.asarray(speed_rpm, dtype=np.float64)
    design = np.column_stack([np.ones_like(x), x]) if model == "intercept" else x[:, None]
    return np.linalg.inv(design.T @ design)


def leverage(speed_rpm: float | np.ndarray, inverse: np.ndarray) -> float | np.ndarray:
    """[-] h0 = x0' (X'X)^-1 x0 at speed(s) x0 [rpm]; ``inverse`` 2x2 (intercept) or 1x1.

    >>> round(float(leverage(1500.0, design_inverse([1000.0, 2000.0], "intercept"))), 12)
    0.5
    """
    m = np.atleast_2d(np.asarray(inverse, dtype=np.float64))
    x = np.asarray(speed_rpm, dtype=np.float64)
    if m.shape == (1, 1):
        h = m[0, 0] * x * x
    else:
        h = m[0, 0] + 2.0 * m[0, 1] * x + m[1, 1] * x * x
    h = np.maximum(h, 0.0)
    return float(h) if h.ndim == 0 else h


def tolerance_bound(speed_rpm: float | np.ndarray, intercept: float, slope: float,
                    inverse: np.ndarray, residual_std_error: float, df: float,
                    coverage: float = DEFAULT_COVERAGE,
                    confidence: float = DEFAULT_CONFIDENCE) -> float | np.ndarray:
    """[N] the upper (p, 1 - alpha) tolerance bound ``b0 + b1 x0 + k(h0) s`` at speed(s) x0.

    Parameters
    ----------
    speed_rpm : float or ndarray
        [rpm] x0.
    intercept, slope : float
        [N], [N/rpm] b0 (0 through the origin) and b1.
    inverse : ndarray
        (X'X)^-1 of the fit (:func:`design_inverse`).
    residual_std_error : float
        [N] s.
    df : float
        Residual degrees of freedom of s.
    coverage, confidence : float
        p and 1 - alpha.
    """
    x = np.asarray(speed_rpm, dtype=np.float64)
    k = tolerance_factor(leverage(x, inverse), df, coverage, confidence)
    value = intercept + slope * x + k * residual_std_error
    return float(value) if np.ndim(value) == 0 else np.asarray(value)


def first_crossing(function: Callable[[float], float], limit: float, start_rpm: float,
                   *, max_doublings: int = 60) -> float | None:
    """[rpm] the bracketed root of ``function(x) - limit`` above 0 (scipy ``brentq``), with the
    bracket's upper end found by doubling from ``start_rpm``; None when ``function`` stays
    below ``limit`` (``function(0) < limit`` is the caller's precondition).

    For a convex ``function`` (the bands) the root is the only one.

    >>> round(first_crossing(lambda x: 10.0 + 0.03 * x, 220.0, 1000.0), 6)
    7000.0
    """
    from scipy import optimize  # lazy: start-up time

    high = max(float(start_rpm), 1.0)
    for _ in range(max_doublings):
        if function(high) >= limit:
            break
        high *= 2.0
    else:
        return None
    return float(optimize.brentq(lambda x: function(x) - limit, 0.0, high, xtol=1e-9,
                                 rtol=4 * np.finfo(float).eps, maxiter=200))


def tolerance_bound_speed(intercept: float, slope: float, inverse: np.ndarray,
                          residual_std_error: float, df: float, limit: float,
                          coverage: float = DEFAULT_COVERAGE,
                          confidence: float = DEFAULT_CONFIDENCE,
                          start_rpm: float = 1000.0) -> SpeedBound:
    """[rpm] the lowest speed at which the upper tolerance bound reaches ``limit``.

    "exceeded at zero speed" (0 rpm) when the bound is at or above the limit already at 0 rpm;
    "not bounded" when it never reaches it (its slope at infinite speed,
    ``b1 + t(1 - alpha; df) s sqrt(M11)``, not positive, M = (X'X)^-1). Otherwise the first
    root above 0: the bound is scanned on a grid of 129 speeds up to one where it exceeds the
    limit (doubling from ``start_rpm``), so a bound that is not monotone is still caught at its
    first crossing, then refined by ``brentq`` in that bracket.

    Parameters as :func:`tolerance_bound`; ``limit`` [N].

    Through the origin with b1 = 0.03 N/rpm, (X'X)^-1 = 1/3e7, s = 2 N, df = 3: T(x) = 220 N
    at 7007 rpm, below the 7333 rpm where the line reaches it.

    >>> bound = tolerance_bound_speed(0.0, 0.03, np.array([[1 / 3e7]]), 2.0, 3, 220.0)
    >>> bound.status, round(bound.speed_rpm)
    ('bounded', 7007)
    >>> round(float(tolerance_bound(bound.speed_rpm, 0.0, 0.03, np.array([[1 / 3e7]]), 2.0, 3)),
    ...       9)
    220.0
    """
    from scipy import optimize, stats  # lazy: start-up time

    def bound(x: float | np.ndarray) -> float | np.ndarray:
        return tolerance_bound(x, intercept, slope, inverse, residual_std_error, df, coverage,
                               confidence)

    at_zero = float(bound(0.0))
    if at_zero >= limit:
        return SpeedBound("exceeded at zero speed", 0.0, (SpeedReason(
            "tolerance_bound_exceeded_at_zero", force=at_zero, limit=float(limit)),))
    m = np.atleast_2d(np.asarray(inverse, dtype=np.float64))
    t_q = float(stats.t.ppf(confidence, df))
    if slope + t_q * residual_std_error * math.sqrt(max(float(m[-1, -1]), 0.0)) <= 0:
        return SpeedBound("not bounded", None, _NOT_BOUNDED)
    high = max(float(start_rpm), 1.0)
    for _ in range(60):
        if float(bound(high)) >= limit:
            break
        high *= 2.0
    else:
        return SpeedBound("not bounded", None, _NOT_BOUNDED)
    # Scan [0, high] for the first grid speed at or above the limit (a T that is not monotone
    # is caught at its first crossing), then refine in that bracket.
    grid = np.linspace(0.0, high, _SCAN_POINTS)
    first = int(np.argmax(np.asarray(bound(grid)) >= limit))
    if first == 0:  # T(high) >= L by construction, so only round-off gets here
        first = _SCAN_POINTS - 1
    root = optimize.brentq(lambda x: float(bound(x)) - limit, float(grid[first - 1]),
                           float(grid[first]), xtol=1e-9, rtol=4 * np.finfo(float).eps)
    return SpeedBound("bounded", float(root))
