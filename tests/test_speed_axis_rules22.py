"""Issue 22 points 5 and 6: the speed that was really driven, and confirmation at the operating
speed. Hand-made trial rows (the helpers of test_speed_rules22) and one sample trial read
through its real MCAP file."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from test_speed_rules22 import assess, independent_tolerance_speed, row  # noqa: E402

from iso15066_report.analysis.contact_speed import speed_axis_flags  # noqa: E402

SPEEDS = (2000.0, 4000.0, 6000.0)
# Abdomen, 220 N: first impact = highest peak = 0.03 N/rpm x commanded speed +- 1 N.
FORCES = [(s, 0.03 * s + d, r + 1) for s in SPEEDS for r, d in enumerate((-1.0, 0.0, 1.0))]


@pytest.mark.skip(reason="issue 22 point 5: fitting on the lower speed is not switched on yet "
                         "(TrialResult.fit_speed_rpm exists; compliance fits commanded speed)")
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
    assert len(flags) == 9 and "-5.0 %" in flags[0] and "more than 3 %" in flags[0]
    assert speed_axis_flags([row(2000.0, 60.0, 60.0, 1, contact_speed=1960.0)]) == ()
    # Device-only trials (no encoder): the commanded speed.
    none = assess([row(s, f, f, r) for s, f, r in FORCES])
    assert none.permissible_speed.speed_rpm == pytest.approx(v_cmd, rel=1e-12)


def test_sample_trial_contact_speed_is_measured_over_the_last_20_ms(tmp_path) -> None:
    # The sample's skull at 400 rpm: the review measured the encoder -0.5 to -3.3 %
    # from the commanded speed just before contact; 20 ms at 1 kHz are 20 samples.
    from iso15066_report.analysis.pipeline import analyze
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from campaign_subset import subset_campaign
    sample = Path(__file__).resolve().parent.parent / "sample_logs"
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
    assert "no assessed trial at the operating speed" in region.verdict_reason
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
    assert "not assessed" in region.verdict_reason and rows[k].trial_id in region.verdict_reason
