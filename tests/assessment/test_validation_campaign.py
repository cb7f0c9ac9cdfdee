"""Issue 21: a validation campaign, each contact point measured 3 times at its operating speed.

The six files of the sample's chest at 2450 rpm (three MCAP trials and their pressure maps;
peaks 215.6, 209.8 and 211.3 N against the 280 N transient limit, U = 5 N) with the
application's operating speed 2450 rpm: every repetition passes, so PASS, exit 0, with the
tolerance-bound margin shown. The rules themselves are checked on hand-made rows.
"""

from __future__ import annotations

import shutil
import tomllib
from pathlib import Path

import numpy as np
import pytest
import tomli_w


from iso15066_report.assessment.impacts import limit_checks  # noqa: E402
from iso15066_report.assessment.campaign.pipeline import analyze  # noqa: E402
from iso15066_report.assessment.verdicts.validation import validation_result  # noqa: E402
from iso15066_report.cli import main  # noqa: E402
from iso15066_report.assessment.record import TrialResult  # noqa: E402
from iso15066_report.report.region_reasons import campaign_kind_words  # noqa: E402
from iso15066_report.core.standard.iso import body_region  # noqa: E402
from iso15066_report.report.verdict_reasons import validation_words, verdict_words  # noqa: E402

SAMPLE = Path(__file__).resolve().parents[2] / "sample_logs"
K_3 = 5.311  # one-sided 95 % / 90 % one-sample tolerance factor, n = 3 (NIST 7.2.6.3)


def sample_subset(folder: Path, stems: list[str], change=None) -> Path:
    folder.mkdir()
    data = tomllib.loads((SAMPLE / "campaign.toml").read_text(encoding="utf-8"))
    data["trials"] = {f"{s}.mcap": data["trials"][f"{s}.mcap"] for s in stems}
    # the application names only the regions these trials test: a region it names without an
    # assessed trial is INCOMPLETE (issue 27 point 5), which is not what these tests are about
    tested = {row["body_region"] for row in data["trials"].values()}
    regions = data["application"]["regions"]
    data["application"]["regions"] = {k: v for k, v in regions.items() if k in tested}
    for stem in stems:
        for suffix in (".mcap", ".pressure.csv"):
            shutil.copy(SAMPLE / f"{stem}{suffix}", folder / f"{stem}{suffix}")
    if change is not None:
        change(data)
    (folder / "campaign.toml").write_text(tomli_w.dumps(data), encoding="utf-8")
    return folder


CHEST = [f"chest_02450rpm_r{rep}" for rep in (1, 2, 3)]


def test_six_file_chest_validation_passes_with_the_tolerance_bound_margin(tmp_path, capsys):
    folder = sample_subset(tmp_path / "c", CHEST)
    out = tmp_path / "out"
    code = main(["analyze", str(folder), "-o", str(out), "--format", "html"])
    printed = capsys.readouterr().out
    assert code == 0
    analysis = analyze(folder)
    chest = analysis.region("chest")
    assert analysis.overall.verdict == "PASS" and chest.verdict == "PASS"
    assert chest.campaign_kind == "validation" and analysis.overall.blockers == ()
    found = chest.validation
    peaks = np.array([215.6, 209.8, 211.3])  # the three repetitions' highest peaks [N]
    assert found.highest_peaks == pytest.approx(tuple(peaks), abs=0.05)
    assert found.factor == pytest.approx(K_3, abs=5e-4)
    bound = np.mean(found.highest_peaks) + found.factor * np.std(found.highest_peaks, ddof=1)
    assert found.bound == pytest.approx(bound, rel=1e-12)
    assert found.bound == pytest.approx(228.2, abs=0.1)  # 212.2 + 5.311 x 3.01 N
    assert found.limit == pytest.approx(280.0 - 5.0)  # guarded: L - U
    assert found.margin == pytest.approx(275.0 - found.bound, rel=1e-12)
    assert not found.small_margin
    # shown on the terminal and the title page; no plan of a speed sweep up to 4600 rpm
    assert "Validation, Chest: validated at the operating speed 2450 rpm: all 3 repetitions " \
           "pass" in printed
    assert "tolerance bound of the highest peaks (95 % of contacts, 90 % confidence) 228.2 N, " \
           "46.8 N below 275.0 N" in printed
    html = (out / "report.html").read_text(encoding="utf-8")
    assert "46.8 N below 275.0 N" in html
    assert "the practice of the measuring labs" in html  # the Method section's rule
    assert analysis.plan.regions[0].status == "validation" and not analysis.plan.regions[0].points


def test_two_repetitions_at_the_operating_speed_are_incomplete(tmp_path) -> None:
    analysis = analyze(sample_subset(tmp_path / "c", CHEST[:2]))
    chest = analysis.region("chest")
    assert chest.verdict == "INCOMPLETE" and analysis.overall.verdict == "INCOMPLETE"
    assert "needs at least 3 assessed repetitions, 2 given" in verdict_words(chest.verdict_reason, chest.validation)
    assert "validation_repetitions" in {b.kind for b in analysis.overall.blockers}
    plan = analysis.plan.regions[0]
    assert [(p.speed_rpm, p.repetitions) for p in plan.points] == [(2450.0, 1)]


