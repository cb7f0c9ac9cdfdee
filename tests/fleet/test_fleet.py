"""``iso15066-report fleet``: many campaigns on Dask distributed (issue 13).

A small fleet (three sample-sized campaigns of one cell, 30 days apart, and one broken
campaign) runs on a LocalCluster and on a real ``dask scheduler`` + ``dask worker`` started
here as subprocesses on localhost; each campaign's files must equal what serial ``analyze``
writes, failures must be reported without stopping the others, and reruns skip campaigns whose
inputs did not change.
"""

from __future__ import annotations

import contextlib
import csv
import dataclasses
import io
import json
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from campaign_subset import subset_campaign  # noqa: E402

from iso15066_report.assessment.record import Analysis  # noqa: E402
from iso15066_report.cli import main  # noqa: E402
from iso15066_report.assessment.campaign.pipeline import analyze  # noqa: E402
from iso15066_report.fleet.summary import fleet_html, fleet_rows  # noqa: E402
from iso15066_report.fleet.runner import (  # noqa: E402
    CampaignOutcome,
    find_campaigns,
    fleet_exit_code,
    plan_tasks,
    run_fleet,
)

REPO = Path(__file__).resolve().parents[2]
SAMPLE = REPO / "tests" / "csv_campaign"  # the CSV campaign (the twin, CSV pairs)
STEMS = [f"abdomen_0{speed}000rpm_r{rep}" for speed in (2, 3, 4) for rep in (1, 2)]
REPORT_FILES = ("metrics.json", "impacts.csv", "regions.csv", "report.html")


