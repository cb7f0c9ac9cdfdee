"""The sample's nine chest trials as a campaign of their own (issue 27's red-team cases).

Issue 27's cases were first built on the sample's skull (PASS at 400 rpm); issue 22 point 4
makes a head contact point with an operating speed not permissible (the sample's skull is for
information only), so they stand on the chest, a region a cobot may touch:

2450, 3500 and 4550 rpm, three repetitions each. Every 2450 rpm trial passes (first impacts
192.3-197.2 N, re-impacts 209.8-215.6 N, their highest peaks); at 3500 rpm two of the three
fail on their first impact (277.5 and 276.2 N + U = 5 N > 280 N), at 4550 rpm all three. The
first-impact line gives 3408 rpm; the highest-peak line fails lack of fit (the 2450 rpm
re-impacts lie above it), so the speed stands on tested speeds: capped at 2450 rpm (all trials
pass; one-sample tolerance bound 228.2 N <= 275 N). With only the chest's operating speed
(2450 rpm) in ``[application]`` the campaign PASSes at 2450 rpm: each mutation of a test is then
the only reason it does not.

:func:`region_campaign` makes the same from another region of the sample (the abdomen: 4000,
5700, 7500 rpm, PASS at 4000 rpm on the first-impact line's 5223 rpm), for a case the chest's
recordings cannot show.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any, Callable

import tomli_w


from campaign_subset import subset_campaign  # noqa: E402

SAMPLE = Path(__file__).resolve().parents[1] / "sample_logs"
SPEEDS = (2450, 3500, 4550)
STEMS = [f"chest_{v:05d}rpm_r{r}" for v in SPEEDS for r in (1, 2, 3)]
#: The two 3500 rpm trials that fail (first impact 277.5 N and 276.2 N, guarded limit 275 N).
FAILING = ("chest_03500rpm_r1", "chest_03500rpm_r3")
#: The sample's tested speeds [rpm] of each region and its operating speed (the lowest).
SAMPLE_SPEEDS = {"chest": SPEEDS, "abdomen": (4000, 5700, 7500), "pelvis": (3850, 5500, 7200)}


def edit_config(folder: Path, change: Callable[[dict[str, Any]], None]) -> None:
    """Apply ``change`` to ``folder/campaign.toml`` parsed as a dict and write it back."""
    path = folder / "campaign.toml"
    config = tomllib.loads(path.read_text(encoding="utf-8"))
    change(config)
    path.write_text(tomli_w.dumps(config), encoding="utf-8")


def region_campaign(folder: Path, region: str, stems: list[str] | None = None) -> Path:
    """``folder`` with the sample's trials of ``region`` (``stems``, default all nine) and a
    campaign.toml whose application names that region alone, at its lowest tested speed."""
    speeds = SAMPLE_SPEEDS[region]
    every = [f"{region}_{v:05d}rpm_r{r}" for v in speeds for r in (1, 2, 3)]
    subset_campaign(SAMPLE, folder, every if stems is None else stems)

    def only_region(config: dict[str, Any]) -> None:
        config["application"]["regions"] = {region: {"operating_speed_rpm": float(speeds[0])}}

    edit_config(folder, only_region)
    return folder


def chest_campaign(folder: Path, stems: list[str] | None = None) -> Path:
    """``folder`` with the chest trials ``stems`` (default all nine) and a campaign.toml whose
    application names the chest alone (operating speed 2450 rpm)."""
    return region_campaign(folder, "chest", stems)


def drop_rows(folder: Path, stems: tuple[str, ...]) -> None:
    """Remove the ``[trials]`` rows of ``stems`` (their files moved or deleted by the test)."""
    def drop(config: dict[str, Any]) -> None:
        for stem in stems:
            config["trials"].pop(f"{stem}.mcap")

    edit_config(folder, drop)


def cut_trial(folder: Path, stem: str, end_time: float, chunk_size: int | None = None) -> None:
    """Rewrite ``folder/STEM.mcap`` as a valid MCAP (zstd, as the sample) that ends at
    ``end_time`` [s] on the control clock: control samples and the force samples whose time on
    the control clock (the aligned clock offset added) is at most ``end_time``. With
    ``chunk_size`` [bytes] the chunks are that small (so a cut file can be salvaged)."""
    import numpy as np

    from iso15066_report.io import load_campaign_config, read_trial
    from iso15066_report.io.recordings.mcap_io import ROSBAG2_CHUNK_SIZE
    from iso15066_report.io.recordings.writer import write_trial

    path = folder / f"{stem}.mcap"
    trial = read_trial(path, load_campaign_config(folder / "campaign.toml"))
    keep = trial.t <= end_time
    kept = {name: None if getattr(trial, name) is None else getattr(trial, name)[keep]
            for name in ("t", "motor_position", "motor_torque", "motor_velocity",
                         "load_position", "online_estimate")}
    on_control = trial.force_t + (trial.clock_offset or 0.0)
    force = np.flatnonzero(on_control <= end_time)
    write_trial(trial.replace(**kept, force_t=trial.force_t[force], force=trial.force[force],
                              clock_offset=None, warnings=()),
                folder, stem, compression="zstd", chunk_size=chunk_size or ROSBAG2_CHUNK_SIZE)


def first_impact(analysis: Any, stem: str) -> tuple[float, float]:
    """(onset, end) [s, control clock] of the first impact of trial ``stem`` in ``analysis``."""
    row = next(t for t in analysis.trials if t.trial_id == stem)
    return row.impacts[0].onset_time, row.impacts[0].end_time
