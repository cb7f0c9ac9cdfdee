"""Issue 27 point 2: recordings that stop early never support a PASS or raise a speed.

The campaign is the sample's skull (tests/skull_campaign.py): PASS at 400 rpm, the fit's
645 rpm capped there because the 500 rpm re-impacts (0.53 s after the first onset) fail. A
recording that stops before the re-impact hid it: the red team's cut files PASSed at 645 rpm.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from skull_campaign import cut_trial, first_impact, skull_campaign  # noqa: E402

from iso15066_report.analysis.pipeline import analyze  # noqa: E402
from iso15066_report.analysis.recording_coverage import MIN_RECORD_AFTER_ONSET  # noqa: E402
from iso15066_report.logs import load_campaign_config, read_trial  # noqa: E402

AT_500 = [f"skull_and_forehead_00500rpm_r{r}" for r in (1, 2, 3)]
AT_300 = [f"skull_and_forehead_00300rpm_r{r}" for r in (1, 2, 3)]


@pytest.fixture(scope="module")
def base(tmp_path_factory):
    return analyze(skull_campaign(tmp_path_factory.mktemp("base") / "skull"))


def _kinds(analysis) -> list[str]:
    return sorted(b.kind for b in analysis.overall.blockers)


def _row(analysis, stem):
    return next(t for t in analysis.trials if t.trial_id == stem)


def test_every_clean_skull_trial_covers_the_re_impact_window(base):
    # The rule's floor: the clean trials end 0.67-0.81 s after their first onset (at least
    # MIN_RECORD_AFTER_ONSET = 0.6 s), their re-impacts start 0.53-0.69 s after it.
    assert base.overall.verdict == "PASS" and base.overall.motor_speed_rpm == 400.0
    for row in base.trials:
        assert not row.flags
        assert row.impacts[1].onset_time - row.impacts[0].onset_time < 0.7


def test_files_ending_after_the_first_impact_do_not_lift_the_skull_to_645_rpm(tmp_path, base):
    folder = skull_campaign(tmp_path / "c")
    for stem in AT_500:  # valid files that end 0.25 s after the first impact's end
        cut_trial(folder, stem, first_impact(base, stem)[1] + 0.25)
    analysis = analyze(folder)
    for stem in AT_500:
        row = _row(analysis, stem)
        # 0.06 s of contact + 0.25 s: about 0.31 s after onset, short of 0.6 s
        (flag,) = row.flags
        assert flag.kind == "recording_short" and flag.value < MIN_RECORD_AFTER_ONSET
        assert row.verdict == "NOT ASSESSED"
    # without the failing re-impacts the fit gave 645 rpm; now the 500 rpm trials support
    # nothing: two tested speeds are left, so no speed at all (and never a PASS)
    assert analysis.overall.verdict == "INCOMPLETE"
    assert _kinds(analysis) == ["recording_incomplete"] * 3 + ["speed_not_determined"]
    assert analysis.overall.motor_speed_rpm is None


def test_a_salvaged_file_cut_mid_chunk_supports_no_verdict(tmp_path, base):
    folder = skull_campaign(tmp_path / "c")
    stem = AT_500[0]  # a passing 500 rpm trial (122.8 N + 5 N <= 130 N)
    cut_trial(folder, stem, 10.0, chunk_size=16 * 1024)  # the whole trial, small chunks
    path = folder / f"{stem}.mcap"
    data = path.read_bytes()
    path.write_bytes(data[: int(0.8 * len(data))])  # the last chunks and the summary lost
    trial = read_trial(path, load_campaign_config(folder / "campaign.toml"))
    assert trial.salvaged and trial.t[-1] > first_impact(base, stem)[1]
    analysis = analyze(folder)
    row = _row(analysis, stem)
    assert "recording_salvaged" in {f.kind for f in row.flags}
    assert row.verdict == "NOT ASSESSED"
    assert "recording_incomplete" in _kinds(analysis)
    assert analysis.overall.verdict == "INCOMPLETE"


def test_trials_ending_inside_their_re_impact_cap_the_speed_like_missing_ones(tmp_path, base):
    # At 300 rpm the re-impact starts 0.69 s after the first onset: a file cut 20 ms into it
    # is long enough (>= 0.6 s) but has not measured that contact's force after 0.5 s, so the
    # trial is NOT ASSESSED. It might have failed: as a missing trial, it caps the speed below
    # 300 rpm, where no speed is tested, so no speed is given (before: the fit's 645 rpm).
    folder = skull_campaign(tmp_path / "c")
    for stem in AT_300:
        reimpact = _row(base, stem).impacts[1].onset_time
        cut_trial(folder, stem, reimpact + 0.02)
    analysis = analyze(folder)
    for stem in AT_300:
        row = _row(analysis, stem)
        assert not row.flags and row.verdict == "NOT ASSESSED"
        assert row.quasi_static.verdict == "NOT ASSESSED"
    skull = analysis.regions[0]
    assert skull.permissible_speed.speed_rpm is None and skull.permissible_speed.provisional
    assert "trials not assessed at 300 rpm" in skull.permissible_speed.note
    assert "trial_not_assessed" in _kinds(analysis)
    assert analysis.overall.verdict == "INCOMPLETE"
