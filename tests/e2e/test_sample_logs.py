"""The committed sample campaign is exactly what its documented command produces and is
designed as the issue asks (issue 11); the CSV campaign of the tests likewise."""

from __future__ import annotations

import shlex
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

from iso15066_report.twin.command import parse_simulate, simulate_plan
from iso15066_report.io import RejectedFile, iter_campaign, load_campaign_config
from iso15066_report.twin.trial import simulate_trial
from iso15066_report.twin.campaign import write_campaign

REPO = Path(__file__).resolve().parents[2]
SAMPLE = REPO / "sample_logs"
CSV_CAMPAIGN = REPO / "tests" / "csv_campaign"
#: [bytes] the issue's budget for the folder (`du -sh sample_logs` <= 8 MB).
BUDGET = 8 * 1024 * 1024


def documented_command(folder: Path, outdir: str) -> list[str]:
    """The command at the top of ``folder``/campaign.toml (its README says the same)."""
    lines = (folder / "campaign.toml").read_text(encoding="utf-8").splitlines()
    assert lines[0].startswith("# Simulated campaign: regenerate")
    command = shlex.split(lines[1].lstrip("#").strip())
    assert command[:3] == ["iso15066-report", "simulate", outdir]
    readme = (folder / "README.md").read_text(encoding="utf-8")
    assert shlex.join(command) + " --force" in readme
    return command


def _plan(folder: Path, outdir: str):
    args = parse_simulate(documented_command(folder, outdir)[1:])
    return simulate_plan(args), args.fmt


@pytest.fixture(scope="module")
def plan():
    return _plan(SAMPLE, "sample_logs")


@pytest.mark.parametrize(("folder", "outdir"), [(SAMPLE, "sample_logs"),
                                                (CSV_CAMPAIGN, "tests/csv_campaign")])
def test_documented_command_reproduces_the_committed_files_byte_for_byte(tmp_path, folder,
                                                                         outdir):
    # The whole campaign is regenerated (36 MCAP trials, 30 CSV trials; 2 processes) and every
    # file compared.
    campaign, fmt = _plan(folder, outdir)
    written = write_campaign(campaign, tmp_path / "again", fmt, jobs=2)
    committed = sorted(p.name for p in folder.iterdir() if p.name != "README.md")
    assert sorted(p.name for p in written) == committed
    for path in written:
        assert path.read_bytes() == (folder / path.name).read_bytes(), path.name


