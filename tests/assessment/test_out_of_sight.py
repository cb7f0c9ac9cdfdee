"""Issue 27 points 5 and 6: a region the application names without a trial, and failing trials
moved out of sight, never end in a PASS.

Every campaign is the sample's chest (tests/chest_campaign.py: PASS at 2450 rpm, capped at that
tested speed on its three trials; two of the three 3500 rpm trials fail on their first impact),
with one mutation.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest


from chest_campaign import FAILING, chest_campaign, drop_rows, edit_config  # noqa: E402

from iso15066_report.assessment.campaign.pipeline import analyze  # noqa: E402
from iso15066_report.errors import CampaignConfigError  # noqa: E402
from iso15066_report.io import load_campaign_config  # noqa: E402
from iso15066_report.io.campaign.discover import skipped_files  # noqa: E402
from iso15066_report.report.terminal import exit_code  # noqa: E402
from iso15066_report.report.blocker_words import blocker_words


def _kinds(analysis) -> set[str]:
    return {b.kind for b in analysis.overall.blockers}


@pytest.fixture(scope="module")
def base(tmp_path_factory):
    return analyze(chest_campaign(tmp_path_factory.mktemp("base") / "chest"))


def test_the_chest_alone_passes_at_2450_rpm_so_each_mutation_is_the_only_reason(base):
    # 2450 rpm: the highest-peak line fails lack of fit, so the speed stands on the tested
    # speeds below the first-impact line's 3408 rpm where every trial passes (README)
    assert base.overall.verdict == "PASS" and base.overall.motor_speed_rpm == 2450.0
    assert base.overall.blockers == () and base.skipped == ()


# --------------------------------------------------------------------------- point 5


def test_an_application_region_without_a_trial_is_incomplete(tmp_path):
    folder = chest_campaign(tmp_path / "c")
    edit_config(folder, lambda c: c["application"]["regions"].update(
        {"face": {"operating_speed_rpm": 400.0}}))
    analysis = analyze(folder)
    # the face's contact is not validated by any trial: not a PASS on the chest's alone
    assert analysis.overall.verdict == "INCOMPLETE"
    assert _kinds(analysis) == {"application_region_not_assessed"}
    assert "Face" in blocker_words(analysis.overall.blockers[0])
    assert exit_code(analysis) == 4


@pytest.mark.parametrize("second", ["abdomen", "Abdomen ", "ABDOMEN"])
def test_one_region_given_twice_in_other_letters_is_an_error(tmp_path, second):
    # "Abdomen" and "abdomen" are one region: the last one would win, so the verdict would
    # depend on the order of the file's tables
    folder = chest_campaign(tmp_path / "c")
    edit_config(folder, lambda c: c["application"]["regions"].update(
        {"Abdomen": {"operating_speed_rpm": 4000.0}, second: {"operating_speed_rpm": 7500.0}}))
    with pytest.raises(CampaignConfigError, match=r"'abdomen' given twice \('Abdomen' and"):
        load_campaign_config(folder / "campaign.toml")


# --------------------------------------------------------------------------- point 6


def test_failing_trials_moved_to_a_subfolder_block_the_pass(tmp_path, base):
    folder = chest_campaign(tmp_path / "c")
    (folder / "old").mkdir()
    for stem in FAILING:
        for path in folder.glob(f"{stem}.*"):
            path.rename(folder / "old" / path.name)
    drop_rows(folder, FAILING)
    analysis = analyze(folder)
    # The speed is not raised: it stands on the 2450 rpm trials, as the base's does (the lone
    # 3500 rpm trial left lies above it and limits nothing).
    region = analysis.regions[0]
    assert region.permissible_speed.speed_rpm == base.regions[0].permissible_speed.speed_rpm
    assert region.permissible_speed.basis == "capped_at_tested_speed"
    # Yet failing evidence is out of sight: never a PASS, the files are named.
    assert analysis.overall.verdict == "INCOMPLETE"
    assert _kinds(analysis) == {"unread_look_alike"}
    look = next(blocker_words(b) for b in analysis.overall.blockers if b.kind == "unread_look_alike")
    for stem in FAILING:
        assert f"old/{stem}.mcap" in look


def test_failing_trials_deleted_above_the_speed_change_nothing(tmp_path, base):
    folder = chest_campaign(tmp_path / "c")
    for stem in FAILING:
        for path in folder.glob(f"{stem}.*"):
            path.unlink()
    drop_rows(folder, FAILING)
    analysis = analyze(folder)
    # Nothing is out of sight, and the one 3500 rpm repetition left is above the permissible
    # speed: the result is the base's, 2450 rpm on the three 2450 rpm repetitions with the
    # same one-sample bound (the failures deleted raised nothing).
    assert analysis.overall.verdict == base.overall.verdict == "PASS"
    assert analysis.overall.motor_speed_rpm == base.overall.motor_speed_rpm == 2450.0
    assert analysis.regions[0].permissible_speed.one_sample_bound == pytest.approx(
        base.regions[0].permissible_speed.one_sample_bound, rel=1e-12)


def test_a_speed_the_result_stands_on_with_two_repetitions_blocks_the_pass(tmp_path):
    # A 2450 rpm repetition deleted: the two left still give a one-sample bound under the
    # limit (k = 13.09 for n = 2: 215.6, 211.3 N -> 253.3 N <= 275 N), so the speed stands on
    # them, and a speed the result stands on needs 3 repetitions (issue 27 point 6)
    folder = chest_campaign(tmp_path / "c")
    gone = ("chest_02450rpm_r2",)
    for path in folder.glob(f"{gone[0]}.*"):
        path.unlink()
    drop_rows(folder, gone)
    analysis = analyze(folder)
    region = analysis.regions[0]
    assert region.permissible_speed.speed_rpm == 2450.0
    assert region.permissible_speed.one_sample_bound == pytest.approx(253.25, abs=0.01)
    assert _kinds(analysis) == {"few_repetitions"}
    assert analysis.overall.verdict == "INCOMPLETE"
    few = next(blocker_words(b) for b in analysis.overall.blockers if b.kind == "few_repetitions")
    assert "2450 rpm (2)" in few


@pytest.mark.parametrize(("rename", "reason"), [
    (lambda p: p.with_name(p.stem + ".MCAP"), "is not '.mcap'"),
    (lambda p: p.with_name("." + p.name), "hidden file"),
])
def test_renamed_or_hidden_trials_are_look_alikes(tmp_path, rename, reason):
    # the look-alike rule alone (the analysis above shows it blocks): a renamed copy of a
    # failing trial is named with its reason, and its pressure map lost its trial too
    folder = chest_campaign(tmp_path / "c")
    trial = folder / f"{FAILING[0]}.mcap"
    trial.rename(rename(trial))
    found = {f.path: f.reason for f in skipped_files(folder)}
    assert any(reason in why for why in found.values())
    assert found[f"{FAILING[0]}.pressure.csv"].startswith("a pressure map without its trial")


def test_a_report_folder_inside_the_campaign_is_not_a_look_alike(tmp_path, base):
    # The package's own impacts.csv / regions.csv (listed with their SHA-256 in the manifest
    # beside them) are no trials; the same names without a matching manifest entry are.
    from iso15066_report.report.outputs import write_outputs

    folder = chest_campaign(tmp_path / "c")
    write_outputs(base, folder / "report", formats=("html",), force=True)
    assert skipped_files(folder) == []
    (folder / "report" / "impacts.csv").write_text("t,force\n0,1\n", encoding="utf-8")
    assert [f.path for f in skipped_files(folder)] == ["report/impacts.csv"]
    shutil.rmtree(folder / "report")
