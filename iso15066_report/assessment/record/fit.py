"""A force-speed fit of one body region (Eq. 27): coefficients, bands over a speed grid,
diagnostics and the lack-of-fit test, and the speeds it gives.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from ...defaults import DEFAULT_CONFIDENCE, DEFAULT_COVERAGE
from .serialisation import Serialisable
from .verdicts import ModelName, SpeedBound


@dataclass(frozen=True)
class Band(Serialisable):
    """A fit's mean and bands over a speed grid (statsmodels ``summary_frame``).

    Attributes
    ----------
    speed_rpm : tuple of float
        [rpm] the grid, from 0 to beyond the allowed speed and the highest tested speed.
    mean : tuple of float
        [N] fitted force.
    confidence_lower, confidence_upper : tuple of float
        [N] (1 - alpha) confidence band of the mean (``mean_ci_*``).
    prediction_lower, prediction_upper : tuple of float
        [N] (1 - alpha) prediction band of one new test (``obs_ci_*``).
    tolerance_upper : tuple of float
        [N] upper (p, 1 - alpha) tolerance bound (:mod:`iso15066_report.assessment.bounds.tolerance`).
    """

    speed_rpm: tuple[float, ...]
    mean: tuple[float, ...]
    confidence_lower: tuple[float, ...]
    confidence_upper: tuple[float, ...]
    prediction_lower: tuple[float, ...]
    prediction_upper: tuple[float, ...]
    tolerance_upper: tuple[float, ...] = ()


#: Why a residual test was not run, or what its failure means (:class:`Diagnostic`), a code the
#: report puts in words (:mod:`iso15066_report.report.fit_reasons`); empty when it passed.
DiagnosticCode = Literal["", "too_few_residuals", "residuals_all_equal",
                         "squared_residuals_all_equal", "not_normal", "variance_changes"]
#: What each :data:`DiagnosticCode` means (published in metrics.schema.json).
DIAGNOSTIC_CODES: dict[str, str] = {
    "": "the test passed (or nothing to say)",
    "too_few_residuals": "not run: `n` residuals, fewer than the `n_needed` the test needs",
    "residuals_all_equal": "not run: the residuals are all equal",
    "squared_residuals_all_equal": "not run: the squared residuals are all equal",
    "not_normal": "the residuals are not normal (`p_value` below `level`)",
    "variance_changes": "the residual variance changes with speed (`p_value` below `level`)",
}
#: Why a lack-of-fit test was not made, or what its failure means (:class:`LackOfFit`), a code
#: the report puts in words; empty when it passed.
LackOfFitCode = Literal["", "no_repeated_speed", "no_lack_of_fit_df", "exact_fit",
                        "lack_of_fit", "lack_of_fit_exact_repetitions"]
#: What each :data:`LackOfFitCode` means (published in metrics.schema.json).
LACK_OF_FIT_CODES: dict[str, str] = {
    "": "the test passed",
    "no_repeated_speed": "not tested: no speed was repeated, so there is no pure error",
    "no_lack_of_fit_df": "not tested: the distinct speeds (`df_lack_of_fit` + `parameters`) "
                         "leave no degrees of freedom for lack of fit of a line with "
                         "`parameters` parameters",
    "exact_fit": "not tested: the line passes through every repeated value exactly",
    "lack_of_fit": "lack of fit (`p_value` < `alpha`): the straight line does not describe "
                   "the data",
    "lack_of_fit_exact_repetitions": "lack of fit: the repetitions agree exactly and the "
                                     "straight line misses their means",
}


@dataclass(frozen=True)
class Diagnostic(Serialisable):
    """A residual test: flagged, not hidden, when it fails.

    Attributes
    ----------
    name : str
        ``"Shapiro-Wilk normality"`` or ``"Breusch-Pagan heteroscedasticity"``.
    statistic, p_value : float or None
        None when ``n`` is too small to run the test (``code`` says so).
    passed : bool or None
        ``p_value >= level``; None when not run.
    code : str
        :data:`DiagnosticCode`: why it was not run or what its failure means (empty when it
        passed); :data:`DIAGNOSTIC_CODES` gives each code's meaning.
    n, n_needed : int or None
        ``"too_few_residuals"``: the residuals there are and the number the test needs.
    level : float or None
        [-] the level the test is judged at (0.05); None when it was not run.
    """

    name: str
    statistic: float | None
    p_value: float | None
    passed: bool | None
    code: DiagnosticCode = ""
    n: int | None = None
    n_needed: int | None = None
    level: float | None = None


@dataclass(frozen=True)
class LackOfFit(Serialisable):
    """Lack-of-fit F test of a straight line against the means at the repeated speeds.

    ``F = (SS_LOF / (m - p)) / (SS_PE / (n - m))`` with SS_PE the pure error (scatter of the
    repetitions about their speed's mean), SS_LOF = SSR - SS_PE, n trials, m distinct speeds,
    p parameters of the line (Draper and Smith, *Applied Regression Analysis*, 3rd ed., 2.1;
    statsmodels ``anova_lm`` of the line against speed as a factor gives the same F).

    Attributes
    ----------
    statistic, p_value : float or None
        F and its upper-tail p-value; None when the test cannot be made (``code`` says why).
    df_lack_of_fit, df_pure_error : int
        m - p and n - m.
    alpha : float
        [-] the level it is judged at (the analysis' alpha).
    passed : bool or None
        ``p_value >= alpha`` (the line is not contradicted); None when not tested.
    code : str
        :data:`LackOfFitCode`: why it was not tested, or what a failure means (empty when it
        passed); :data:`LACK_OF_FIT_CODES` gives each code's meaning.
    parameters : int or None
        p, the line's parameters (2 with intercept, 1 through the origin); None when not
        given.
    """

    statistic: float | None
    p_value: float | None
    df_lack_of_fit: int
    df_pure_error: int
    alpha: float
    passed: bool | None
    code: LackOfFitCode = ""
    parameters: int | None = None


@dataclass(frozen=True)
class ForceSpeedFit(Serialisable):
    """OLS of peak force [N] against motor speed [rpm] for one region and one model.

    Attributes
    ----------
    model : str
        ``"intercept"`` (F = b0 + b1 x) or ``"origin"`` (F = b1 x, Eq. 27).
    status : str
        ``"fitted"`` or ``"insufficient data"`` (fewer than three distinct speeds: every
        number below is None and the speeds say "insufficient data").
    n, distinct_speeds : int
        Number of trials and of distinct commanded speeds.
    alpha : float
        [-] 1 - confidence level of the bands (0.1: the paper's 90 %).
    intercept, intercept_se : float or None
        [N] b0 and its standard error (0.0 and None for the origin model).
    slope, slope_se : float or None
        [N/rpm] b1 and its standard error.
    intercept_p_value : float or None
        Two-sided t-test of b0 = 0 (intercept model only).
    covariance : tuple of tuple of float
        ``cov_params`` in parameter order (b0, b1) or (b1,).
    residual_variance : float or None
        [N^2] s^2 (``scale``).
    residual_std_error : float or None
        [N] s.
    df_resid : float or None
        Residual degrees of freedom.
    t_quantile : float or None
        t(1 - alpha/2, df_resid).
    r_squared : float or None
        statsmodels ``rsquared`` (uncentred for the origin model, as statsmodels defines it).
    diagnostics : tuple of Diagnostic
    band : Band or None
    allowed_speed : SpeedBound
        Where the fit reaches the transient limit (point estimate).
    confidence_speed : SpeedBound
        Where the upper confidence band of the mean reaches it (the paper's 90 % band).
    conservative_speed : SpeedBound
        Where the upper prediction band of one new test reaches it (the upper end of the
        two-sided (1 - alpha) band: a one-sided (1 - alpha/2) prediction bound).
    lack_of_fit : LackOfFit or None
        The lack-of-fit F test (None for an insufficient fit).
    coverage, confidence : float
        [-] p and 1 - alpha of the tolerance bound.
    design_inverse : tuple of tuple of float
        (X'X)^-1 of the tested speeds, parameter order as ``covariance`` (the tolerance bound's
        leverage; empty for an insufficient fit).
    tolerance_speed : SpeedBound
        Where the upper (p, 1 - alpha) tolerance bound reaches the limit: with confidence
        1 - alpha, at most the fraction 1 - p of contacts at that speed exceed the limit. The
        basis of the maximum permissible speed.
    """

    model: ModelName
    status: Literal["fitted", "insufficient data"]
    n: int
    distinct_speeds: int
    alpha: float
    intercept: float | None
    intercept_se: float | None
    slope: float | None
    slope_se: float | None
    intercept_p_value: float | None
    covariance: tuple[tuple[float, ...], ...]
    residual_variance: float | None
    residual_std_error: float | None
    df_resid: float | None
    t_quantile: float | None
    r_squared: float | None
    diagnostics: tuple[Diagnostic, ...]
    band: Band | None
    allowed_speed: SpeedBound
    confidence_speed: SpeedBound
    conservative_speed: SpeedBound
    lack_of_fit: LackOfFit | None = None
    coverage: float = DEFAULT_COVERAGE
    confidence: float = DEFAULT_CONFIDENCE
    design_inverse: tuple[tuple[float, ...], ...] = ()
    tolerance_speed: SpeedBound = SpeedBound("insufficient data", None)
