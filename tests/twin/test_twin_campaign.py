"""Simulated campaigns: deterministic bytes, parallel = serial, partial = whole, the CLI."""

from __future__ import annotations

import dataclasses
import math
import shlex
import tomllib
from pathlib import Path

import numpy as np
import pytest

from iso15066_report.cli import main
from iso15066_report.io import load_campaign_config, read_trial
from iso15066_report.twin.trial import simulate_trial
from iso15066_report.twin.campaign import simulate_campaign, write_campaign
from iso15066_report.twin.campaign_plan import plan_campaign

REGIONS = ["abdomen", "hands_and_fingers"]
SPEEDS = [3000.0, 5000.0]


def file_bytes(paths: list[Path]) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in paths}


def test_same_seed_gives_the_same_bytes_serial_or_parallel(tmp_path):
    # ROS 2 MCAP, 4 trials; two worker processes must write exactly what one process writes.
    serial = simulate_campaign(tmp_path / "a", REGIONS, SPEEDS, 1, "ros2-mcap", jobs=1, seed=9)
    parallel = simulate_campaign(tmp_path / "b", REGIONS, SPEEDS, 1, "ros2-mcap", jobs=2, seed=9)
    assert [p.name for p in serial] == [
        "campaign.toml",
        "abdomen_03000rpm_r1.mcap",
        "abdomen_03000rpm_r1.pressure.csv",  # each trial's pressure map beside it (issue 10)
        "abdomen_05000rpm_r1.mcap",
        "abdomen_05000rpm_r1.pressure.csv",
        "hands_and_fingers_03000rpm_r1.mcap",
        "hands_and_fingers_03000rpm_r1.pressure.csv",
        "hands_and_fingers_05000rpm_r1.mcap",
        "hands_and_fingers_05000rpm_r1.pressure.csv",
    ]
    assert file_bytes(serial) == file_bytes(parallel)
    other = simulate_campaign(tmp_path / "c", REGIONS, SPEEDS, 1, "ros2-mcap", seed=10)
    assert file_bytes(other)["abdomen_03000rpm_r1.mcap"] != file_bytes(serial)["abdomen_03000rpm_r1.mcap"]


def test_a_partial_run_writes_the_same_trials_as_the_whole(tmp_path):
    plan = plan_campaign(REGIONS, SPEEDS, 2, online_observers=["simple", "hosm"], seed=3)
    whole = file_bytes(write_campaign(plan, tmp_path / "whole", "csv"))
    part = file_bytes(write_campaign(plan, tmp_path / "part", "csv", only={"hands_and_fingers_05000rpm_r2"}))
    assert sorted(part) == ["campaign.toml", "hands_and_fingers_05000rpm_r2.csv",
                            "hands_and_fingers_05000rpm_r2.force.csv",
                            "hands_and_fingers_05000rpm_r2.pressure.csv"]
    assert all(part[name] == whole[name] for name in part)
    with pytest.raises(ValueError, match="not in the campaign"):
        write_campaign(plan, tmp_path / "x", "csv", only={"neck_01000rpm_r1"})
    # Regenerating one trial of an existing campaign keeps the others (they were all deleted).
    again = file_bytes(write_campaign(plan, tmp_path / "whole", "csv", overwrite=True,
                                      only={"hands_and_fingers_05000rpm_r2"}))
    assert sorted(again) == sorted(part)
    kept = {p.name: p.read_bytes() for p in (tmp_path / "whole").iterdir()}
    assert kept == whole


