"""Every path in ``metrics.json`` is relative to the campaign folder, however LOGDIR is given.

The same campaign analysed through a relative LOGDIR, an absolute one, one with a trailing slash,
``.`` from inside it and ``../NAME/`` from a sibling folder must give the same ``metrics.json``
bytes apart from ``command`` (which records argv, so it differs by design). The campaign has a
CSV pair (its ``.force.csv`` partner is listed), a rejected CSV pair, a rejected MCAP and an MCAP
whose reader warning names the file (``[actuator] of campaign.toml overrides ...``).
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import json
import os
import re
import shutil
from pathlib import Path

import pytest

from iso15066_report.cli import main
from iso15066_report.io import load_campaign_config, read_trial
from iso15066_report.io.recordings.writer import write_trial

SAMPLE = Path(__file__).resolve().parents[1] / "csv_campaign"  # the CSV campaign (the twin, CSV pairs)


@pytest.fixture(scope="module")
def root(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``ROOT/camp`` (the campaign) and ``ROOT/elsewhere`` (another working directory)."""
    root = tmp_path_factory.mktemp("paths")
    camp = root / "camp"
    camp.mkdir()
    (root / "elsewhere").mkdir()
    shutil.copy(SAMPLE / "campaign.toml", camp)
    for name in ("abdomen_02000rpm_r1", "abdomen_03000rpm_r1"):
        for suffix in (".csv", ".force.csv"):
            shutil.copy(SAMPLE / f"{name}{suffix}", camp)
    # An MCAP whose embedded friction differs from campaign.toml's [actuator]: flagged, and the
    # message must not leak the folder into metrics.json.
    trial = read_trial(SAMPLE / "abdomen_04000rpm_r1.csv", load_campaign_config(
        SAMPLE / "campaign.toml"))
    trial = trial.replace(actuator=dataclasses.replace(trial.actuator, coulomb_friction=0.007))
    write_trial(trial, camp, "abdomen_04000rpm_r1")
    # Rejected: a CSV pair whose control table is too short, and a file that is not MCAP.
    short = (SAMPLE / "abdomen_05000rpm_r1.csv").read_text(encoding="utf-8").splitlines()[:5]
    (camp / "abdomen_05000rpm_r1.csv").write_text("\n".join(short) + "\n", encoding="utf-8")
    shutil.copy(SAMPLE / "abdomen_05000rpm_r1.force.csv", camp)
    (camp / "broken.mcap").write_bytes(b"not an mcap file")
    return root


def _analyze(cwd: Path, logdir: str, out: Path) -> tuple[dict, str]:
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.chdir(cwd), contextlib.redirect_stdout(stdout), \
            contextlib.redirect_stderr(stderr):
        code = main(["analyze", logdir, "-o", str(out), "--format", "html", "--force"])
    assert code == 2, stderr.getvalue()  # two inputs rejected
    text = (out / "metrics.json").read_text(encoding="utf-8")
    return json.loads(text), text


def test_metrics_are_the_same_bytes_however_the_campaign_folder_is_given(root: Path) -> None:
    camp = root / "camp"
    runs = {
        "relative": (root, "camp"),
        "absolute": (root / "elsewhere", str(camp)),
        "trailing slash": (root, "camp/"),
        "dot from inside": (camp, "."),
        "from a sibling": (root / "elsewhere", f"..{os.sep}camp{os.sep}"),
    }
    texts = {}
    for n, (label, (cwd, logdir)) in enumerate(runs.items()):
        data, text = _analyze(cwd, logdir, root / f"out{n}")
        # `command` holds argv: the LOGDIR exactly as typed.
        assert data["command"] == ["iso15066-report", "analyze", logdir, "-o",
                                   str(root / f"out{n}"), "--format", "html", "--force"], label
        texts[label] = re.sub(r',\n "command": \[[^\]]*\]', "", text)
    reference = texts["relative"]
    for label, text in texts.items():
        assert text == reference, label

    data = json.loads(reference)
    inputs = {f["path"]: f["status"] for f in data["inputs"]}
    # Names only (the folder is flat), each status right, the .force.csv partners listed.
    assert inputs == {
        "abdomen_02000rpm_r1.csv": "analysed", "abdomen_02000rpm_r1.force.csv": "analysed",
        "abdomen_03000rpm_r1.csv": "analysed", "abdomen_03000rpm_r1.force.csv": "analysed",
        "abdomen_04000rpm_r1.mcap": "analysed",
        "abdomen_05000rpm_r1.csv": "rejected", "abdomen_05000rpm_r1.force.csv": "rejected",
        "broken.mcap": "rejected", "campaign.toml": "configuration",
    }
    assert [r["path"] for r in data["rejected"]] == ["abdomen_05000rpm_r1.csv", "broken.mcap"]
    assert {t["source_file"] for t in data["trials"]} == {
        "abdomen_02000rpm_r1.csv", "abdomen_03000rpm_r1.csv", "abdomen_04000rpm_r1.mcap"}
    assert data["campaign"]["folder"] == "camp"  # also for "." (the folder's own name)
    # The record's other friction is an actuator mismatch (issue 14: never a silent PASS),
    # flagged on the trial in words that hold no folder.
    mcap = next(t for t in data["trials"] if t["source_file"].endswith(".mcap"))
    (flag,) = mcap["flags"]
    assert flag["kind"] == "actuator_mismatch"
    assert "[actuator] of campaign.toml it is analysed with: coulomb_friction 0.007 -> 0.0065" \
        in flag["detail"]
    assert str(root) not in reference and "camp/" not in reference
