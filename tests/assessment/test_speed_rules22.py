"""Issue 22 points 1-3: a cap speed needs the one-sample tolerance bound, the highest peak is a
second response, and the origin line never rescues a general line that fails lack of fit.

Hand-made trial rows (no simulation): each test builds the campaign its rule is about and
says where the expected numbers come from. The statistics are re-derived here with
statsmodels and scipy.stats.nct, independently of the package's code.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import optimize, stats

from iso15066_report.core.actuator.model import ActuatorParams, ControllerParams
from iso15066_report.assessment.verdicts import compliance
from iso15066_report.assessment.impacts import limit_checks
from iso15066_report.assessment.record import Gamma, ObserverComparison, TrialResult
from iso15066_report.report.region_reasons import response_words
from iso15066_report.core.standard.iso import body_region
from iso15066_report.report.verdict_reasons import verdict_words  # noqa: E402

ACTUATOR = ActuatorParams()
NO_OBSERVERS = ObserverComparison((), Gamma(None, 0), None)
Z95 = stats.norm.ppf(0.95)


from speed_rules22_cases import assess, independent_tolerance_speed, row  # noqa: E402


# -- point 1 ---------------------------------------------------------------------------------
# Guarded acceptance, L = 130 N, U = 5 N: the speed is derived against L - U = 125 N. First
# impacts 0.1 N/rpm (their line reaches 125 N near 1200 rpm, far above the tested speeds);
# highest peaks 81 / 119.5 / 151 N mean at 300 / 400 / 500 rpm: not a straight line (the
# middle mean 3.5 N above the chord, pure-error s near 1 N), so only tested speeds carry the
# speed (point 2); the 500 rpm trials fail (150 + 5 > 130).
def _cap_rows(at_400: tuple[float, float, float]) -> list[TrialResult]:
    peaks = {300.0: (80.0, 81.0, 82.0), 400.0: at_400, 500.0: (150.0, 152.0, 151.0)}
    return [row(s, 0.1 * s + d, p, r + 1, limit=130.0, uncertainty=5.0)
            for s, ps in peaks.items() for r, (p, d) in enumerate(zip(ps, (-1.0, 0.0, 1.0)))]


def test_three_passes_whose_one_sample_bound_exceeds_the_limit_are_no_cap() -> None:
    # 119.5 / 121 / 118 N: each passes (121 + 5 <= 130), but mean 119.5 + k s with s = 1.5 N
    # and k = t'(0.90; 2, 1.645 sqrt 3) / sqrt 3 = 5.311 is 127.5 N > 125 N. The cap moves
    # down to 300 rpm: 81 + 5.311 * 1 = 86.3 N <= 125 N.
    region = assess(_cap_rows((119.5, 121.0, 118.0)), speed_limit=125.0, operating=400.0)
    k3 = stats.nct.ppf(0.90, 2, Z95 * math.sqrt(3)) / math.sqrt(3)
    bound = region.permissible_speed
    assert bound.speed_rpm == 300.0
    assert bound.basis == "capped_at_tested_speed"
    assert bound.one_sample_bound == pytest.approx(81.0 + k3 * 1.0, rel=1e-9)
    assert bound.rejected_caps[0][0] == 400.0
    assert bound.rejected_caps[0][1] == pytest.approx(119.5 + k3 * 1.5, rel=1e-9)
    assert region.peak_fits[0].lack_of_fit.passed is False
    # At its own speed the application does not PASS: 400 rpm is above the 300 rpm cap.
    assert region.verdict == "FAIL"
    assert "above the maximum permissible speed 300 rpm" in verdict_words(region.verdict_reason, region.validation)


def test_a_tight_set_at_the_same_speed_is_a_cap_and_passes() -> None:
    # 110 / 111 / 112 N: mean 111 + 5.311 * 1 = 116.3 N <= 125 N: capped at 400 rpm, PASS.
    region = assess(_cap_rows((110.0, 111.0, 112.0)), speed_limit=125.0, operating=400.0)
    bound = region.permissible_speed
    assert (bound.speed_rpm, bound.basis) == (400.0, "capped_at_tested_speed")
    assert bound.one_sample_bound == pytest.approx(111.0 + 5.3115, abs=1e-3)
    assert bound.limit == 125.0
    assert region.verdict == "PASS"


# -- point 2 ---------------------------------------------------------------------------------
# Abdomen, L = 220 N, simple acceptance. Tested 2000 / 4000 / 7000 rpm. First impacts
# 0.032 N/rpm x (64 / 128 / 224 N, +-1 N): the line reaches 220 N at 6875 rpm. Re-impacts push
# the highest peak to 1.3x: 0.0416 N/rpm x (83.2 / 166.4 / 291.2 N): that line reaches 220 N at
# 5288 rpm, between the tested 4000 and 7000 rpm, where no tested speed bounds it. Both lines
# are exact through their means (lack of fit F = 0).
REIMPACT_ROWS = [row(s, 0.032 * s + d, 0.0416 * s + d, r + 1)
                 for s in (2000.0, 4000.0, 7000.0)
                 for r, d in enumerate((-1.0, 0.0, 1.0))]


def test_reimpacts_crossing_the_limit_between_tested_speeds_set_the_lower_speed() -> None:
    region = assess(REIMPACT_ROWS)
    x = [t.speed_rpm for t in REIMPACT_ROWS]
    first = independent_tolerance_speed(x, [t.first_impact_force for t in REIMPACT_ROWS], 220.0)
    peak = independent_tolerance_speed(x, [t.peak_force for t in REIMPACT_ROWS], 220.0)
    assert 4000.0 < peak < 5288.0 < first < 6875.0
    assert region.first_impact_speed.speed_rpm == pytest.approx(first, rel=1e-7)
    assert region.highest_peak_speed.speed_rpm == pytest.approx(peak, rel=1e-7)
    bound = region.permissible_speed
    assert bound.speed_rpm == pytest.approx(peak, rel=1e-7)
    assert (bound.basis, bound.response) == ("tolerance_bound", "highest_peak")
    assert region.response_reason.code == "highest_peak_limits"
    words = response_words(region.response_reason)
    assert "highest-peak line" in words and "re-impacts" in words


# -- point 3 ---------------------------------------------------------------------------------
def test_origin_line_never_rescues_a_general_line_that_fails_lack_of_fit() -> None:
    # Means 30 / 55 / 87 N at 1000 / 2000 / 3000 rpm, +-2 N: the line with intercept fails
    # lack of fit (p = 0.048 < 0.1, 1 df), the origin line passes (p = 0.12, its misfit spread
    # over 2 df): nested models, so no line is used and the speed is not determined.
    rows = [row(s, m + d, m + d, r + 1) for s, m in ((1000.0, 30.0), (2000.0, 55.0),
                                                     (3000.0, 87.0))
            for r, d in enumerate((-2.0, 0.0, 2.0))]
    import statsmodels.api as sm
    x = np.array([t.speed_rpm for t in rows])
    y = np.array([t.first_impact_force for t in rows])
    pure = sum(((y[x == s] - y[x == s].mean()) ** 2).sum() for s in np.unique(x))
    for exog, df_lof in ((sm.add_constant(x), 1), (x[:, None], 2)):
        sse = sm.OLS(y, exog).fit().ssr
        p = stats.f.sf(((sse - pure) / df_lof) / (pure / 6), df_lof, 6)
        assert (p < 0.1) == (df_lof == 1)  # intercept fails, origin passes
    region = assess(rows, operating=1000.0)
    assert region.fit("origin").lack_of_fit.passed is True
    assert region.fit("intercept").lack_of_fit.passed is False
    assert region.permissible_speed.status == "not determined"
    assert region.permissible_speed.basis == "not_determined"
    assert region.permissible_speed.speed_rpm is None
    assert region.verdict != "PASS"


def test_a_single_passing_trial_is_no_cap_and_the_record_stays_standard_json() -> None:
    # One trial at 400 rpm gives no standard deviation, so no one-sample bound: no cap there;
    # the cap is 300 rpm (80 / 81 / 82 N: 86.3 N <= 125 N). The skipped speed is recorded with
    # None (JSON null), never NaN.
    from iso15066_report.assessment.bounds.tested_cap import cap_at_tested_speed
    from iso15066_report.report.speed_reasons import rejected_words
    rows = [row(300.0, 30.0, p, r + 1, limit=130.0, uncertainty=5.0)
            for r, p in enumerate((80.0, 81.0, 82.0))]
    rows.append(row(400.0, 40.0, 100.0, 1, limit=130.0, uncertainty=5.0))
    cap = cap_at_tested_speed(500.0, rows, 125.0)
    assert cap.speed_rpm == 300.0 and cap.rejected_caps == ((400.0, None),)
    assert "a single trial passes" in rejected_words(cap)
    import json
    assert json.loads(json.dumps(cap.to_dict(), allow_nan=False))["rejected_caps"] == [
        [400.0, None]]
