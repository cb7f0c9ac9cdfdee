"""The streaming MCAP reader: batch boundaries, compressed chunks, files without a summary,
and memory bounded by the decoded arrays, not by the file (issue 13)."""

from __future__ import annotations

import hashlib
import io
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
from mcap.writer import CompressionType, Writer

from logs_synth import synth_trial  # noqa: E402

from iso15066_report.io.recordings import columns
from iso15066_report.io import read_trial, write_trial  # noqa: E402
from iso15066_report.io.recordings.columns import GrowingColumn  # noqa: E402
from iso15066_report.io.recordings.mcap_io import CHUNK_SIZE, scan_mcap  # noqa: E402
from iso15066_report.io.recordings.metadata import METADATA_NAME  # noqa: E402
from iso15066_report.io.campaign.reader import decode_file  # noqa: E402


@pytest.fixture(scope="module")
def trial():
    return synth_trial(duration=1.5, clock_offset=0.03)


def _small_batches(monkeypatch, size):
    monkeypatch.setattr(columns, "BATCH", size)


@pytest.mark.parametrize("fmt", ["ros2-mcap", "json-mcap"])
def test_reading_in_small_batches_gives_the_same_trial(tmp_path, trial, fmt, monkeypatch):
    # 1500 control and 3000 force messages in batches of 7 (no divisor of either): every batch
    # boundary falls somewhere else, the arrays must still be bit-identical.
    path = write_trial(trial, tmp_path, "x", fmt)[0]
    whole = read_trial(path, align=False)
    _small_batches(monkeypatch, 7)
    assert read_trial(path, align=False) == whole


def test_a_later_batch_with_another_layout_falls_back_for_that_batch_only(tmp_path, monkeypatch):
    # Message 9 (in the third batch of 4) gets a longer frame_id: that batch goes through
    # rosbags, the others through the vectorised decoder; the values are the same.
    import dataclasses

    from iso15066_report.io.recordings.cdr_stream import schema_typestore
    from iso15066_report.io.recordings.mcap_ros2 import decode_topic

    trial = synth_trial(duration=0.2)
    path = write_trial(trial, tmp_path, "x", "ros2-mcap")[0]
    raw = scan_mcap(path, ["/joint_states"]).topics["/joint_states"]
    before = decode_topic(str(path), raw, "fast")
    store = schema_typestore(raw.schema_name, raw.schema_data.decode())
    message = store.deserialize_cdr(raw.data[9], raw.schema_name)
    changed = dataclasses.replace(message, header=dataclasses.replace(message.header, frame_id="base_link"))
    raw.data[9] = store.serialize_cdr(changed, raw.schema_name)
    _small_batches(monkeypatch, 4)
    after = decode_topic(str(path), raw, "fast")
    np.testing.assert_array_equal(after[0], before[0])
    for key in before[2]:
        np.testing.assert_array_equal(after[2][key], before[2][key])


def test_joint_names_that_change_in_a_later_batch_name_the_message(tmp_path, monkeypatch):
    import dataclasses

    from iso15066_report.errors import LogFormatError
    from iso15066_report.io.recordings.cdr_stream import schema_typestore
    from iso15066_report.io.recordings.mcap_ros2 import decode_topic

    trial = synth_trial(duration=0.2)
    path = write_trial(trial, tmp_path, "x", "ros2-mcap")[0]
    raw = scan_mcap(path, ["/joint_states"]).topics["/joint_states"]
    store = schema_typestore(raw.schema_name, raw.schema_data.decode())
    message = store.deserialize_cdr(raw.data[11], raw.schema_name)
    raw.data[11] = store.serialize_cdr(dataclasses.replace(message, name=["motor", "elbow"]), raw.schema_name)
    _small_batches(monkeypatch, 4)
    with pytest.raises(LogFormatError, match=r"message 11: joint names \['motor', 'elbow'\] differ"):
        decode_topic(str(path), raw, "fast")


