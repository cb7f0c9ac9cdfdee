"""Issue 14: a corrupt MCAP is not a truncated one, and the summary's message counts are
checked. Files are written here from the synthetic collision test of tests/logs_synth.py."""

from __future__ import annotations

import io
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap.writer import Writer

from logs_synth import synth_trial  # noqa: E402

from iso15066_report.errors import LogFormatError  # noqa: E402
from iso15066_report.io import read_trial, write_trial  # noqa: E402
from iso15066_report.io.recordings.mcap_io import scan_mcap  # noqa: E402


@pytest.fixture(scope="module")
def mcap_bytes(tmp_path_factory):
    folder = tmp_path_factory.mktemp("mcap")
    path = write_trial(synth_trial(), folder, "x", "ros2-mcap")[0]
    return path.read_bytes()


def _write(tmp_path, data: bytes, name: str = "x.mcap") -> Path:
    path = tmp_path / name
    path.write_bytes(data)
    return path


def test_a_flipped_byte_in_a_chunk_is_corrupt_not_truncated(tmp_path, mcap_bytes):
    data = bytearray(mcap_bytes)
    data[len(data) // 2] ^= 0xFF  # inside a chunk of the message data
    path = _write(tmp_path, bytes(data))
    scan = scan_mcap(path, ["/joint_states", "/force"])
    assert type(scan.error).__name__ == "CRCValidationError" and not scan.truncated
    # The part before the bad chunk would hold the start of the record, but a file that failed
    # a checksum is not salvaged, and its metadata is not used.
    with pytest.raises(LogFormatError, match=r"corrupt MCAP \(CRCValidationError.*at byte "
                                             r"\d+ of \d+.*nor its metadata is trusted"):
        read_trial(path)


def test_a_file_cut_at_its_end_is_truncated_and_salvageable(tmp_path, mcap_bytes):
    path = _write(tmp_path, mcap_bytes[: len(mcap_bytes) - 200])  # the footer is gone
    scan = scan_mcap(path, ["/joint_states", "/force"])
    assert scan.error is not None and scan.truncated and scan.summary_counts is None
    trial = read_trial(path)  # every message is intact: salvaged with a warning
    assert any("truncated MCAP" in w and "salvaged" in w for w in trial.warnings)


def test_a_file_cut_anywhere_after_its_header_is_truncated_never_corrupt(tmp_path, mcap_bytes):
    # Cut inside a chunk, the chunk's declared length runs past the end of the file (the
    # reader's record limit is the file size: RecordLengthLimitExceeded); cut between records,
    # the next read meets the end. Both are a cut file: "truncated" (salvaged when the intact
    # part holds a complete impact, else rejected as truncated), never "corrupt".
    path = tmp_path / "x.mcap"
    size = len(mcap_bytes)
    kinds = set()
    for k in range(1, 40):
        path.write_bytes(mcap_bytes[: 64 + (size - 64) * k // 40])
        scan = scan_mcap(path, ["/joint_states", "/force"])
        assert scan.error is not None and scan.truncated, (k, scan.error)
        kinds.add(type(scan.error).__name__)
        try:
            read_trial(path)
        except LogFormatError as error:
            assert "truncated" in str(error) and "corrupt" not in str(error), str(error)
    assert "RecordLengthLimitExceeded" in kinds  # some cuts do fall inside a chunk


def test_a_chunk_length_too_long_in_a_complete_file_is_corrupt(tmp_path, mcap_bytes):
    # The same error in a file whose summary is intact is not a cut: corrupt, rejected.
    from mcap.reader import make_reader

    data = bytearray(mcap_bytes)
    with io.BytesIO(mcap_bytes) as stream:
        chunk_offset = make_reader(stream).get_summary().chunk_indexes[0].chunk_start_offset
    data[chunk_offset + 1: chunk_offset + 9] = (len(data) * 4).to_bytes(8, "little")
    path = _write(tmp_path, bytes(data))
    scan = scan_mcap(path, ["/joint_states", "/force"])
    assert type(scan.error).__name__ == "RecordLengthLimitExceeded" and not scan.truncated
    with pytest.raises(LogFormatError, match=r"corrupt MCAP \(RecordLengthLimitExceeded"):
        read_trial(path)


def test_a_bad_header_is_corrupt(tmp_path, mcap_bytes):
    data = bytearray(mcap_bytes)
    data[20] ^= 0xFF  # inside the header's profile string
    with pytest.raises(LogFormatError, match="corrupt MCAP|not a readable MCAP"):
        read_trial(_write(tmp_path, bytes(data)))


def _rewritten(data: bytes, extra_force_messages: int) -> bytes:
    """The same messages, but the summary statistics count more on /force than were written
    (what inner record lengths that skip messages look like to a reader)."""
    reader = make_reader(io.BytesIO(data))
    out = io.BytesIO()
    writer = Writer(out)
    writer.start(profile="ros2", library="test")
    ids: dict[int, int] = {}
    for schema, channel, message in reader.iter_messages():
        if channel.id not in ids:
            schema_id = writer.register_schema(schema.name, schema.encoding, schema.data)
            ids[channel.id] = writer.register_channel(channel.topic, channel.message_encoding,
                                                      schema_id)
        writer.add_message(ids[channel.id], message.log_time, message.data,
                           message.publish_time, message.sequence)
    force = next(new for old, new in ids.items()
                 if reader.get_summary().channels[old].topic == "/force")
    writer._Writer__statistics.channel_message_counts[force] += extra_force_messages
    writer.finish()
    return out.getvalue()


def test_summary_message_counts_must_match_what_was_read(tmp_path, mcap_bytes):
    intact = _write(tmp_path, _rewritten(mcap_bytes, 0), "intact.mcap")
    scan = scan_mcap(intact, ["/joint_states", "/force"])
    assert scan.error is None and scan.summary_counts == scan.message_counts
    short = _write(tmp_path, _rewritten(mcap_bytes, 5), "short.mcap")
    read = scan_mcap(short, ["/force"]).message_counts["/force"]
    with pytest.raises(LogFormatError, match=rf"summary lists {read + 5} messages on '/force' but "
                                             rf"{read} were read"):
        read_trial(short)


def test_a_flat_force_names_the_topic_the_field_and_the_mapping_key(tmp_path, mcap_bytes):
    # The new user's stumble: force in wrench.force.z read as force_axis = "x" (flat, 0 N).
    from iso15066_report.io import CampaignConfig, Mapping

    path = _write(tmp_path, mcap_bytes)
    config = CampaignConfig(mapping=Mapping(force_axis="x"))
    with pytest.raises(LogFormatError, match=r"never rises above its noise.*read "
                       r"wrench\.force\.x of topic '/force'; \[mapping\] force_axis \(now 'x'"):
        read_trial(path, config)