@pytest.mark.parametrize("fmt", ["json-mcap", "ros2-mcap"])
def test_written_trials_read_back_as_simulated(tmp_path, fmt):
    # MCAP embeds the metadata; the reader's trial equals the twin's arrays bit for bit (the
    # twin's times are k / rate, the same floats as the integer-nanosecond stamps) and the meta
    # matches the plan.
    plan = plan_campaign(["chest"], [4000.0], 1, online_observers=["simple"], seed=1)
    paths = write_campaign(plan, tmp_path, fmt)
    scenario = plan.scenarios[0]
    simulated = simulate_trial(scenario)
    read = read_trial(paths[1])
    assert read.meta.trial_id == "chest_04000rpm_r1" and read.meta.body_region == "chest"
    assert read.meta.speed_rpm == 4000.0 and read.meta.online_observer == "simple"
    assert read.meta.start_time_ns == scenario.start_time_ns
    for name in ("t", "motor_position", "motor_torque", "online_estimate", "force_t", "force"):
        assert (getattr(read, name) == getattr(simulated, name)).all(), name
    config = load_campaign_config(paths[0])
    assert config.actuator == plan.actuator and config.observer == plan.observer
    assert config.trials["chest_04000rpm_r1.mcap"].online_observer == "simple"


def test_online_observers_cycle_over_the_regions_and_seeds_depend_on_the_name():
    plan = plan_campaign(["abdomen", "chest", "neck"], [2000.0], 2, online_observers=["hosm", "simple"])
    observers = {s.body_region: s.online_observer for s in plan.scenarios}
    assert observers == {"abdomen": "hosm", "chest": "simple", "neck": "hosm"}
    seeds = [s.seed for s in plan.scenarios]
    assert len(set(seeds)) == len(seeds)
    again = plan_campaign(["neck"], [2000.0], 2, online_observers=["hosm"])
    assert {s.name: s.seed for s in again.scenarios}.items() <= {s.name: s.seed for s in plan.scenarios}.items()
    with pytest.raises(ValueError, match="given twice"):
        plan_campaign(["abdomen", "belly"], [2000.0], 1)


def test_cli_simulate_writes_a_campaign_and_refuses_to_overwrite_without_force(tmp_path, capsys):
    out = tmp_path / "logs"
    args = ["simulate", str(out), "--regions", "abdomen", "--speeds", "3000", "--repetitions", "1",
            "--format", "csv", "--seed", "4", "--quiet"]
    assert main(args) == 0
    assert "1 trials (3 files" in capsys.readouterr().out  # CSV pair and pressure map
    text = (out / "campaign.toml").read_text()
    command = text.splitlines()[1].lstrip("# ")
    assert command == (f"iso15066-report simulate {out} --regions abdomen --speeds 3000 "
                       "--repetitions 1 --online-observer hosm --format csv --seed 4")
    assert tomllib.loads(text)["trials"]["abdomen_03000rpm_r1.csv"]["speed_rpm"] == 3000.0
    (out / "notes.txt").write_text("keep me")
    stale = out / "stale_trial.csv"
    stale.write_text("t,x\n")
    assert main(args) == 2  # a campaign is there already
    assert "use --force" in capsys.readouterr().err
    assert main(args + ["--force"]) == 0
    assert not stale.exists() and (out / "notes.txt").read_text() == "keep me"
    assert main(["simulate", str(tmp_path / "bad"), "--regions", "elbow_of_the_moon"]) == 2
    assert "unknown body region 'elbow_of_the_moon'" in capsys.readouterr().err
    # 20000 rpm: 90 rpm at the load; the blends would take 170 deg of the 90 deg move
    assert main(["simulate", str(tmp_path / "bad"), "--speeds", "20000"]) == 2
    assert "no constant-speed part" in capsys.readouterr().err
    assert not (tmp_path / "bad").exists()


def test_cli_simulate_takes_the_parameters_of_an_existing_campaign(tmp_path):
    # --campaign: the twin runs with that campaign's actuator, controller and observer, and the
    # written campaign.toml carries them (here J_hat / J_d = 1.5 and a 5 Hz observer low-pass).
    source = tmp_path / "mine.toml"
    source.write_text("[controller]\ninertia_ratio = 1.5\n[observer]\nlowpass_cutoff = 5.0\n")
    out = tmp_path / "logs"
    assert main(["simulate", str(out), "--speeds", "4000", "--repetitions", "1", "--format",
                 "json-mcap", "--campaign", str(source), "--quiet"]) == 0
    config = load_campaign_config(out / "campaign.toml")
    assert config.controller.inertia_ratio == 1.5 and config.observer.lowpass_cutoff == 5.0
    trial = read_trial(out / "abdomen_04000rpm_r1.mcap")
    assert trial.controller.inertia_ratio == 1.5