def _recompressed(path: Path, compression: CompressionType, chunk_size: int = CHUNK_SIZE) -> bytes:
    """The same records written again with ``compression`` chunks (as rosbag2 records them)."""
    scan = scan_mcap(path)
    out = io.BytesIO()
    writer = Writer(out, chunk_size=chunk_size, compression=compression)
    writer.start(profile=scan.profile, library="test")
    writer.add_metadata(METADATA_NAME, scan.metadata[METADATA_NAME])
    ids = {}
    for topic, raw in scan.topics.items():
        schema = writer.register_schema(raw.schema_name, raw.schema_encoding, raw.schema_data)
        ids[topic] = writer.register_channel(topic, raw.message_encoding, schema)
    # file order: merge by log time, control first on ties (as our writer does)
    merged = sorted(
        (t, k, i, topic) for k, (topic, raw) in enumerate(scan.topics.items()) for i, t in enumerate(raw.log_times)
    )
    for log_time, _, index, topic in merged:
        writer.add_message(ids[topic], log_time, scan.topics[topic].data[index], log_time)
    writer.finish()
    return out.getvalue()


@pytest.mark.parametrize("compression", [CompressionType.ZSTD, CompressionType.LZ4])
@pytest.mark.parametrize("fmt", ["ros2-mcap", "json-mcap"])
def test_zstd_and_lz4_chunks_read_to_the_same_trial(tmp_path, trial, fmt, compression):
    path = write_trial(trial, tmp_path, "plain", fmt)[0]
    packed = tmp_path / "packed.mcap"
    packed.write_bytes(_recompressed(path, compression, chunk_size=16 * 1024))
    assert packed.stat().st_size < path.stat().st_size  # really compressed
    back = read_trial(packed, align=False)
    expected = read_trial(path, align=False)
    assert back.replace(meta=expected.meta) == expected
    assert back.meta.sha256 == hashlib.sha256(packed.read_bytes()).hexdigest()


def test_summary_counts_are_read_and_a_truncated_file_has_none(tmp_path, trial):
    path = write_trial(trial, tmp_path, "x", "ros2-mcap")[0]
    scan = scan_mcap(path)
    assert scan.summary_counts == {"/joint_states": trial.t.size, "/force": trial.force_t.size}
    assert scan.message_counts == scan.summary_counts
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    scan = scan_mcap(cut)
    assert scan.summary_counts is None and scan.error is not None
    assert scan.sha256 == hashlib.sha256(cut.read_bytes()).hexdigest()  # the whole file hashed


def test_growing_column_outgrows_a_wrong_capacity_hint():
    column = GrowingColumn(np.float64, capacity=3)
    for start in range(0, 1000, 7):
        column.extend(np.arange(start, min(start + 7, 1000), dtype=np.float64))
    values = column.finish()
    np.testing.assert_array_equal(values, np.arange(1000.0))
    assert values.flags.owndata and values.base is None  # cut to its length, not a view


def test_reading_holds_the_decoded_arrays_not_the_file(tmp_path):
    # 20 s: 20 000 JointState + 40 000 WrenchStamped messages, a 7 MB file. The old reader
    # held the file's bytes plus one bytes object per message (25 MB); streaming holds the
    # decoded arrays, one batch of undecoded messages per topic and one chunk (as bytes and as
    # the mcap library's record objects, about 5x its size).
    trial = synth_trial(duration=20.0, contact_time=5.0)
    path = write_trial(trial, tmp_path, "x", "ros2-mcap")[0]
    tracemalloc.start()
    try:
        log = decode_file(path)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    arrays = [log.trial.t, log.trial.force_t, log.trial.motor_position, log.trial.motor_torque,
              log.trial.force, log.trial.motor_velocity, log.trial.load_position,
              log.trial.online_estimate]
    decoded = sum(a.nbytes for a in arrays if a is not None)
    largest_message = 200  # [bytes] a 2-joint JointState record is 160 bytes
    allowance = 2 * columns.BATCH * largest_message + 6 * CHUNK_SIZE
    assert peak < 1.5 * decoded + allowance, (peak, decoded)
    assert peak < path.stat().st_size  # less than the file, let alone 2x it