@pytest.fixture(scope="module")
def fleet_root(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("fleet") / "cells"
    for k in range(3):  # the same cell re-validated every 30 days
        subset_campaign(SAMPLE, root / "line-a" / f"2026-{k}", STEMS, campaign_id=f"cell-a-{k}",
                        shift_days=30 * k)
    (root / "broken").mkdir()
    (root / "broken" / "campaign.toml").write_text("[campaign\n", encoding="utf-8")
    return root


def _files(folder: Path) -> dict[str, bytes]:
    return {name: (folder / name).read_bytes() for name in REPORT_FILES}


def _by_id(outcomes: list[CampaignOutcome]) -> dict[str, CampaignOutcome]:
    return {o.campaign_id: o for o in outcomes}


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def dask_cluster():
    """A real scheduler and two single-threaded worker processes, as a user starts them, on
    random free local ports: the one cluster of this module's fleet runs (issue 24 point 7)."""
    from distributed import Client

    port, dashboard = _free_port(), _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ, PYTHONPATH=str(REPO))
    dask = [sys.executable, "-m", "dask"]
    processes = [subprocess.Popen(dask + ["scheduler", "--host", "127.0.0.1", "--port", str(port),
                                          "--dashboard-address", f"127.0.0.1:{dashboard}"],
                                  env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        processes.append(subprocess.Popen(
            dask + ["worker", address, "--nworkers", "2", "--nthreads", "1", "--host", "127.0.0.1",
                    "--no-dashboard"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        deadline = time.monotonic() + 120
        while True:
            try:
                with Client(address, timeout="5s") as client:
                    client.wait_for_workers(2, timeout=120)
                break
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.5)
        yield address, dashboard
    finally:
        for process in reversed(processes):  # the worker first, then the scheduler
            process.terminate()
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()


def test_fleet_equals_serial_analyze_and_reruns_skip(fleet_root, tmp_path, dask_cluster):
    address, _ = dask_cluster
    out = tmp_path / "out"
    outcomes = _by_id(run_fleet(fleet_root, out, scheduler=address, formats=("html",), progress=False))
    assert sorted(outcomes) == ["broken", "cell-a-0", "cell-a-1", "cell-a-2"]
    broken = outcomes["broken"]
    assert broken.status == "failed" and broken.exit_code == 2
    assert "campaign.toml: not valid TOML" in broken.error  # the one-line error, others went on
    fleet_files = {}
    for k in range(3):
        outcome = outcomes[f"cell-a-{k}"]
        assert outcome.status == "analysed"
        fleet_files[k] = _files(out / f"cell-a-{k}")
        # The command metrics.json records, run serially, writes the same bytes.
        command = Analysis.from_json(fleet_files[k]["metrics.json"].decode()).command
        assert command[1:3] == ("analyze", outcome.folder)
        with contextlib.redirect_stdout(io.StringIO()):
            code = main(list(command[1:]))
        assert code == outcome.exit_code
        assert _files(out / f"cell-a-{k}") == fleet_files[k]  # byte for byte, all four files
    # fleet.csv: one row per campaign and region (the broken one: one row with its error).
    rows = list(csv.DictReader((out / "fleet.csv").open(encoding="utf-8")))
    assert [(r["campaign_id"], r["region"]) for r in rows] == [
        ("broken", ""), ("cell-a-0", "abdomen"), ("cell-a-1", "abdomen"), ("cell-a-2", "abdomen")]
    assert [r["date"] for r in rows[1:]] == ["2026-01-01", "2026-01-31", "2026-03-02"]  # +30 days
    for k, row in enumerate(rows[1:]):
        analysis = Analysis.from_json(fleet_files[k]["metrics.json"].decode())
        region = analysis.region("abdomen")
        speed = float(row["max_speed_rpm"]) if row["max_speed_rpm"] else None
        assert speed == region.permissible_speed.speed_rpm  # the number the report gives
        assert row["max_speed_basis"].startswith(f"tolerance_speed ({region.permissible_speed.status}")
        assert row["region_verdict"] == region.verdict
        assert row["campaign_verdict"] == analysis.overall.verdict
    page = (out / "fleet.html").read_text(encoding="utf-8")
    assert page.count("<svg") == 1  # one series: one actuator and controller, three dates
    assert "1 failed" in page and 'href="cell-a-0/report.html"' in page
    # Rerun: nothing changed, nothing redone (the files keep their bytes and times).
    stamp = (out / "cell-a-1" / "metrics.json").stat().st_mtime_ns
    again = _by_id(run_fleet(fleet_root, out, scheduler=address, formats=("html",), progress=False))
    assert [again[f"cell-a-{k}"].status for k in range(3)] == ["skipped"] * 3
    assert (out / "cell-a-1" / "metrics.json").stat().st_mtime_ns == stamp
    # One input file edited: that campaign only is redone; --force redoes all.
    toml = fleet_root / "line-a" / "2026-1" / "campaign.toml"
    toml.write_text(toml.read_text(encoding="utf-8") + "# re-checked\n", encoding="utf-8")
    edited = _by_id(run_fleet(fleet_root, out, scheduler=address, formats=("html",), progress=False))
    assert [edited[f"cell-a-{k}"].status for k in range(3)] == ["skipped", "analysed", "skipped"]
    forced = _by_id(run_fleet(fleet_root, out, scheduler=address, formats=("html",), force=True,
                              progress=False))
    assert [forced[f"cell-a-{k}"].status for k in range(3)] == ["analysed"] * 3
    assert fleet_exit_code(list(forced.values())) == 2  # the broken campaign: an input problem


def test_fleet_on_a_running_dask_scheduler_equals_the_local_cluster(fleet_root, tmp_path,
                                                                   dask_cluster):
    address, dashboard = dask_cluster
    local, remote = tmp_path / "local", tmp_path / "remote"
    run_fleet(fleet_root, local, workers=1, formats=("html",), progress=False)
    said = io.StringIO()
    with contextlib.redirect_stdout(said):
        code = main(["fleet", str(fleet_root), "-o", str(remote), "--scheduler", address,
                     "--format", "html", "--quiet"])
    assert code == 2  # the broken campaign: an input problem (wins over the verdicts)
    assert f"Dask dashboard: http://127.0.0.1:{dashboard}/status" in said.getvalue()
    assert "4 campaigns: 3 analysed, 0 unchanged (skipped), 1 failed" in said.getvalue()
    for k in range(3):
        a, b = (Analysis.from_json((out / f"cell-a-{k}" / "metrics.json").read_text())
                for out in (local, remote))
        assert dataclasses.replace(a, command=()) == dataclasses.replace(b, command=())
        state = json.loads((remote / f"cell-a-{k}" / "fleet-inputs.json").read_text())
        assert len(state["inputs_sha256"]) == 64
    assert (remote / "fleet.csv").read_text().count("\n") == 5  # header + 4 rows


def test_campaign_discovery_skips_the_output_and_hidden_folders_and_refuses_twin_ids(tmp_path):
    root = tmp_path / "root"
    for name in ("a", "b", ".trash/c", "out/d"):
        (root / name).mkdir(parents=True)
        (root / name / "campaign.toml").write_text('[campaign]\nid = "same"\n' if name in ("a", "b")
                                                   else "", encoding="utf-8")
    assert [p.name for p in find_campaigns(root, exclude=root / "out")] == ["a", "b"]
    tasks, clashes = plan_tasks(root, root / "out", formats=("html",), alpha=None, force=False)
    assert [t.campaign_id for t in tasks] == ["same"]
    assert len(clashes) == 1 and "campaign id 'same' is already that of" in clashes[0].error
    assert clashes[0].exit_code == 2


def test_fleet_exit_code_is_the_most_severe_campaign_code():
    def outcome(code: int) -> CampaignOutcome:
        return CampaignOutcome("x", "", "", "analysed", code)

    # exit_codes.py: 2 (input problem) wins over 1 (FAIL), FAIL over 4 (INCOMPLETE), ...
    assert fleet_exit_code([outcome(0), outcome(5), outcome(4)]) == 4
    assert fleet_exit_code([outcome(4), outcome(1)]) == 1
    assert fleet_exit_code([outcome(1), outcome(2), outcome(0)]) == 2
    assert fleet_exit_code([outcome(2), outcome(3)]) == 3


def test_fleet_rows_give_the_reports_permissible_speed_not_the_prediction_bound(
        tmp_path, sample_analysis):
    # The sample's skull: its first-impact fit reaches the limit near 650 rpm (the prediction
    # bound at 652 rpm), but its highest peaks fail lack of fit (issue 22), so the report caps
    # the permissible speed at the tested 400 rpm (every trial passes, one-sample bound
    # 115.2 N <= 125 N). The fleet summary printed the prediction bound (652 rpm) until it read
    # the permissible speed. The skull is for information (head contact prevented by design):
    # the campaign's maximum is the chest's 2450 rpm.
    analysis = sample_analysis
    (tmp_path / "metrics.json").write_text(analysis.to_json(), encoding="utf-8")
    outcome = CampaignOutcome("sample", "sample_logs", str(tmp_path), "analysed", 0)
    rows = {row["region"]: row for row in fleet_rows([outcome])}
    skull = rows["skull_and_forehead"]
    # (on the speed really driven, issue 22 point 5: the prediction bound 636 rpm, the cap at
    # the tested 400 rpm driven at 391.8 rpm, the lowest encoder contact speed there)
    assert analysis.region("skull_and_forehead").conservative_speed.speed_rpm > 600
    driven = min(min(t.contact_speed_rpm, 400.0) for t in analysis.trials_of("skull_and_forehead")
                 if t.speed_rpm == 400.0)
    assert float(skull["max_speed_rpm"]) == driven == pytest.approx(391.846, abs=1e-3)
    assert "capped at the tested speed 400 rpm" in skull["max_speed_note"]
    assert skull["max_speed_basis"] == "tolerance_speed (bounded, capped_at_tested_speed)"
    for key, row in rows.items():  # every region: the number the report prints
        assert float(row["max_speed_rpm"]) == analysis.region(key).permissible_speed.speed_rpm
        assert float(row["campaign_max_speed_rpm"]) == analysis.overall.motor_speed_rpm == 2450.0
        assert row["actuator_name"] == ""  # the campaign's single [actuator]
        assert row["campaign_max_speed_provisional"] == "false"  # a complete PASS campaign


def test_a_provisional_speed_is_marked_in_the_fleet_summary(tmp_path):
    # Without skull_and_forehead_00400rpm_r2 the report caps the skull below 400 rpm, at
    # 300 rpm (the two trials left give no one-sample bound under the limit, issue 22), and
    # calls it provisional (the missing trial might have failed): the fleet row gives the same
    # number and says provisional.
    folder = tmp_path / "sample"
    shutil.copytree(REPO / "sample_logs", folder)
    (folder / "skull_and_forehead_00400rpm_r2.mcap").unlink()
    analysis = analyze(folder)
    (tmp_path / "metrics.json").write_text(analysis.to_json(), encoding="utf-8")
    outcome = CampaignOutcome("sample", "sample", str(tmp_path), "analysed", 2)
    skull = {r["region"]: r for r in fleet_rows([outcome])}["skull_and_forehead"]
    # at the speed driven at the tested 300 rpm (issue 22 point 5)
    driven = min(min(t.contact_speed_rpm, 300.0) for t in analysis.trials_of("skull_and_forehead")
                 if t.speed_rpm == 300.0)
    assert float(skull["max_speed_rpm"]) == driven and 0.97 * 300.0 < driven <= 300.0
    assert skull["max_speed_basis"] == ("tolerance_speed (bounded, capped_at_tested_speed, "
                                        "provisional)")
    assert "skull_and_forehead_00400rpm_r2" in skull["max_speed_note"]
    # The campaign's maximum (INCOMPLETE: a listed trial missing) is provisional too; it is
    # the chest's 2450 rpm (the skull is for information).
    assert skull["campaign_max_speed_rpm"] == "2450.0"
    assert skull["campaign_max_speed_provisional"] == "true"


def test_fleet_page_escapes_campaign_text_as_the_reports_do():
    # The page is the template fleet.html.j2 in the reports' environment: a campaign id (it
    # reaches the link's href) and an error are escaped, and the controls and bidi overrides
    # the reports strip are stripped here too.
    outcomes = [CampaignOutcome('a"><script>x</script>', "f", "", "skipped", 0),
                CampaignOutcome("<b>c</b>", "g", "", "failed", 3,
                                error="he said \"<i>no</i>\" & \u202eexe.txt\x00")]
    page = fleet_html(outcomes, fleet_rows(outcomes))
    assert "<script>" not in page and "<b>" not in page and "<i>" not in page
    assert 'href="a&#34;&gt;&lt;script&gt;x&lt;/script&gt;/report.html"' in page
    assert "<td>&lt;b&gt;c&lt;/b&gt;</td>" in page  # a failed campaign: no link
    assert "he said &#34;&lt;i&gt;no&lt;/i&gt;&#34; &amp; exe.txt" in page
    assert "\u202e" not in page and "\x00" not in page
    assert "2 campaigns: 0 analysed, 1 unchanged" in page and "No campaign with a date." in page
