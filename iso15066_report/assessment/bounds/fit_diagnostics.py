"""Tests of a force-against-speed line: residual diagnostics and the lack-of-fit F test.

- Shapiro-Wilk normality and Breusch-Pagan heteroscedasticity of the residuals, flagged (not
  hidden) when they fail at the 5 % level.
- Lack of fit (Draper and Smith, *Applied Regression Analysis*, 3rd ed., section 2.1): with
  repeated speeds the residual sum of squares splits into pure error SS_PE (repetitions about
  their speed's mean, n - m degrees of freedom) and lack of fit SS_LOF = SSR - SS_PE (m - p),
  and ``F = (SS_LOF / (m - p)) / (SS_PE / (n - m))`` tests the straight line against any curve
  through the speed means. A failing test reads "the straight line does not describe these
  data". It is the F of statsmodels' ``anova_lm(line, speed-as-factor)``.

Example: speeds 1, 1, 2, 2, 3, 3 (x1000 rpm), forces on a bent curve 10, 12, 40, 42, 50, 52 N
through the origin.

>>> lof = lack_of_fit([1e3, 1e3, 2e3, 2e3, 3e3, 3e3], [10, 12, 40, 42, 50, 52],
...                   [14.86, 14.86, 29.71, 29.71, 44.57, 44.57], n_params=1, alpha=0.1)
>>> lof.df_lack_of_fit, lof.df_pure_error, lof.passed
(2, 3, False)
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..record import Diagnostic, LackOfFit, LackOfFitCode

#: Residual tests run from these sample sizes on (below: reported as not run).
MIN_N_NORMALITY = 3
MIN_N_HETEROSCEDASTICITY = 6
#: A residual test fails (and is flagged) below this p-value.
DIAGNOSTIC_LEVEL = 0.05


def lack_of_fit(speed_rpm: Sequence[float] | np.ndarray, peak_force: Sequence[float] | np.ndarray,
                fitted: Sequence[float] | np.ndarray, *, n_params: int,
                alpha: float, groups: Sequence[float] | np.ndarray | None = None) -> LackOfFit:
    """Lack-of-fit F test of a fitted line against the speed means (module docstring).

    Parameters
    ----------
    speed_rpm, peak_force : array_like
        [rpm], [N] the fit's data.
    fitted : array_like
        [N] the line's fitted values at ``speed_rpm``.
    n_params : int
        p: 2 with an intercept, 1 through the origin.
    alpha : float
        The test fails (``passed`` False) when its p-value is below ``alpha``.
    groups : array_like, optional
        The repetitions' groups: the tested (commanded) speed of each trial when the fit's x is
        the speed really driven, which differs a little from one repetition to the next;
        default the x values themselves. Pure error is then the scatter
        of the residuals within a group, lack of fit the groups' mean residuals
        (SS_pe + SS_lof = SSR; with x equal within a group it is the classical test).

    Not tested (``passed`` None, ``note`` says why) without a repeated speed (no pure error),
    with no more distinct speeds than parameters (no lack-of-fit degrees of freedom), or when
    the repetitions agree exactly and the line passes through every speed mean (0 / 0).
    """
    from scipy import stats  # lazy: start-up time

    x = np.asarray(speed_rpm, dtype=np.float64)
    y = np.asarray(peak_force, dtype=np.float64)
    residual = y - np.asarray(fitted, dtype=np.float64)
    levels, group = np.unique(x if groups is None else np.asarray(groups, dtype=np.float64),
                              return_inverse=True)
    n, m = int(x.size), int(levels.size)
    # within a group: the residuals' scatter about their mean (y's about its mean when the
    # group's x are equal, since the line is then constant over it)
    mean_residual = np.bincount(group, weights=residual) / np.bincount(group)
    ss_pe = float(np.sum((residual - mean_residual[group]) ** 2))
    ssr = float(residual @ residual)
    df_lof, df_pe = m - n_params, n - m
    if df_pe <= 0:
        return LackOfFit(None, None, df_lof, df_pe, alpha, None, "no_repeated_speed", n_params)
    if df_lof <= 0:
        return LackOfFit(None, None, df_lof, df_pe, alpha, None, "no_lack_of_fit_df", n_params)
    ss_lof = max(ssr - ss_pe, 0.0)
    scale = max(1.0, float(np.max(np.abs(y))) ** 2) * n
    if ss_pe <= 1e-24 * scale:
        if ss_lof <= 1e-24 * scale:
            return LackOfFit(None, None, df_lof, df_pe, alpha, None, "exact_fit", n_params)
        statistic, p_value = float("inf"), 0.0
    else:
        statistic = (ss_lof / df_lof) / (ss_pe / df_pe)
        p_value = float(stats.f.sf(statistic, df_lof, df_pe))
    passed = bool(p_value >= alpha)
    code: LackOfFitCode = ("" if passed else "lack_of_fit" if np.isfinite(statistic) else
                           "lack_of_fit_exact_repetitions")
    return LackOfFit(statistic if np.isfinite(statistic) else None, p_value, df_lof, df_pe,
                     alpha, passed, code, n_params)


def residual_diagnostics(speed_rpm: np.ndarray, residuals: np.ndarray) -> tuple[Diagnostic, ...]:
    """Shapiro-Wilk normality and Breusch-Pagan heteroscedasticity tests of the residuals.

    Each test is run when the sample allows (n >= 3 and n >= 6) and flagged ``passed=False``
    when its p-value is below 0.05; not run (None) otherwise, with the reason.
    """
    from scipy import stats
    from statsmodels.stats.diagnostic import het_breuschpagan
    from statsmodels.tools.tools import add_constant  # not statsmodels.api

    x = np.asarray(speed_rpm, dtype=np.float64)
    r = np.asarray(residuals, dtype=np.float64)
    n = r.size
    scale = max(1.0, float(np.max(np.abs(r)))) if n else 1.0
    degenerate = n == 0 or not np.ptp(r) > 1e-12 * scale
    # Breusch-Pagan regresses the squared residuals; all equal leaves it 0/0.
    flat_squares = n == 0 or not np.ptp(r * r) > 1e-12 * scale * scale
    out = []
    name = "Shapiro-Wilk normality"
    if n < MIN_N_NORMALITY:
        out.append(Diagnostic(name, None, None, None, "too_few_residuals", n, MIN_N_NORMALITY))
    elif degenerate:
        out.append(Diagnostic(name, None, None, None, "residuals_all_equal"))
    else:
        w, p = stats.shapiro(r)
        out.append(Diagnostic(name, float(w), float(p), bool(p >= DIAGNOSTIC_LEVEL),
                              "" if p >= DIAGNOSTIC_LEVEL else "not_normal",
                              level=DIAGNOSTIC_LEVEL))
    name = "Breusch-Pagan heteroscedasticity"
    if n < MIN_N_HETEROSCEDASTICITY:
        out.append(Diagnostic(name, None, None, None, "too_few_residuals", n,
                              MIN_N_HETEROSCEDASTICITY))
    elif flat_squares:
        out.append(Diagnostic(name, None, None, None, "squared_residuals_all_equal"))
    else:
        lm, p, _, _ = het_breuschpagan(r, add_constant(x, has_constant="add"))
        out.append(Diagnostic(name, float(lm), float(p), bool(p >= DIAGNOSTIC_LEVEL),
                              "" if p >= DIAGNOSTIC_LEVEL else "variance_changes",
                              level=DIAGNOSTIC_LEVEL))
    return tuple(out)


