"""The speed-rule cases' builders shared by the speed-rule tests: ``row`` (one trial),
``assess`` (a region from rows) and ``independent_tolerance_speed`` (the bound computed
without the package)."""

from __future__ import annotations

import math
import numpy as np
from scipy import optimize, stats
from iso15066_report.core.actuator.model import ActuatorParams, ControllerParams
from iso15066_report.assessment.verdicts import compliance
from iso15066_report.assessment.impacts import limit_checks
from iso15066_report.assessment.record import Gamma, ObserverComparison, TrialResult
from iso15066_report.core.standard.iso import body_region

ACTUATOR = ActuatorParams()
NO_OBSERVERS = ObserverComparison((), Gamma(None, 0), None)
Z95 = stats.norm.ppf(0.95)


def row(speed: float, first: float, highest: float, rep: int, *, limit: float = 220.0,
        uncertainty: float = 0.0, contact_speed: float | None = None) -> TrialResult:
    """An abdomen trial at ``speed`` [rpm] with first-impact and highest peak [N], judged
    against ``limit`` [N] under guarded acceptance with U = ``uncertainty`` [N]."""
    rule = limit_checks.GUARDED if uncertainty else limit_checks.SIMPLE
    check = limit_checks.force_check(limit_checks.TRANSIENT_FORCE, highest, limit,
                                     uncertainty=uncertainty, rule=rule)
    quasi = limit_checks.force_check(limit_checks.QUASI_STATIC_FORCE, None, limit / 2)
    tid = f"abdomen_{speed:.0f}_{rep}"
    return TrialResult(
        trial_id=tid, source_file=f"{tid}.mcap", sha256="", body_region="abdomen",
        speed_rpm=speed, repetition=rep, online_observer="none", start_time_ns=None,
        clock_offset=None, sample_rate=1000.0, device_sample_rate=2000.0, noise_std=0.1,
        peak_force=highest, quasi_static_force=None, transient=check, quasi_static=quasi,
        pressures=(), margin=check.margin, margin_percent=check.margin_percent,
        verdict=check.verdict, impacts=(), first_impact_force=first,
        reimpact_force=highest if highest > first else None, contact_speed_rpm=contact_speed)


def assess(rows, *, speed_limit: float | None = None, operating: float | None = None):
    return compliance.region_assessment(body_region("abdomen"), rows, NO_OBSERVERS,
                                        actuator=ACTUATOR, controller=ControllerParams(),
                                        alpha=0.1, speed_limit=speed_limit,
                                        operating_speed_rpm=operating)


def independent_tolerance_speed(x, y, limit: float, intercept: bool = True) -> float:
    """The speed where the (0.95, 0.90) regression tolerance bound reaches ``limit``, from
    statsmodels OLS and scipy.stats.nct (k = sqrt(h0) t'(0.90; df, z_p / sqrt(h0)))."""
    import statsmodels.api as sm
    x = np.asarray(x, float)
    exog = sm.add_constant(x) if intercept else x[:, None]
    fit = sm.OLS(np.asarray(y, float), exog).fit()
    inverse = np.linalg.inv(exog.T @ exog)
    s = math.sqrt(fit.scale)

    def bound(x0: float) -> float:
        v = np.array([1.0, x0]) if intercept else np.array([x0])
        h0 = float(v @ inverse @ v)
        k = math.sqrt(h0) * stats.nct.ppf(0.90, fit.df_resid, Z95 / math.sqrt(h0))
        return float(v @ fit.params) + k * s - limit

    return float(optimize.brentq(bound, 1.0, 1e5, xtol=1e-9))