def test_start_angle_holds_beside_an_existing_campaign(tmp_path):
    # --start-angle with --campaign: the campaign gives the actuator, controller and observer,
    # the start angle stays the one asked for (it was dropped silently, the trials starting at
    # the default 180 deg while the regeneration command said 210).
    from iso15066_report.twin.command import parse_simulate, simulate_plan

    source = tmp_path / "mine.toml"
    source.write_text("[controller]\ninertia_ratio = 1.5\n")
    plan = simulate_plan(parse_simulate(["simulate", str(tmp_path / "out"), "--speeds", "4000",
                                         "--repetitions", "1", "--campaign", str(source),
                                         "--start-angle", "210"]))
    assert {s.start_angle_deg for s in plan.scenarios} == {210.0}
    assert plan.controller.inertia_ratio == 1.5
    assert "--start-angle 210" in plan.command


@pytest.mark.parametrize("speeds", [[3000, 3000], [3000.2, 2999.9]])
def test_speeds_that_name_the_same_trial_are_rejected(speeds):
    # Names carry the speed in whole rpm: both trials were written to one file with one seed,
    # and campaign.toml listed the trial once.
    with pytest.raises(ValueError, match=r"same trial name twice \(abdomen_03000rpm_r1"):
        plan_campaign(["abdomen"], speeds, 1)


def test_points_and_start_angle_are_in_the_regeneration_command(tmp_path):
    # --points gives a plan's measuring points; --start-angle moves the start of the LSPB move
    # towards the pad (225 deg): the approach at 600 rpm motor (0.283 rad/s at the load) is
    # (225 - 210) deg = 0.262 rad, 0.93 s instead of 2.78 s from 180 deg, so the log is shorter
    # by about 1.85 s; both options are in the command at the top of campaign.toml.
    from iso15066_report.twin.command import parse_simulate, simulate_plan

    out = tmp_path / "pts"
    args = ["simulate", str(out), "--points", "chest:600:1", "abdomen:3000:2", "--format", "csv",
            "--start-angle", "210", "--quiet"]
    assert main(args) == 0
    header = (out / "campaign.toml").read_text(encoding="utf-8").splitlines()[1]
    assert "--points chest:600:1 abdomen:3000:2" in header and "--start-angle 210" in header
    again = simulate_plan(parse_simulate(shlex.split(header.lstrip("#").strip())[1:]))
    assert [s.name for s in again.scenarios] == ["abdomen_03000rpm_r1", "abdomen_03000rpm_r2",
                                                 "chest_00600rpm_r1"]
    assert {s.start_angle_deg for s in again.scenarios} == {210.0}
    assert (out / "chest_00600rpm_r1.csv").exists()
    late = simulate_trial(again.scenarios[2], again.actuator, again.controller, again.observer)
    early = simulate_trial(dataclasses.replace(again.scenarios[2], start_angle_deg=180.0),
                           again.actuator, again.controller, again.observer)

    def contact_time(trial):
        return float(trial.t[np.flatnonzero(trial.truth.contact_torque > 0.0)[0]])

    # 10 ms: the link's lag behind the reference settles during the cruise, less of which is
    # left from 210 deg (5 ms measured); the reference itself is 1.850 s apart.
    load_speed = 600.0 * 2.0 * math.pi / 60.0 / 222.0  # [rad/s]
    assert contact_time(early) - contact_time(late) == pytest.approx(
        math.radians(30.0) / load_speed, abs=0.01)
    assert late.t[-1] < early.t[-1]
