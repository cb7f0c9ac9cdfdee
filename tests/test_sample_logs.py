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
