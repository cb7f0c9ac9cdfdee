"""The sample's nine skull trials as a campaign of their own (issue 27's red-team cases).

The skull of sample_logs is the campaign's limiting region: 300, 400 and 500 rpm, three
repetitions each; every trial passes at 300 and 400 rpm, two of the three fail at 500 rpm on
their re-impact (126.3 and 125.9 N + U = 5 N > 130 N), so the fit's 645 rpm is capped at
400 rpm. With only the skull's operating speed (400 rpm) in ``[application]`` the campaign
PASSes at 400 rpm: each mutation of a test is then the only reason it does not.
"""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path
from typing import Any, Callable

import tomli_w

sys.path.insert(0, str(Path(__file__).resolve().parent))  # collected with --import-mode=importlib

from campaign_subset import subset_campaign  # noqa: E402

SAMPLE = Path(__file__).resolve().parents[1] / "sample_logs"
SPEEDS = (300, 400, 500)
STEMS = [f"skull_and_forehead_{v:05d}rpm_r{r}" for v in SPEEDS for r in (1, 2, 3)]
#: The two trials that fail (re-impact 126.3 N and 125.9 N, guarded limit 125 N).
FAILING = ("skull_and_forehead_00500rpm_r2", "skull_and_forehead_00500rpm_r3")


def edit_config(folder: Path, change: Callable[[dict[str, Any]], None]) -> None:
    """Apply ``change`` to ``folder/campaign.toml`` parsed as a dict and write it back."""
    path = folder / "campaign.toml"
    config = tomllib.loads(path.read_text(encoding="utf-8"))
    change(config)
    path.write_text(tomli_w.dumps(config), encoding="utf-8")


def skull_campaign(folder: Path, stems: list[str] | None = None) -> Path:
    """``folder`` with the skull trials ``stems`` (default all nine) and a campaign.toml whose
    application names the skull alone (operating speed 400 rpm)."""
    subset_campaign(SAMPLE, folder, STEMS if stems is None else stems)

    def only_skull(config: dict[str, Any]) -> None:
        config["application"]["regions"] = {"skull_and_forehead": {"operating_speed_rpm": 400.0}}

    edit_config(folder, only_skull)
    return folder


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

    from iso15066_report.logs import load_campaign_config, read_trial
    from iso15066_report.logs.mcap_io import ROSBAG2_CHUNK_SIZE
    from iso15066_report.logs.writer import write_trial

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
