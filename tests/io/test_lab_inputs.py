"""Issue 21 (and issue 27 point 3): what a lab's campaign states is never silently dropped.

- Guarded acceptance without a stated expanded uncertainty U of the force device has no guard
  band: the campaign is INCOMPLETE with "measurement uncertainty not stated" on the title page
  and the terminal; U = 0 is accepted only with the lab's reason, and the title page says so.
- An unknown campaign.toml key names the known ones with a "did you mean"; a joint name that
  is not in the recording is an error, not a silently absent signal.
- A ``[trials]`` row that contradicts the file's own record blocks the PASS, naming both values.
- ``plan`` writes into an output folder and never replaces a plan table without ``--force``.

Campaigns are the three chest trials at 2450 rpm of ``sample_logs`` (peaks 215.6 N against
280 N), copied with their ``[trials]`` rows.
"""

from __future__ import annotations

import shutil
import tomllib
from pathlib import Path

import pytest
import tomli_w

from iso15066_report.assessment.campaign.pipeline import analyze
from iso15066_report.assessment.impacts.uncertainty import (UNCERTAINTY_NOT_STATED,
                                                            uncertainty_blockers)
from iso15066_report.cli import main
from iso15066_report.errors import CampaignConfigError
from iso15066_report.io.campaign.campaign import campaign_config_from_dict
from iso15066_report.assessment.record import AnalysisSettings, DeviceInfo
from iso15066_report.report.blocker_words import blocker_words

SAMPLE = Path(__file__).resolve().parents[2] / "sample_logs"
CHEST = [f"chest_02450rpm_r{rep}" for rep in (1, 2, 3)]


def _chest(folder: Path, change=None) -> Path:
    """The three chest 2450 rpm trials with the sample's campaign.toml (``change(data)``
    edits the parsed TOML first)."""
    folder.mkdir()
    data = tomllib.loads((SAMPLE / "campaign.toml").read_text(encoding="utf-8"))
    data["trials"] = {f"{stem}.mcap": data["trials"][f"{stem}.mcap"] for stem in CHEST}
    for stem in CHEST:
        for suffix in (".mcap", ".pressure.csv"):
            shutil.copy(SAMPLE / f"{stem}{suffix}", folder / f"{stem}{suffix}")
    if change is not None:
        change(data)
    (folder / "campaign.toml").write_text(tomli_w.dumps(data), encoding="utf-8")
    return folder


# --------------------------------------------------------------------------- uncertainty


def test_guarded_acceptance_without_a_stated_uncertainty_is_never_a_pass() -> None:
    guarded = AnalysisSettings(decision_rule="guarded acceptance")
    # Not stated, or 0 without a reason: a blocker (INCOMPLETE); a positive U or 0 with the
    # lab's reason: none. Simple acceptance does not use U, so no blocker either.
    assert [b.kind for b in uncertainty_blockers(guarded, DeviceInfo())] == [
        UNCERTAINTY_NOT_STATED]
    assert uncertainty_blockers(guarded, DeviceInfo(force_uncertainty_N=0.0))
    assert uncertainty_blockers(guarded, DeviceInfo(force_uncertainty_percent=0.0))
    assert not uncertainty_blockers(guarded, DeviceInfo(force_uncertainty_N=5.0))
    assert not uncertainty_blockers(guarded, DeviceInfo(
        force_uncertainty_N=0.0, force_uncertainty_reason="calibrated within 0.1 N"))
    assert not uncertainty_blockers(AnalysisSettings(decision_rule="simple acceptance"),
                                    DeviceInfo())


def test_missing_uncertainty_is_named_on_the_title_page_and_the_terminal(tmp_path, capsys):
    folder = _chest(tmp_path / "c", lambda d: d["device"].pop("force_uncertainty_N"))
    out = tmp_path / "out"
    code = main(["analyze", str(folder), "-o", str(out), "--format", "html"])
    printed = capsys.readouterr().out
    assert code != 0  # never exit 0 (PASS) without a guard band
    assert "not a plain PASS: measurement uncertainty not stated" in printed
    html = (out / "report.html").read_text(encoding="utf-8")
    assert "measurement uncertainty not stated" in html
    assert "no guard band, the campaign cannot pass" in html  # the title page's guard band row
    analysis = analyze(folder)
    assert analysis.overall.verdict == "INCOMPLETE"
    assert UNCERTAINTY_NOT_STATED in {b.kind for b in analysis.overall.blockers}


