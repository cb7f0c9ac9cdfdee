"""Issue 21: the unit of a verdict is a contact point (``[application.contact_points.NAME]``).

Two chest contact points of one application at different speeds, made from the sample's chest
trials: "sternum" (Table A.2 location 8) at 2450 rpm, three repetitions with peaks 215.6,
209.8 and 211.3 N, and "pectoral" (location 9) at 3500 rpm, three repetitions with 277.5,
273.3 and 276.2 N. Against 280 N with U = 5 N the first passes and the second fails (277.5 +
5 > 280 N): two verdicts, the campaign FAILs (exit 1).
"""

from __future__ import annotations

import shutil
import tomllib
from pathlib import Path

import pytest
import tomli_w

from iso15066_report.assessment.campaign.pipeline import analyze
from iso15066_report.cli import main
from iso15066_report.errors import CampaignConfigError
from iso15066_report.io.campaign.campaign import campaign_config_from_dict
from iso15066_report.report.verdict_reasons import verdict_words  # noqa: E402

SAMPLE = Path(__file__).resolve().parents[2] / "sample_logs"
POINTS = {"sternum": ("chest_02450rpm", 8, 2450.0), "pectoral": ("chest_03500rpm", 9, 3500.0)}


def _campaign(folder: Path, name_rows: bool = True) -> Path:
    folder.mkdir()
    data = tomllib.loads((SAMPLE / "campaign.toml").read_text(encoding="utf-8"))
    rows = {}
    for point, (stem, _, _) in POINTS.items():
        for rep in (1, 2, 3):
            name = f"{stem}_r{rep}"
            for suffix in (".mcap", ".pressure.csv"):
                shutil.copy(SAMPLE / f"{name}{suffix}", folder / f"{name}{suffix}")
            rows[f"{name}.mcap"] = dict(data["trials"][f"{name}.mcap"],
                                        **({"contact_point": point} if name_rows else {}))
    data["trials"] = rows
    data["application"] = {
        "description": "two chest contacts of one cell",
        "contact_points": {point: {"body_region": "chest", "location": location,
                                   "operating_speed_rpm": speed,
                                   "direction": "horizontal, towards the operator"}
                           for point, (_, location, speed) in POINTS.items()}}
    (folder / "campaign.toml").write_text(tomli_w.dumps(data), encoding="utf-8")
    return folder


def test_two_chest_contact_points_at_different_speeds_give_two_verdicts(tmp_path, capsys):
    folder = _campaign(tmp_path / "c")
    code = main(["analyze", str(folder), "-o", str(tmp_path / "out"), "--format", "html"])
    printed = capsys.readouterr().out
    analysis = analyze(folder)
    chest = {r.contact_point: r for r in analysis.regions}
    assert set(chest) == {"sternum", "pectoral"}
    sternum, pectoral = chest["sternum"], chest["pectoral"]
    assert sternum.name == "Chest, contact point sternum" and sternum.key == "chest"
    assert (sternum.operating_speed_rpm, pectoral.operating_speed_rpm) == (2450.0, 3500.0)
    assert sternum.campaign_kind == pectoral.campaign_kind == "validation"
    assert sternum.verdict == "PASS" and pectoral.verdict == "FAIL"
    assert "2 of 3 repetitions at the operating speed 3500 rpm exceed a limit" in \
        verdict_words(pectoral.verdict_reason, pectoral.validation)
    # each trial is judged at its contact point's Table A.2 location
    assert {t.location for t in analysis.trials if t.contact_point == "sternum"} == {8}
    assert {t.location for t in analysis.trials if t.contact_point == "pectoral"} == {9}
    assert analysis.overall.verdict == "FAIL" and code == 1
    assert "Validation, Chest, contact point sternum: validated" in printed
    assert "Validation, Chest, contact point pectoral: 2 of 3 repetitions" in printed
    # the per-region view as a summary: the worst contact point of the chest
    assert "Worst contact point, Chest: pectoral: FAIL (of 2 contact points; highest peak " \
           "277.5 N)" in printed
    # the tables speak of contact points: a last column in impacts.csv and regions.csv
    import csv

    with open(tmp_path / "out" / "impacts.csv", newline="", encoding="utf-8") as handle:
        impacts = list(csv.DictReader(handle))
    assert {(r["trial_id"][:14], r["contact_point"]) for r in impacts} == {
        ("chest_02450rpm", "sternum"), ("chest_03500rpm", "pectoral")}
    with open(tmp_path / "out" / "regions.csv", newline="", encoding="utf-8") as handle:
        regions = [r for r in csv.DictReader(handle) if r["contact_point"]]
    assert [(r["name"], r["verdict"]) for r in regions] == [
        ("Chest, contact point sternum", "PASS"), ("Chest, contact point pectoral", "FAIL")]


def test_a_trial_of_a_region_with_several_contact_points_must_name_one(tmp_path) -> None:
    analysis = analyze(_campaign(tmp_path / "c", name_rows=False))
    assert len(analysis.rejected) == 6 and not analysis.trials
    assert "names no contact point, and its body region chest has several (sternum, " \
           "pectoral)" in analysis.rejected[0].reason


def test_unknown_contact_point_in_trials_is_a_campaign_error() -> None:
    with pytest.raises(CampaignConfigError, match=r"contact_point 'knee' is not in "
                                                  r"\[application.contact_points\]"):
        campaign_config_from_dict({
            "application": {"contact_points": {"sternum": {"body_region": "chest"}}},
            "trials": {"a.csv": {"body_region": "chest", "speed_rpm": 1000.0,
                                 "contact_point": "knee"}}})