def test_sample_campaign_is_designed_as_the_issue_asks(plan):
    # Skull and forehead (at low speeds), chest, abdomen and one more region; 3 repetitions at
    # every measuring point; both observers online; ROS 2 MCAP with zstd chunks; <= 8 MB.
    campaign, fmt = plan
    assert fmt == "ros2-mcap"
    scenarios = campaign.scenarios
    regions = {s.body_region for s in scenarios}
    assert {"skull_and_forehead", "chest", "abdomen"} < regions and len(regions) == 4
    points: dict[tuple[str, float], list[int]] = {}
    for s in scenarios:
        points.setdefault((s.body_region, s.speed_rpm), []).append(s.repetition)
    assert all(sorted(reps) == [1, 2, 3] for reps in points.values())
    skull = [v for (r, v) in points if r == "skull_and_forehead"]
    assert max(skull) < min(v for (r, v) in points if r != "skull_and_forehead")
    assert {s.online_observer for s in scenarios} == {"simple", "hosm"}
    files = [p for p in SAMPLE.iterdir()]
    assert sum(p.suffix == ".mcap" for p in files) == len(scenarios)
    # du counts whole 4 KiB blocks: the bound below holds for du -sh as well.
    assert sum(-(-p.stat().st_size // 4096) * 4096 for p in files) <= BUDGET
    for path in sorted(SAMPLE.glob("*.mcap")):
        with path.open("rb") as handle:
            reader = make_reader(handle)
            assert reader.get_header().profile == "ros2"
            summary = reader.get_summary()
        assert {c.compression for c in summary.chunk_indexes} == {"zstd"}, path.name
        assert {ch.topic for ch in summary.channels.values()} == {"/joint_states", "/force"}
    config = load_campaign_config(SAMPLE / "campaign.toml")
    assert sorted(config.trials) == sorted(p.name for p in SAMPLE.glob("*.mcap"))


def test_sample_trials_read_back_with_impacts_above_noise_and_aligned_clocks(plan):
    # Every file is accepted; the measured force is the twin's (bit for bit); the reader's
    # clock alignment recovers the twin's true offset; the higher speeds of every region
    # exceed its transient limit (characterisation trials: how the crossing is found).
    from iso15066_report.core.standard import iso

    campaign, _ = plan
    by_name = {s.name: s for s in campaign.scenarios}
    over_limit: dict[str, int] = {}
    count = 0
    for item in iter_campaign(SAMPLE):
        assert not isinstance(item, RejectedFile), item
        count += 1
        scenario = by_name[item.meta.trial_id]
        assert item.meta.body_region == scenario.body_region
        assert item.meta.online_observer == scenario.online_observer
        truth = simulate_trial(scenario, campaign.actuator, campaign.controller, campaign.observer)
        assert np.array_equal(item.force, truth.force)
        # 10 ms: the sample must be alignable (a bounce shifts one trial's correlation peak by
        # a few ms); the alignment's own accuracy is tested in test_logs_align.py.
        assert item.clock_offset == pytest.approx(truth.truth.clock_offset, abs=0.010)
        assert item.force.max() > 100 * 0.5  # 100 x the 0.5 N device noise
        limit = iso.body_region(item.meta.body_region).transient_force_limit
        over_limit[item.meta.body_region] = (over_limit.get(item.meta.body_region, 0)
                                             + int(item.force.max() > limit))
    assert count == len(campaign.scenarios)
    assert over_limit["chest"] >= 3 and over_limit["abdomen"] >= 3 and over_limit["pelvis"] >= 3


def test_sample_online_hosm_ran_with_the_campaigns_gain_and_meets_levants_bound(plan):
    # The [observer] table is what ran online: the offline HOSM with campaign.toml's gains
    # reproduces the logged online estimate to its rounding (4 decimals: 5e-5 N m, plus 1e-9
    # for float sums), and Table 2's N = 50 does not (it differs by newtons). Levant's
    # condition (core/observers/estimators.py, "Choice of N"): N >= max |d tau_d / dt| / J_hat on the abdomen
    # at 4000 rpm (the twin's true contact torque, about 355 rad/s^3,
    # benchmarks/hosm_gain_study.py), so the HOSM is exact there and closer than the simple
    # DOB's 2 Hz low-pass (the paper's headline, Section 5.3).
    from dataclasses import replace

    from iso15066_report.io import read_trial
    from iso15066_report.core.observers.estimators import run_observer
    from iso15066_report.assessment.trials.trial_analysis import analyze_trial

    campaign, _ = plan
    config = load_campaign_config(SAMPLE / "campaign.toml")
    assert config.observer == campaign.observer
    by_name = {s.name: s for s in campaign.scenarios}
    name = "abdomen_04000rpm_r1"
    trial = read_trial(SAMPLE / f"{name}.mcap", config)
    assert trial.meta.online_observer == "hosm"
    dt = float(np.median(np.diff(trial.t)))

    def offline(observer):
        return run_observer("hosm", trial.motor_position, trial.motor_torque, dt,
                            trial.actuator, observer).estimate

    assert np.abs(offline(config.observer) - trial.online_estimate).max() <= 5e-5 + 1e-9
    table2 = replace(config.observer, hosm_gain=50.0)
    assert np.abs(offline(table2) - trial.online_estimate).max() > 1.0
    truth = simulate_trial(by_name[name], campaign.actuator, campaign.controller,
                           campaign.observer).truth.contact_torque
    rate = np.abs(np.diff(truth)).max() / dt  # [N m/s], over the whole log
    assert config.observer.hosm_gain >= rate / campaign.actuator.reflected_inertia
    first = analyze_trial(trial, config.observer).result.impacts[0]
    nu = {m.observer: m.abs_nu for m in first.observers}
    assert nu["hosm"] < 0.15 and nu["hosm"] < nu["simple"], (name, nu)
