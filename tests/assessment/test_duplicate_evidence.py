"""Issue 27 point 8: one recording counted twice never raises a speed or PASSes.

Built from the sample's chest (tests/chest_campaign.py, PASS at 2450 rpm): copies of its trials
under new names with a millinewton of force noise (what the red team did to the chest: 18 such
copies raised it from 3408 to 3442 rpm), a pressure map named by trials of two speeds, and a
file with two conflicting ``iso15066`` metadata records.
"""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any

import numpy as np
import pytest


from chest_campaign import STEMS, chest_campaign, edit_config  # noqa: E402

from iso15066_report.assessment.trials.duplicate_evidence import (MIN_DUPLICATE_CORRELATION,
                                                                  force_correlation)
from iso15066_report.assessment.campaign.pipeline import analyze  # noqa: E402
from iso15066_report.io import load_campaign_config, read_trial  # noqa: E402
from iso15066_report.io.recordings.mcap_io import ROSBAG2_CHUNK_SIZE  # noqa: E402
from iso15066_report.io.recordings.writer import write_trial  # noqa: E402
from iso15066_report.report.blocker_words import blocker_words

SOURCE = "chest_02450rpm_r1"


def _kinds(analysis) -> list[str]:
    return sorted(b.kind for b in analysis.overall.blockers)


def _copy(folder: Path, stem: str, repetition: int, rng: np.random.Generator,
          control_noise: float = 0.0) -> str:
    """A copy of trial ``stem`` as repetition ``repetition``: its metadata and [trials] row say
    so, its force gets 1 mN of normal noise, its motor position ``control_noise`` [rad]."""
    config = load_campaign_config(folder / "campaign.toml")
    trial = read_trial(folder / f"{stem}.mcap", config, align=False)
    name = stem.rsplit("_r", 1)[0] + f"_r{repetition}"
    start = trial.meta.start_time_ns + repetition * 60 * 10**9  # a minute per repetition
    meta = trial.meta.__class__(**{**trial.meta.__dict__, "trial_id": name,
                                   "repetition": repetition, "source_file": f"{name}.mcap",
                                   "start_time_ns": start})
    copy = trial.replace(meta=meta, warnings=(),
                         force=trial.force + rng.normal(0.0, 1e-3, trial.force.size),
                         motor_position=trial.motor_position
                         + rng.normal(0.0, control_noise, trial.t.size) * (control_noise > 0))
    write_trial(copy, folder, name, compression="zstd", chunk_size=ROSBAG2_CHUNK_SIZE)

    def add_row(c: dict[str, Any]) -> None:
        # the row says what the copy's own record says (no [trials] conflict)
        row = dict(c["trials"][f"{stem}.mcap"], repetition=repetition, trial_id=name,
                   start_time_ns=start)
        c["trials"][f"{name}.mcap"] = row

    edit_config(folder, add_row)
    return f"{name}.mcap"


def test_independent_repetitions_correlate_below_the_duplicate_threshold():
    # The threshold's reason: the sample's chest repetitions (same speed, independent noise
    # and clock offsets), index by index, stay far below 0.99999 (the sample's highest
    # same-index value over all 36 trials is 0.9987, chest 3500 rpm).
    folder = Path(__file__).resolve().parents[2] / "sample_logs"
    config = load_campaign_config(folder / "campaign.toml")
    forces = {s: read_trial(folder / f"{s}.mcap", config, align=False).force for s in STEMS}
    highest = max(force_correlation(forces[a], forces[b]) or -1.0
                  for a, b in itertools.combinations(STEMS, 2))
    assert highest < 0.999 < MIN_DUPLICATE_CORRELATION


