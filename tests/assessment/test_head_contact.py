"""Issue 22 point 4: transient contact with the head (skull, forehead, face) is not permissible.

ISO/TS 15066 A.3.2 gives no transient value for these regions and does not permit transient
contact with them. An operating speed on a head contact point is NOT PERMISSIBLE (exit 1)
unless the application states that head contact is prevented by design; then the head trials
are for information and never set the campaign's maximum.
"""

from __future__ import annotations

import contextlib
import io
import json
import tomllib
from pathlib import Path

import pytest
import tomli_w


from campaign_subset import subset_campaign  # noqa: E402

from iso15066_report.cli import main  # noqa: E402
from iso15066_report.io.campaign.application import ApplicationSection  # noqa: E402
from iso15066_report.assessment.record import VerdictReason  # noqa: E402
from iso15066_report.report.verdict_reasons import verdict_words  # noqa: E402

SAMPLE = Path(__file__).resolve().parents[2] / "sample_logs"
SKULL = [f"skull_and_forehead_{v:05d}rpm_r{r}" for v in (300, 400, 500) for r in (1, 2, 3)]


def _analyze(folder: Path, out: Path) -> tuple[int, dict, str]:
    stdout = io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(io.StringIO()):
        code = main(["analyze", str(folder), "-o", str(out), "--format", "html"])
    return code, json.loads((out / "metrics.json").read_text(encoding="utf-8")), \
        stdout.getvalue()


def test_head_operating_speed_without_the_design_statement_is_not_permissible(tmp_path):
    # The sample's skull trials at 300-500 rpm, operating speed 400 rpm, all 400 rpm trials
    # within the limits, but no statement: the verdict is NOT PERMISSIBLE whatever they measured.
    folder = subset_campaign(SAMPLE, tmp_path / "skull", SKULL)
    toml = folder / "campaign.toml"
    data = tomllib.loads(toml.read_text(encoding="utf-8"))
    del data["application"]["head_contact_prevented_by_design"]
    toml.write_text(tomli_w.dumps(data), encoding="utf-8")
    code, metrics, stdout = _analyze(folder, tmp_path / "out")
    skull = metrics["regions"][0]
    assert skull["verdict"] == "NOT PERMISSIBLE"
    assert skull["verdict_reason"]["code"] == "head_not_permissible"
    words = verdict_words(VerdictReason.from_dict(skull["verdict_reason"]))
    assert words.startswith("not permissible")
    assert "ISO/TS 15066 A.3.2" in words
    assert metrics["overall"]["verdict"] == "NOT PERMISSIBLE" and code == 1
    assert "Overall verdict: NOT PERMISSIBLE" in stdout
    html = (tmp_path / "out" / "report.html").read_text(encoding="utf-8")
    assert "not permissible" in html and "advises against" not in html


def test_the_samples_design_statement_makes_the_head_information_only(tmp_path):
    # The sample states head contact is prevented: the skull is characterisation only, and the
    # campaign's maximum comes from the other regions (the chest's 2450 rpm, not the skull's
    # 400 rpm); the campaign still PASSes.
    code, metrics, _ = _analyze(SAMPLE, tmp_path / "out")
    skull = next(r for r in metrics["regions"] if r["key"] == "skull_and_forehead")
    assert skull["information_only"] and skull["verdict"] == "CHARACTERISED"
    assert skull["verdict_reason"]["code"] == "head_information_only"
    assert "for information" in verdict_words(VerdictReason.from_dict(skull["verdict_reason"]))
    overall = metrics["overall"]
    assert overall["limiting_region"] != "skull_and_forehead"
    assert overall["motor_speed_rpm"] > 400.0
    assert overall["verdict"] == "PASS" and code == 0
    assert "skull_and_forehead" not in overall["regions_not_assessed"]


def test_the_design_statement_needs_its_reason():
    with pytest.raises(ValueError, match="needs the reason"):
        ApplicationSection(head_contact_prevented_by_design="  ")
    assert ApplicationSection(head_contact_prevented_by_design=" guard ").model_dump()[
        "head_contact_prevented_by_design"] == "guard"


def test_the_planned_next_campaign_keeps_the_design_statement(sample_analysis):
    # The planner's simulate command for the sample's next campaign carries the statement, so
    # the campaign it makes keeps its skull for information instead of NOT PERMISSIBLE.
    import shlex

    from iso15066_report.io import load_campaign_config

    statement = load_campaign_config(SAMPLE / "campaign.toml").application \
        .head_contact_prevented_by_design
    assert statement and "fixed guard" in statement
    words = shlex.split(sample_analysis.plan.simulate_command)
    assert words[words.index("--head-contact-prevented") + 1] == statement
