"""Issue 21: device-only trials, the measuring device's force (and pressure) without motor
signals, as a lab testing a commercial cobot records them.

Force-only CSV (``NAME.force.csv`` alone) and a force-only MCAP (a rosbag2 storage file written
by ``rosbags``' Writer with the WrenchStamped topic only), made from the sample's chest
trials at 2450 rpm: the verdict stands on the force and the pressure, the same peaks as the
full recordings; the observers, the free-motion check and the clock alignment are not
assessed, said once.
"""

from __future__ import annotations

import shutil
import tomllib
from pathlib import Path

import pytest
import tomli_w


from bag_writer import write_bag  # noqa: E402

from iso15066_report.assessment.campaign.pipeline import analyze  # noqa: E402
from iso15066_report.cli import main  # noqa: E402
from iso15066_report.io import load_campaign_config, read_trial  # noqa: E402
from iso15066_report.report.trial_warnings import trial_warnings  # noqa: E402

SAMPLE = Path(__file__).resolve().parents[2] / "sample_logs"
CONFIG = load_campaign_config(SAMPLE / "campaign.toml")
TOML = tomllib.loads((SAMPLE / "campaign.toml").read_text(encoding="utf-8"))
CHEST = [f"chest_02450rpm_r{rep}" for rep in (1, 2, 3)]
NOT_ASSESSED_WORDS = "not assessed: no motor signals"


def _campaign(folder: Path, kind: str) -> Path:
    folder.mkdir()
    rows = {}
    for stem in CHEST:
        row = TOML["trials"][f"{stem}.mcap"]
        trial = read_trial(SAMPLE / f"{stem}.mcap", CONFIG, align=False)
        if kind == "csv":
            lines = ["t,force"] + [f"{float(a)!r},{float(b)!r}"
                                   for a, b in zip(trial.force_t, trial.force)]
            (folder / f"{stem}.force.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")
            rows[f"{stem}.force.csv"] = row
        else:  # the force-only rosbag2 storage file as a plain MCAP file
            bag = write_bag(folder / f"{stem}.bag", trial, storage="mcap", motor=False,
                            origin_ns=row["start_time_ns"])
            shutil.move(bag / f"{stem}.bag.mcap", folder / f"{stem}.mcap")
            shutil.rmtree(bag)
            rows[f"{stem}.mcap"] = row
        shutil.copy(SAMPLE / f"{stem}.pressure.csv", folder / f"{stem}.pressure.csv")
    data = {k: v for k, v in TOML.items() if k != "trials"}
    data["trials"] = rows
    # the application names the chest alone, the region these trials test (issue 27 point 5)
    data["application"] = {**data["application"], "regions": {
        "chest": data["application"]["regions"]["chest"]}}
    (folder / "campaign.toml").write_text(tomli_w.dumps(data), encoding="utf-8")
    return folder


@pytest.fixture(scope="module")
def full_peaks():
    """Highest peak force of each full sample recording [N]: what the device recorded."""
    return [float(read_trial(SAMPLE / f"{s}.mcap", CONFIG).force.max()) for s in CHEST]


@pytest.mark.parametrize("kind", ["csv", "mcap"])
def test_device_only_trials_give_the_verdict_from_the_force(tmp_path, kind, full_peaks,
                                                            capsys) -> None:
    folder = _campaign(tmp_path / "c", kind)
    out = tmp_path / "out"
    code = main(["analyze", str(folder), "-o", str(out), "--format", "html"])
    printed = capsys.readouterr().out
    analysis = analyze(folder)
    assert not analysis.rejected and not analysis.skipped
    assert [t.peak_force for t in analysis.trials] == pytest.approx(full_peaks, abs=1e-9)
    assert all(not t.motor_signals and t.clock_offset is None for t in analysis.trials)
    # no observer figures, no free-motion check, and no warning per impact about them
    assert all(not i.observers and t.free_motion is None
               for t in analysis.trials for i in t.impacts)
    assert not any("observer" in w for t in analysis.trials for w in trial_warnings(t))
    # validated at the operating speed from force and pressure: PASS, exit 0
    assert analysis.region("chest").verdict == "PASS" and analysis.overall.verdict == "PASS"
    assert analysis.region("chest").pressure_verdict == "PASS"
    assert code == 0
    # said once, in words, on the terminal and in the report
    assert printed.count(NOT_ASSESSED_WORDS) == 1
    assert "every trial records only the measuring device's force and pressure" in printed
    # the observers' "not assessed" is the engineering report's; the certificate has no
    # observer content at all (issue 23)
    assert (out / "engineering.html").read_text(encoding="utf-8").count(NOT_ASSESSED_WORDS) == 1
    assert NOT_ASSESSED_WORDS not in (out / "report.html").read_text(encoding="utf-8")


def test_a_control_csv_beside_the_device_file_is_still_one_pair(tmp_path) -> None:
    """NAME.force.csv is device-only only when NAME.csv is absent: a pair stays a pair."""
    from iso15066_report.io.campaign.discover import discover_trial_files

    folder = tmp_path / "c"
    folder.mkdir()
    (folder / "a.csv").write_text("t\n0\n", encoding="utf-8")
    (folder / "a.force.csv").write_text("t,force\n0,0\n", encoding="utf-8")
    (folder / "b.force.csv").write_text("t,force\n0,0\n", encoding="utf-8")
    assert [p.name for p in discover_trial_files(folder)] == ["a.csv", "b.force.csv"]