def test_copies_with_a_millinewton_of_noise_are_one_recording(tmp_path):
    folder = chest_campaign(tmp_path / "c")
    rng = np.random.default_rng(27)
    same_control = _copy(folder, SOURCE, 4, rng)  # control byte-equal
    other_control = _copy(folder, SOURCE, 5, rng, control_noise=1e-9)  # force correlation
    analysis = analyze(folder)
    duplicates = [b for b in analysis.overall.blockers if b.kind == "duplicate_recording"]
    assert len(duplicates) == 1 and analysis.overall.verdict == "INCOMPLETE"
    message = blocker_words(duplicates[0])
    for name in (f"{SOURCE}.mcap", same_control, other_control):
        assert name in message
    assert "correlating at 1.0000000 and byte-equal control records" in message
    assert "correlating at 1.0000000;" in message or message.count("correlating at") == 2
    # the copies are read and assessed (not rejected: their bytes differ), and they would
    # otherwise count as 5 repetitions at 2450 rpm
    assert not analysis.rejected and len(analysis.trials) == 11
    assert not any(t.flags for t in analysis.trials)


def test_one_pressure_map_for_trials_of_two_speeds_is_a_finding(tmp_path):
    folder = chest_campaign(tmp_path / "c")
    stem = "chest_03500rpm_r2"
    (folder / f"{stem}.pressure.csv").unlink()
    # the file's own record names the 2450 rpm trial's map (an MCAP's record is its metadata)
    config = load_campaign_config(folder / "campaign.toml")
    trial = read_trial(folder / f"{stem}.mcap", config, align=False)
    meta = trial.meta.__class__(**{**trial.meta.__dict__,
                                   "pressure_map": f"{SOURCE}.pressure.csv"})
    write_trial(trial.replace(meta=meta, warnings=()), folder, stem, compression="zstd",
                chunk_size=ROSBAG2_CHUNK_SIZE)
    edit_config(folder, lambda c: c["trials"][f"{stem}.mcap"].update(
        pressure_map=f"{SOURCE}.pressure.csv"))
    analysis = analyze(folder)
    assert next(t for t in analysis.trials if t.trial_id == stem).pressure_map.file \
        == f"{SOURCE}.pressure.csv"
    assert _kinds(analysis) == ["shared_pressure_map"]
    message = blocker_words(analysis.overall.blockers[0])
    assert "2450, 3500 rpm" in message and f"{SOURCE}.pressure.csv" in message
    assert analysis.overall.verdict == "INCOMPLETE"


def test_a_second_conflicting_metadata_record_rejects_the_file(tmp_path):
    from mcap.reader import make_reader
    from mcap.writer import Writer

    folder = chest_campaign(tmp_path / "c", [SOURCE])
    path = folder / f"{SOURCE}.mcap"
    with path.open("rb") as stream:
        reader = make_reader(stream)
        (record,) = [m for m in reader.iter_metadata() if m.name == "iso15066"]
        summary = reader.get_summary()
        messages = list(reader.iter_messages())
    out = folder / "two_records.mcap"

    def write(second: dict[str, str]) -> None:
        with out.open("wb") as stream:
            writer = Writer(stream)
            writer.start(profile="ros2")
            writer.add_metadata("iso15066", dict(record.metadata))
            writer.add_metadata("iso15066", second)
            ids = {}
            for schema in summary.schemas.values():
                ids[schema.id] = writer.register_schema(schema.name, schema.encoding, schema.data)
            for channel in summary.channels.values():
                writer.register_channel(channel.topic, channel.message_encoding,
                                        ids[channel.schema_id], channel.metadata)
            for _, channel, message in messages:
                writer.add_message(channel.id, message.log_time, message.data,
                                   message.publish_time, message.sequence)
            writer.finish()

    config = load_campaign_config(folder / "campaign.toml")
    write(dict(record.metadata))  # the same record twice: harmless
    assert read_trial(out, config).meta.speed_rpm == 2450.0
    write({**record.metadata, "speed_rpm": "3500.0"})  # which speed is true?
    with pytest.raises(Exception, match="two different 'iso15066' metadata records"):
        read_trial(out, config)