def test_zero_uncertainty_with_a_reason_is_stated_on_the_title_page(tmp_path) -> None:
    def zero(data):
        data["device"]["force_uncertainty_N"] = 0.0
        data["device"]["force_uncertainty_reason"] = "device verified to 0.2 N, below rounding"

    folder = _chest(tmp_path / "c", zero)
    out = tmp_path / "out"
    main(["analyze", str(folder), "-o", str(out), "--format", "html", "--quiet"])
    html = (out / "report.html").read_text(encoding="utf-8")
    assert "no guard band: U = 0 stated by the lab (device verified to 0.2 N" in html
    analysis = analyze(folder)
    assert UNCERTAINTY_NOT_STATED not in {b.kind for b in analysis.overall.blockers}
    # With U = 0 the first impacts are judged as measured: 280 N - peak, no guard band.
    trial = analysis.trials[0]
    assert trial.transient.margin == pytest.approx(280.0 - trial.transient.value, abs=1e-9)


def test_zero_uncertainty_without_a_reason_blocks_and_a_reason_beside_a_nonzero_u_is_refused(
        tmp_path) -> None:
    folder = _chest(tmp_path / "c", lambda d: d["device"].update(force_uncertainty_N=0.0))
    assert UNCERTAINTY_NOT_STATED in {b.kind for b in analyze(folder).overall.blockers}
    with pytest.raises(CampaignConfigError, match="force_uncertainty_reason"):
        campaign_config_from_dict({"device": {"force_uncertainty_N": 5.0,
                                              "force_uncertainty_reason": "because"}})


# --------------------------------------------------------------------------- keys


def test_unknown_mapping_key_names_the_known_ones_with_a_did_you_mean() -> None:
    with pytest.raises(CampaignConfigError) as caught:
        campaign_config_from_dict({"mapping": {"laod_joint": "load"}})
    message = str(caught.value)
    assert "unknown key 'mapping.laod_joint'" in message
    assert "did you mean 'load_joint'?" in message and "motor_joint" in message
    with pytest.raises(CampaignConfigError, match=r"'mapping.columns.tiem' \(did you mean 'time'"):
        campaign_config_from_dict({"mapping": {"columns": {"tiem": "t"}}})


def test_a_joint_name_not_in_the_recording_rejects_the_file_naming_the_joints(tmp_path):
    folder = _chest(tmp_path / "c", lambda d: d["mapping"].update(load_joint="lod"))
    analysis = analyze(folder)
    assert not analysis.trials and len(analysis.rejected) == 3
    assert "has no joint 'lod' (joints: motor, load), named by [mapping] load_joint; did " \
           "you mean 'load'?" in analysis.rejected[0].reason


# --------------------------------------------------------------------------- contradiction


def test_trials_row_contradicting_the_files_record_blocks_the_pass_naming_both(tmp_path):
    def contradict(data):
        data["trials"]["chest_02450rpm_r2.mcap"].update(body_region="abdomen", speed_rpm=3000.0)

    analysis = analyze(_chest(tmp_path / "c", contradict))
    conflicts = [b for b in analysis.overall.blockers if b.kind == "record_conflict"]
    assert len(conflicts) == 1 and analysis.overall.verdict != "PASS"
    message = blocker_words(conflicts[0])
    assert message.startswith("chest_02450rpm_r2.mcap: ")
    assert "body region: [trials] row 'abdomen', the file's record 'chest'" in message
    assert "speed rpm: [trials] row 3000.0, the file's record 2450.0" in message
    # The trial is not assessed (a PASS check becomes NOT ASSESSED); the others are untouched.
    verdicts = {t.source_file: t.verdict for t in analysis.trials}
    assert verdicts["chest_02450rpm_r2.mcap"] == "NOT ASSESSED"
    assert verdicts["chest_02450rpm_r1.mcap"] == "PASS"


def test_trials_row_that_agrees_with_the_record_is_no_finding(tmp_path) -> None:
    analysis = analyze(_chest(tmp_path / "c"))
    assert "record_conflict" not in {b.kind for b in analysis.overall.blockers}
    assert all(not t.flags for t in analysis.trials)


# --------------------------------------------------------------------------- plan


def test_plan_writes_into_its_output_folder_and_refuses_to_overwrite(tmp_path, capsys):
    folder = _chest(tmp_path / "c")
    out = tmp_path / "next"
    assert main(["plan", str(folder), "-o", str(out)]) == 0
    table = out / "plan.csv"
    first = table.read_text(encoding="utf-8")
    assert first.startswith("region,") or "speed_rpm" in first.splitlines()[0]
    table.write_text("kept\n", encoding="utf-8")
    assert main(["plan", str(folder), "-o", str(out)]) == 2  # refused: exists, no --force
    assert "pass --force to replace it" in capsys.readouterr().err
    assert table.read_text(encoding="utf-8") == "kept\n"  # untouched
    assert main(["plan", str(folder), "-o", str(out), "--force"]) == 0
    assert table.read_text(encoding="utf-8") == first