def test_a_mixed_campaign_says_which_kind_each_region_is(tmp_path, capsys) -> None:
    """Chest validated (3 x 2450 rpm, its operating speed), abdomen characterised (4000, 5700
    and 7500 rpm x 3 at the operating speed 4000 rpm): two kinds, each with its reason."""
    stems = CHEST + [f"abdomen_{s:05d}rpm_r{r}" for s in (4000, 5700, 7500) for r in (1, 2, 3)]
    analysis = analyze(sample_subset(tmp_path / "c", stems))
    chest, abdomen = analysis.region("chest"), analysis.region("abdomen")
    assert chest.campaign_kind == "validation" and chest.verdict == "PASS"
    assert abdomen.campaign_kind == "characterisation" and abdomen.validation is None
    assert (abdomen.campaign_kind_reason.code, abdomen.campaign_kind_reason.speeds) == (
        "speed_sweep", 3)
    assert "a speed sweep (3 speeds tested)" in campaign_kind_words(abdomen.campaign_kind_reason)
    assert (chest.campaign_kind_reason.code, chest.campaign_kind_reason.repetitions) == (
        "validation", 3)
    assert "every trial at the operating speed 2450 rpm (3 repetitions)" in \
        campaign_kind_words(chest.campaign_kind_reason)
    # the maximum permissible speed stands on the characterised region alone
    assert analysis.overall.limiting_region == "abdomen"
    assert analysis.overall.motor_speed_rpm == abdomen.permissible_speed.speed_rpm


def _row(peak: float, rep: int, speed: float = 2450.0) -> TrialResult:
    region = body_region("chest")
    limit = region.transient_force_limit
    check = limit_checks.force_check(limit_checks.TRANSIENT_FORCE, peak, limit, uncertainty=5.0,
                                     rule="guarded acceptance")
    quasi = limit_checks.force_check(limit_checks.QUASI_STATIC_FORCE, None,
                                     region.quasi_static_force_limit)
    return TrialResult(
        trial_id=f"chest_{rep}", source_file=f"chest_{rep}.mcap", sha256="",
        body_region="chest", speed_rpm=speed, repetition=rep, online_observer="none",
        start_time_ns=None, clock_offset=None, sample_rate=1000.0, device_sample_rate=2000.0,
        noise_std=0.1, peak_force=peak, quasi_static_force=None, transient=check,
        quasi_static=quasi, pressures=(), margin=check.margin,
        margin_percent=check.margin_percent, verdict=check.verdict, impacts=(),
        first_impact_force=peak)


def test_passing_repetitions_with_a_wide_spread_pass_with_a_small_margin_flag() -> None:
    # 250, 270, 260 N each + U = 5 N <= 280 N: each passes. Mean 260, s = 10 N, bound
    # 260 + 5.311 x 10 = 313.1 N > 275 N: the margin is negative, the flag set.
    rows = [_row(250.0, 1), _row(270.0, 2), _row(260.0, 3)]
    each = validation_result(rows, 2450.0, 275.0)
    assert each.verdict == "PASS" and each.small_margin
    assert each.bound == pytest.approx(260.0 + each.factor * 10.0, rel=1e-12)
    assert each.margin == pytest.approx(275.0 - each.bound, rel=1e-12) and each.margin < 0
    assert "passes, small margin: run more repetitions" in validation_words(each)
    # Under the tolerance-bound rule the bound decides: not shown to conform, FAIL.
    bounded = validation_result(rows, 2450.0, 275.0, rule="tolerance bound")
    assert bounded.verdict == "FAIL" and "the tolerance bound decides" in validation_words(bounded)
    # With a tight spread (s = 1 N) both rules pass: 260 + 5.311 = 265.3 N <= 275 N.
    tight = [_row(259.0, 1), _row(261.0, 2), _row(260.0, 3)]
    assert validation_result(tight, 2450.0, 275.0, rule="tolerance bound").verdict == "PASS"


def test_one_failing_repetition_fails_the_validation() -> None:
    # 276 N + U = 5 N > 280 N: "not proven", counted as FAIL under guarded acceptance.
    rows = [_row(250.0, 1), _row(276.0, 2), _row(255.0, 3)]
    found = validation_result(rows, 2450.0, 275.0)
    assert found.verdict == "FAIL" and "1 of 3 repetitions" in validation_words(found)
    assert "worst: chest_2" in validation_words(found)
    assert (found.reason.code, found.reason.failing, found.reason.worst) == (
        "repetitions_fail", 1, "chest_2")
    # the words schema 10 wrote before the code (the same numbers: bound and margin of the result)
    assert validation_words(found) == (
        "1 of 3 repetitions at the operating speed 2450 rpm exceed a limit (worst: chest_2); "
        f"tolerance bound of the highest peaks (95 % of contacts, 90 % confidence) "
        f"{found.bound:.1f} N, {abs(found.margin):.1f} N above 275.0 N")
