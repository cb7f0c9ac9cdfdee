"""The committed sample campaign is exactly what its documented command produces, and fits the issue."""

from __future__ import annotations

import shlex
from pathlib import Path

import numpy as np
import pytest

from iso15066_report import iso
from iso15066_report.cli import _simulate_plan, build_parser
from iso15066_report.logs import RejectedFile, iter_campaign, load_campaign_config
from iso15066_report.twin import simulate_trial
from iso15066_report.twin_campaign import write_campaign

SAMPLE = Path(__file__).resolve().parent.parent / "sample_logs"


def documented_command() -> list[str]:
    """The command in the comment at the top of sample_logs/campaign.toml (README the same)."""
    lines = (SAMPLE / "campaign.toml").read_text(encoding="utf-8").splitlines()
    assert lines[0].startswith("# Simulated campaign: regenerate")
    command = shlex.split(lines[1].lstrip("#").strip())
    assert command[:3] == ["iso15066-report", "simulate", "sample_logs"]
    readme = (SAMPLE / "README.md").read_text(encoding="utf-8")
    assert shlex.join(command) + " --force" in readme
    return command


@pytest.fixture(scope="module")
def plan():
    args = build_parser().parse_args(documented_command()[1:])
    return _simulate_plan(args), args.fmt


def test_documented_command_reproduces_the_committed_files_byte_for_byte(plan, tmp_path):
    # The whole campaign (30 CSV trials) takes about 2 s to regenerate: check every file.
    campaign, fmt = plan
    written = write_campaign(campaign, tmp_path / "sample_logs", fmt)
    committed = sorted(p.name for p in SAMPLE.iterdir() if p.name != "README.md")
    assert sorted(p.name for p in written) == committed
    for path in written:
        assert path.read_bytes() == (SAMPLE / path.name).read_bytes(), path.name


def test_sample_campaign_has_what_the_issue_asks(plan):
    campaign, _ = plan
    scenarios = campaign.scenarios
    regions = {s.body_region for s in scenarios}
    assert len(regions) >= 3 and "abdomen" in regions
    assert regions & {"skull_and_forehead", "hands_and_fingers"}  # a stiff region
    assert len({s.speed_rpm for s in scenarios}) >= 5
    assert {s.repetition for s in scenarios} == {1, 2}
    assert {s.online_observer for s in scenarios} == {"simple", "hosm"}
    assert len(scenarios) == len(regions) * 5 * 2
    total = sum(p.stat().st_size for p in SAMPLE.iterdir())
    assert total < 5_000_000  # bytes, the issue's bound
    config = load_campaign_config(SAMPLE / "campaign.toml")
    assert len(config.trials) == len(scenarios)  # CSV files carry no metadata of their own


def test_sample_trials_read_back_with_impacts_above_noise_and_aligned_clocks(plan):
    # Every file is accepted; the measured peak stands far above the 0.5 N device noise; the
    # reader's clock alignment recovers the twin's true offset; and at
    # least one trial exceeds its region's transient limit (the report must show a failure).
    campaign, _ = plan
    by_name = {s.name: s for s in campaign.scenarios}
    over_limit = 0
    count = 0
    for item in iter_campaign(SAMPLE):
        assert not isinstance(item, RejectedFile), item
        count += 1
        scenario = by_name[item.meta.trial_id]
        assert item.meta.body_region == scenario.body_region
        assert item.meta.online_observer == scenario.online_observer
        truth = simulate_trial(scenario, campaign.actuator, campaign.controller, campaign.observer)
        assert np.array_equal(item.force, truth.force)
        # 10 ms: the sample must be alignable (a bounce shifts one trial's correlation peak
        # by 6 ms); the alignment's own accuracy is tested in test_logs_align.py.
        assert item.clock_offset == pytest.approx(truth.truth.clock_offset, abs=0.010)
        assert item.force.max() > 100 * 0.5
        limit = iso.body_region(item.meta.body_region).transient_force_limit
        over_limit += item.force.max() > limit
    assert count == len(campaign.scenarios)
    assert over_limit >= 1


def test_sample_online_hosm_ran_with_the_campaigns_gain_and_meets_levants_bound(plan):
    # The [observer] table is what ran online: the offline HOSM with campaign.toml's gains
    # reproduces the logged online estimate to its rounding (4 decimals: 5e-5 N m, plus 1e-9
    # for float sums), and Table 2's N = 50 does not (it differs by newtons).
    # Levant's condition (observers.py, "Choice of N"): N >= max |d tau_d / dt| / J_hat on the
    # abdomen's first contacts at 2000 and 4000 rpm (the twin's true contact torque: about 160
    # and 355 rad/s^3, benchmarks/hosm_gain_study.py), so the HOSM is exact there and its peak
    # error is only its chattering (about 1.7 mN m x N = 0.7 N m standard deviation at N = 400,
    # 2 sigma on an 11 N m peak: 15 %), while the simple DOB's 2 Hz low-pass lags by more (the
    # paper's headline, Section 5.3: HOSM closer than simple).
    from dataclasses import replace

    from iso15066_report.logs import read_trial
    from iso15066_report.observers import run_observer
    from iso15066_report.pipeline import analyze_trial

    campaign, _ = plan
    config = load_campaign_config(SAMPLE / "campaign.toml")
    assert config.observer == campaign.observer
    by_name = {s.name: s for s in campaign.scenarios}
    for name in ("abdomen_02000rpm_r1", "abdomen_04000rpm_r1"):
        trial = read_trial(SAMPLE / f"{name}.csv", config)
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
