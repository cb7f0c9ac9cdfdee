"""Issue 27 point 2: recordings that stop early never support a PASS or raise a speed.

The campaign is the sample's chest (tests/chest_campaign.py): PASS at 2450 rpm, capped there
on the 2450 rpm trials, whose re-impacts (0.47 s after the first onset, 209.8-215.6 N) are their
highest peaks. A recording that stops before a re-impact hides it: the red team's cut files
(then on the skull) PASSed with the re-impacts out of sight.
"""

from __future__ import annotations

from pathlib import Path

import pytest


from chest_campaign import (chest_campaign, cut_trial, first_impact,  # noqa: E402
                            region_campaign)

from iso15066_report.report.speed_reasons import note_words, provisional_words, reasons_words
from iso15066_report.assessment.campaign.pipeline import analyze  # noqa: E402
from iso15066_report.assessment.bounds.recording_coverage import MIN_RECORD_AFTER_ONSET  # noqa: E402
from iso15066_report.io import load_campaign_config, read_trial  # noqa: E402
from iso15066_report.report.verdict_reasons import verdict_words  # noqa: E402

AT_2450 = [f"chest_02450rpm_r{r}" for r in (1, 2, 3)]
ABDOMEN_AT_4000 = [f"abdomen_04000rpm_r{r}" for r in (1, 2, 3)]


@pytest.fixture(scope="module")
def base(tmp_path_factory):
    return analyze(chest_campaign(tmp_path_factory.mktemp("base") / "chest"))


def _kinds(analysis) -> list[str]:
    return sorted(b.kind for b in analysis.overall.blockers)


def _row(analysis, stem):
    return next(t for t in analysis.trials if t.trial_id == stem)


def test_every_clean_chest_trial_covers_the_re_impact_window(base):
    # The rule's floor: no clean trial ends within MIN_RECORD_AFTER_ONSET = 0.6 s of its
    # first onset; every one records a re-impact, 0.46-0.79 s after it.
    assert base.overall.verdict == "PASS" and base.overall.motor_speed_rpm == 2450.0
    for row in base.trials:
        assert not row.flags
        assert 0.45 < row.impacts[1].onset_time - row.impacts[0].onset_time < 0.8
    # the 2450 rpm re-impacts are the highest peaks the cap stands on
    for stem in AT_2450:
        row = _row(base, stem)
        assert row.peak_force == row.impacts[1].peak_force > row.first_impact_force


def test_files_ending_after_the_first_impact_do_not_support_the_pass(tmp_path, base):
    folder = chest_campaign(tmp_path / "c")
    for stem in AT_2450:  # valid files that end 0.25 s after the first impact's end
        cut_trial(folder, stem, first_impact(base, stem)[1] + 0.25)
    analysis = analyze(folder)
    for stem in AT_2450:
        row = _row(analysis, stem)
        # about 0.06 s of contact + 0.25 s: some 0.31 s after onset, short of 0.6 s
        (flag,) = row.flags
        assert flag.kind == "recording_short" and flag.value < MIN_RECORD_AFTER_ONSET
        assert row.verdict == "NOT ASSESSED"
    # the cut hid the re-impacts, the highest peaks of the speed's trials; now the 2450 rpm
    # trials support nothing (their passing pressure checks are not assessed either): two
    # tested speeds are left for a line, and they cap the speed below 2450 rpm, where nothing
    # is tested: no speed at all (and never a PASS)
    assert analysis.overall.verdict == "INCOMPLETE"
    assert _kinds(analysis) == (["pressure_not_assessed"] + ["recording_incomplete"] * 3
                                + ["speed_not_determined"])
    assert analysis.overall.motor_speed_rpm is None


def test_a_salvaged_file_cut_mid_chunk_supports_no_verdict(tmp_path, base):
    folder = chest_campaign(tmp_path / "c")
    stem = AT_2450[0]  # a passing trial at the operating speed (215.6 N + 5 N <= 280 N)
    cut_trial(folder, stem, 10.0, chunk_size=16 * 1024)  # the whole trial, small chunks
    path = folder / f"{stem}.mcap"
    data = path.read_bytes()
    # the last chunks and the summary lost (at 0.8 of its bytes the intact part holds no
    # complete impact and the file is rejected instead)
    path.write_bytes(data[: int(0.85 * len(data))])
    trial = read_trial(path, load_campaign_config(folder / "campaign.toml"))
    assert trial.salvaged and trial.t[-1] > first_impact(base, stem)[1]
    analysis = analyze(folder)
    row = _row(analysis, stem)
    assert "recording_salvaged" in {f.kind for f in row.flags}
    assert row.verdict == "NOT ASSESSED"
    assert "recording_incomplete" in _kinds(analysis)
    assert analysis.overall.verdict == "INCOMPLETE"


def test_trials_ending_inside_their_re_impact_cap_the_speed_like_missing_ones(tmp_path):
    # The chest's re-impacts start 0.47 s after the first onset, so a file cut inside one is
    # short (above). The abdomen's start 0.78 s after it (4000 rpm): a file cut 20 ms into it
    # is long enough (>= 0.6 s) but has not measured that contact's force after 0.5 s, so the
    # trial is NOT ASSESSED. It might have failed: as a missing trial, it caps the speed below
    # 4000 rpm, where no speed is tested, so no speed is given (before: the fit's 5223 rpm and a
    # PASS at 4000 rpm on trials that were not assessed).
    base = analyze(region_campaign(tmp_path / "b", "abdomen"))
    assert base.overall.verdict == "PASS"
    assert round(base.overall.motor_speed_rpm) == 5220  # on the speed really driven (5223 on the commanded axis: issue 22 point 5)
    folder = region_campaign(tmp_path / "c", "abdomen")
    for stem in ABDOMEN_AT_4000:
        reimpact = _row(base, stem).impacts[1].onset_time
        assert reimpact - _row(base, stem).impacts[0].onset_time > MIN_RECORD_AFTER_ONSET + 0.1
        cut_trial(folder, stem, reimpact + 0.02)
    analysis = analyze(folder)
    for stem in ABDOMEN_AT_4000:
        row = _row(analysis, stem)
        assert not row.flags and row.verdict == "NOT ASSESSED"
        assert row.quasi_static.verdict == "NOT ASSESSED"
    abdomen = analysis.regions[0]
    assert abdomen.permissible_speed.speed_rpm is None and abdomen.permissible_speed.provisional
    assert "trials not assessed at 4000 rpm" in note_words(abdomen.permissible_speed)
    # the operating speed's confirmation trials might have failed: neither PASS nor FAIL
    assert abdomen.verdict == "CHARACTERISED"
    assert "not assessed" in verdict_words(abdomen.verdict_reason, abdomen.validation)
    assert "trial_not_assessed" in _kinds(analysis)
    assert analysis.overall.verdict == "INCOMPLETE"
