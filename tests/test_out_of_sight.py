"""Issue 27 points 5 and 6: a region the application names without a trial, and failing trials
moved out of sight, never end in a PASS.

Every campaign is the sample's skull (tests/skull_campaign.py: PASS at 400 rpm, capped there
because two of the three 500 rpm trials fail on their re-impact), with one mutation.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from skull_campaign import FAILING, drop_rows, edit_config, skull_campaign  # noqa: E402

from iso15066_report.analysis.pipeline import analyze  # noqa: E402
from iso15066_report.errors import CampaignConfigError  # noqa: E402
from iso15066_report.logs import load_campaign_config  # noqa: E402
from iso15066_report.logs.discover import skipped_files  # noqa: E402
from iso15066_report.report.terminal import exit_code  # noqa: E402


def _kinds(analysis) -> set[str]:
    return {b.kind for b in analysis.overall.blockers}


@pytest.fixture(scope="module")
def base(tmp_path_factory):
    return analyze(skull_campaign(tmp_path_factory.mktemp("base") / "skull"))


def test_the_skull_alone_passes_at_400_rpm_so_each_mutation_is_the_only_reason(base):
    # 400 rpm: the highest tested speed below 500 rpm, where r2 and r3 fail (README)
    assert base.overall.verdict == "PASS" and base.overall.motor_speed_rpm == 400.0
    assert base.overall.blockers == () and base.skipped == ()


# --------------------------------------------------------------------------- point 5


def test_an_application_region_without_a_trial_is_incomplete(tmp_path):
    folder = skull_campaign(tmp_path / "c")
    edit_config(folder, lambda c: c["application"]["regions"].update(
        {"face": {"operating_speed_rpm": 400.0}}))
    analysis = analyze(folder)
    # the face's contact is not validated by any trial: not a PASS on the skull's alone
    assert analysis.overall.verdict == "INCOMPLETE"
    assert _kinds(analysis) == {"application_region_not_assessed"}
    assert "Face" in analysis.overall.blockers[0].message
    assert exit_code(analysis) == 4


@pytest.mark.parametrize("second", ["chest", "Chest ", "CHEST"])
def test_one_region_given_twice_in_other_letters_is_an_error(tmp_path, second):
    # "Chest" and "chest" are one region: the last one would win, so the verdict would depend
    # on the order of the file's tables
    folder = skull_campaign(tmp_path / "c")
    edit_config(folder, lambda c: c["application"]["regions"].update(
        {"Chest": {"operating_speed_rpm": 2450.0}, second: {"operating_speed_rpm": 4550.0}}))
    with pytest.raises(CampaignConfigError, match=r"'chest' given twice \('Chest' and"):
        load_campaign_config(folder / "campaign.toml")


# --------------------------------------------------------------------------- point 6


def test_failing_trials_moved_to_a_subfolder_block_the_pass(tmp_path):
    folder = skull_campaign(tmp_path / "c")
    (folder / "old").mkdir()
    for stem in FAILING:
        for path in folder.glob(f"{stem}.*"):
            path.rename(folder / "old" / path.name)
    drop_rows(folder, FAILING)
    analysis = analyze(folder)
    # Without them the cap goes (500 rpm passes on r1 alone) and the fit's bound stands,
    # far above 400 rpm: the 641-645 rpm.
    region = analysis.regions[0]
    assert region.permissible_speed.speed_rpm > 600.0
    assert analysis.overall.verdict == "INCOMPLETE"
    # both the files out of sight and the single repetition left at 500 rpm say so
    assert _kinds(analysis) == {"unread_look_alike", "few_repetitions"}
    look = next(b.message for b in analysis.overall.blockers if b.kind == "unread_look_alike")
    for stem in FAILING:
        assert f"old/{stem}.mcap" in look
    few = next(b.message for b in analysis.overall.blockers if b.kind == "few_repetitions")
    assert "500 rpm (1)" in few


def test_failing_trials_deleted_leave_one_repetition_which_blocks_the_pass(tmp_path):
    folder = skull_campaign(tmp_path / "c")
    for stem in FAILING:
        for path in folder.glob(f"{stem}.*"):
            path.unlink()
    drop_rows(folder, FAILING)
    analysis = analyze(folder)
    # nothing is out of sight: only the count (1 < 3 at a speed below the 645 rpm) says it
    assert _kinds(analysis) == {"few_repetitions"}
    assert analysis.overall.verdict == "INCOMPLETE"


@pytest.mark.parametrize(("rename", "reason"), [
    (lambda p: p.with_name(p.stem + ".MCAP"), "is not '.mcap'"),
    (lambda p: p.with_name("." + p.name), "hidden file"),
])
def test_renamed_or_hidden_trials_are_look_alikes(tmp_path, rename, reason):
    # the look-alike rule alone (the analysis above shows it blocks): a renamed copy of a
    # failing trial is named with its reason, and its pressure map lost its trial too
    folder = skull_campaign(tmp_path / "c")
    trial = folder / f"{FAILING[0]}.mcap"
    trial.rename(rename(trial))
    found = {f.path: f.reason for f in skipped_files(folder)}
    assert any(reason in why for why in found.values())
    assert found[f"{FAILING[0]}.pressure.csv"].startswith("a pressure map without its trial")


def test_a_report_folder_inside_the_campaign_is_not_a_look_alike(tmp_path, base):
    # The package's own impacts.csv / regions.csv (listed with their SHA-256 in the manifest
    # beside them) are no trials; the same names without a matching manifest entry are.
    from iso15066_report.report.outputs import write_outputs

    folder = skull_campaign(tmp_path / "c")
    write_outputs(base, folder / "report", formats=("html",), force=True)
    assert skipped_files(folder) == []
    (folder / "report" / "impacts.csv").write_text("t,force\n0,1\n", encoding="utf-8")
    assert [f.path for f in skipped_files(folder)] == ["report/impacts.csv"]
    shutil.rmtree(folder / "report")
