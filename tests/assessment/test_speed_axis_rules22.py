"""Issue 22 points 5 and 6: the speed that was really driven, and confirmation at the operating
speed. Hand-made trial rows (the helpers of test_speed_rules22) and one sample trial read
through its real MCAP file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest


from speed_rules22_cases import assess, independent_tolerance_speed, row  # noqa: E402

from iso15066_report.report.speed_reasons import note_words, provisional_words, reasons_words
from iso15066_report.assessment.impacts.contact_speed import speed_axis_flags  # noqa: E402
from iso15066_report.report.verdict_reasons import verdict_words  # noqa: E402
from iso15066_report.report.region_flag_words import region_flag_words  # noqa: E402

SPEEDS = (2000.0, 4000.0, 6000.0)
# Abdomen, 220 N: first impact = highest peak = 0.03 N/rpm x commanded speed +- 1 N.
FORCES = [(s, 0.03 * s + d, r + 1) for s in SPEEDS for r, d in enumerate((-1.0, 0.0, 1.0))]


def test_a_five_percent_slow_encoder_lowers_the_permissible_speed_by_five_percent() -> None:
    # The same forces, once with the encoder at the commanded speed, once 5 % slow: the fit's
    # x is the lower speed, so the line is 1/0.95 steeper. OLS and the tolerance bound scale
    # with x (leverages are invariant under x -> 0.95 x), so the permissible speed is exactly
    # 0.95 x the commanded axis's; statsmodels + scipy.stats.nct on 0.95 x give the same.
    commanded = assess([row(s, f, f, r, contact_speed=s) for s, f, r in FORCES])
    slow_rows = [row(s, f, f, r, contact_speed=0.95 * s) for s, f, r in FORCES]
    slow = assess(slow_rows)
    v_cmd = commanded.permissible_speed.speed_rpm
    v_slow = slow.permissible_speed.speed_rpm
    assert v_slow == pytest.approx(0.95 * v_cmd, rel=1e-9)
    assert v_slow == pytest.approx(independent_tolerance_speed(
        [0.95 * s for s, _, _ in FORCES], [f for _, f, _ in FORCES], 220.0), rel=1e-7)
    # The faster encoder (+4 %) changes nothing: the commanded speed is the lower.
    fast = assess([row(s, f, f, r, contact_speed=1.04 * s) for s, f, r in FORCES])
    assert fast.permissible_speed.speed_rpm == pytest.approx(v_cmd, rel=1e-12)
    # A difference over 3 % is flagged, naming both speeds; 2 % is not.
    flags = speed_axis_flags(slow_rows)
    assert len(flags) == 9 and {f.code for f in flags} == {"contact_speed_differs"}
    assert flags[0].difference == pytest.approx(-0.05) and flags[0].tolerance == 0.03
    assert "-5.0 %" in region_flag_words(flags[0])
    assert "more than 3 %" in region_flag_words(flags[0])
    assert speed_axis_flags([row(2000.0, 60.0, 60.0, 1, contact_speed=1960.0)]) == ()
    # Device-only trials (no encoder): the commanded speed.
    none = assess([row(s, f, f, r) for s, f, r in FORCES])
    assert none.permissible_speed.speed_rpm == pytest.approx(v_cmd, rel=1e-12)


def test_sample_trial_contact_speed_is_measured_over_the_last_20_ms(tmp_path) -> None:
    # The sample's skull at 400 rpm: the review measured the encoder -0.5 to -3.3 %
    # from the commanded speed just before contact; 20 ms at 1 kHz are 20 samples.
    from iso15066_report.assessment.campaign.pipeline import analyze
    from campaign_subset import subset_campaign
    sample = Path(__file__).resolve().parents[2] / "sample_logs"
    folder = subset_campaign(sample, tmp_path / "c", [
        f"skull_and_forehead_{v:05d}rpm_r{r}" for v in (300, 400, 500) for r in (1, 2, 3)])
    analysis = analyze(folder)
    ratios = np.array([t.contact_speed_rpm / t.speed_rpm for t in analysis.trials])
    assert np.all((ratios > 0.96) & (ratios < 1.01))
    for t in analysis.trials:
        assert t.fit_speed_rpm == min(t.speed_rpm, t.contact_speed_rpm)


def test_confirmation_trials_must_be_at_the_operating_speed() -> None:
    # Abdomen with an operating speed of 3300 rpm and trials at 2000 / 4000 / 6000 rpm: the
    # permissible speed (about 6000 rpm) is above 3300 rpm and the 2000 rpm trials pass, but no
    # trial ran at 3300 rpm (within 3 %): not validated, CHARACTERISED, never PASS.
    rows = [row(s, f, f, r) for s, f, r in FORCES]
    region = assess(rows, operating=3300.0)
    assert region.permissible_speed.speed_rpm > 3300.0
    assert region.verdict == "CHARACTERISED"
    assert "no assessed trial at the operating speed" in verdict_words(region.verdict_reason, region.validation)
    # At 4000 rpm (its three trials pass): PASS; 4080 rpm is within 3 % of 4000: PASS too.
    assert assess(rows, operating=4000.0).verdict == "PASS"
    assert assess(rows, operating=4080.0).verdict == "PASS"


def test_a_not_assessed_confirmation_trial_blocks_pass() -> None:
    import dataclasses
    rows = [row(s, f, f, r) for s, f, r in FORCES]
    k = next(i for i, t in enumerate(rows) if t.speed_rpm == 4000.0)
    rows[k] = dataclasses.replace(rows[k], verdict="NOT ASSESSED")
    region = assess(rows, operating=4000.0)
    assert region.verdict == "CHARACTERISED"
    assert "not assessed" in verdict_words(region.verdict_reason, region.validation) and rows[k].trial_id in verdict_words(region.verdict_reason, region.validation)


def test_lack_of_fit_groups_repetitions_by_tested_speed_when_x_is_the_driven_speed() -> None:
    # Driven speeds differ a little between repetitions (an encoder 1-3 % slow), so no x is
    # repeated: without groups there is no pure error and the test cannot run, which would keep
    # every line. Grouped by the tested (commanded) speed, pure error is the residuals' scatter
    # within a group and lack of fit the groups' mean residuals; recomputed here from a
    # statsmodels OLS on the driven speeds.
    import statsmodels.api as sm
    from scipy import stats

    from iso15066_report.assessment.bounds.fit_diagnostics import lack_of_fit

    commanded = np.repeat([2000.0, 4000.0, 6000.0], 3)
    driven = commanded * np.tile([0.99, 0.98, 0.97], 3)
    force = 0.03 * driven + np.array([-1.0, 0.5, 0.5, 1.5, 1.0, 2.0, -0.5, 0.0, -1.5])
    exog = sm.add_constant(driven)
    fit = sm.OLS(force, exog).fit()
    fitted = fit.fittedvalues
    assert lack_of_fit(driven, force, fitted, n_params=2, alpha=0.1).passed is None
    lof = lack_of_fit(driven, force, fitted, n_params=2, alpha=0.1, groups=commanded)
    residual = force - fitted
    means = {c: residual[commanded == c].mean() for c in (2000.0, 4000.0, 6000.0)}
    ss_pe = sum((residual[i] - means[c]) ** 2 for i, c in enumerate(commanded))
    ss_lof = sum(3 * m ** 2 for m in means.values())
    assert ss_pe + ss_lof == pytest.approx(fit.ssr, rel=1e-12)
    f = (ss_lof / 1) / (ss_pe / 6)
    assert lof.statistic == pytest.approx(f, rel=1e-9)
    assert lof.p_value == pytest.approx(stats.f.sf(f, 1, 6), rel=1e-9)
    # With x equal within each group it is the classical test, whatever the groups say.
    classical = lack_of_fit(commanded, force, sm.OLS(force, sm.add_constant(commanded)).fit()
                            .fittedvalues, n_params=2, alpha=0.1)
    grouped = lack_of_fit(commanded, force, sm.OLS(force, sm.add_constant(commanded)).fit()
                          .fittedvalues, n_params=2, alpha=0.1, groups=commanded)
    assert grouped.statistic == pytest.approx(classical.statistic, rel=1e-12)


def _cap_rows(scale: float, driven: float | tuple[float, float, float] = 1.0):
    """test_speed_rules22's cap campaign (300 / 400 / 500 rpm, guarded 125 N, the highest-peak
    line not straight, 500 rpm failing) with commanded speeds x ``scale`` and the encoder at
    ``driven`` x the true speed (one factor per repetition, or one for all)."""
    factors = driven if isinstance(driven, tuple) else (driven,) * 3
    peaks = {300.0: (80.0, 81.0, 82.0), 400.0: (110.0, 111.0, 112.0),
             500.0: (150.0, 152.0, 151.0)}
    return [row(scale * s, 0.1 * s + d, p, r + 1, limit=130.0, uncertainty=5.0,
                contact_speed=factors[r] * s)
            for s, ps in peaks.items() for r, (p, d) in enumerate(zip(ps, (-1.0, 0.0, 1.0)))]


def test_a_cap_stands_at_the_speed_really_driven_and_relabelled_speeds_do_not_raise_it() -> None:
    # The encoder at the commanded speed: capped at the tested 400 rpm (111 + 5.311 * 1 N).
    base = assess(_cap_rows(1.0), speed_limit=125.0).permissible_speed
    assert (base.speed_rpm, base.basis, base.tested_speed_rpm) == (
        400.0, "capped_at_tested_speed", 400.0)
    # The encoder 2 / 3 / 1 % slow at every speed: the cap is the lowest speed driven at the
    # tested 400 rpm, 388 rpm, and says both.
    slow = assess(_cap_rows(1.0, (0.98, 0.97, 0.99)), speed_limit=125.0).permissible_speed
    assert slow.speed_rpm == pytest.approx(388.0, rel=1e-12) and slow.tested_speed_rpm == 400.0
    assert "capped at the tested speed 400 rpm, driven at 388 rpm" in note_words(slow)
    # Issue 27 point 9: the same trials with their commanded speeds relabelled x 1.07 (the
    # encoder still measuring the true speed): the cap stays at the speed really driven.
    relabelled = assess(_cap_rows(1.07), speed_limit=125.0).permissible_speed
    assert relabelled.tested_speed_rpm == pytest.approx(428.0)
    assert relabelled.speed_rpm == pytest.approx(base.speed_rpm, rel=1e-12)
    flags = speed_axis_flags(_cap_rows(1.07))
    assert len(flags) == 9 and all("-6.5 %" in region_flag_words(f) for f in flags)


def test_relabelled_speeds_do_not_raise_a_line_and_ten_percent_blocks_the_pass() -> None:
    # The abdomen line of FORCES with commanded speeds x 1.07 and the encoder at the true
    # speed: fitted on the driven speeds, the permissible speed is the unrelabelled one.
    true = assess([row(s, f, f, r, contact_speed=s) for s, f, r in FORCES])
    relabelled = assess([row(1.07 * s, f, f, r, contact_speed=s) for s, f, r in FORCES])
    assert relabelled.permissible_speed.speed_rpm == pytest.approx(
        true.permissible_speed.speed_rpm, rel=1e-9)
    # The operating speed is compared as it was driven: 4000 rpm commanded, driven 3800 rpm
    # (5 % slow), against the driven axis's speed.
    slow = assess([row(s, f, f, r, contact_speed=0.95 * s) for s, f, r in FORCES],
                  operating=4000.0)
    assert slow.verdict == "PASS" and "driven at 3800 rpm at contact" in verdict_words(slow.verdict_reason, slow.validation)
    # (Over 10 % apart the trial is not assessed, speed_mismatch: test_never_silent_pass.)
