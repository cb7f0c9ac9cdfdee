"""Real-world MCAP files (the MCAP project's conformance set, two rosbag2 recordings) through
our reader layer: every one is read without a low-level error, the message counts and bytes
match the conformance expectations, and since none holds trial signals each read ends in our
LogFormatError naming the missing topics."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from iso15066_report.errors import LogFormatError
from iso15066_report.io import Mapping, read_trial
from iso15066_report.io.recordings.mcap_io import scan_mcap

# A copy of ../shared/external (SOURCE.md files inside give provenance and licences), kept in
# the repository so CI reads the same files.
EXTERNAL = Path(__file__).resolve().parents[1] / "logs_external"
CONFORMANCE = sorted((EXTERNAL / "mcap-conformance").rglob("*.mcap"))
BAGS = sorted((EXTERNAL / "ros2-bags").rglob("*.mcap"))



def test_the_vendored_real_world_files_are_all_there() -> None:
    # tests/logs_external/SOURCE.md: the conformance suite as copied (all five record
    # families) and the two rosbag2 recordings; a lost copy must fail, not skip the tests.
    assert len(CONFORMANCE) >= 300 and len(BAGS) == 2


def _expected(json_path: Path) -> tuple[dict[str, list[tuple[int, bytes]]], int]:
    """Messages per topic (log time, data) and the metadata-record count of a conformance .json."""
    records = json.loads(json_path.read_text())["records"]
    topics: dict[int, str] = {}
    messages: dict[str, list[tuple[int, bytes]]] = {}
    metadata = 0
    for record in records:
        fields = dict(record["fields"])
        if record["type"] == "Channel":
            topics[int(fields["id"])] = fields["topic"]
            messages.setdefault(fields["topic"], [])
        elif record["type"] == "Message":
            topic = topics[int(fields["channel_id"])]
            messages[topic].append((int(fields["log_time"]), bytes(int(b) for b in fields["data"])))
        elif record["type"] == "Metadata":
            metadata += 1
    return messages, metadata


def test_conformance_files_scan_to_the_expected_messages_and_metadata():
    # Expected values: the conformance .json written by the MCAP project for each file.
    assert len(CONFORMANCE) == 342  # SOURCE.md: 171 current + 171 legacy pad variants
    for path in CONFORMANCE:
        expected, metadata_count = _expected(path.with_suffix(".json"))
        scan = scan_mcap(path)
        assert scan.error is None, path
        assert scan.message_counts == {t: len(m) for t, m in expected.items()}, path
        for topic, messages in expected.items():
            if messages:
                got = list(zip(scan.topics[topic].log_times, scan.topics[topic].data))
                assert got == messages, path
        assert len(scan.metadata) == min(metadata_count, 1), path


def _families() -> dict[str, list[Path]]:
    """The files by record family (the conformance suite's folders: NoData, OneMessage, ...,
    current and legacy-pad alike) and the two rosbag2 recordings as one more family."""
    families: dict[str, list[Path]] = {}
    for path in CONFORMANCE:
        families.setdefault(path.parent.name, []).append(path)
    families["ros2-bags"] = list(BAGS)
    return families


FAMILIES = _families()


def test_the_families_hold_every_file() -> None:
    assert sorted(FAMILIES) == ["NoData", "OneAttachment", "OneMessage", "OneMetadata",
                                "TenMessages", "ros2-bags"]
    assert sum(len(paths) for paths in FAMILIES.values()) == len(CONFORMANCE) + len(BAGS)


@pytest.mark.parametrize("family", sorted(FAMILIES))
def test_foreign_files_are_rejected_naming_the_missing_topics(family):
    """One test per record family (not one per file): each file of it is refused with our
    LogFormatError naming the file and the missing topics, never a wrapped low-level error."""
    wrong = []
    for path in FAMILIES[family]:
        try:
            read_trial(path)
        except LogFormatError as caught:
            text = str(caught)
            if not (text.startswith(str(path)) and "missing topics '/joint_states', '/force'"
                    in text and caught.__cause__ is None):
                wrong.append(f"{path.name}: {text}")
        else:
            wrong.append(f"{path.name}: read without an error")
    assert wrong == []


def test_rosbag2_recordings_count_and_name_their_topics():
    # metadata.yaml of each recording (SOURCE.md): cdr_test 3 + 4, talker 20 messages.
    counts = {}
    for path in BAGS:
        counts[path.name] = scan_mcap(path).message_counts
    assert counts["cdr_test_0.mcap"] == {"/test_topic": 3, "/array_topic": 4}
    assert sum(counts["talker.mcap"].values()) == 20
    with pytest.raises(LogFormatError, match=r"topics in the file: /array_topic, /test_topic"):
        read_trial(next(p for p in BAGS if p.name == "cdr_test_0.mcap"))


def test_rosbag2_topics_mapped_to_our_signals_fail_on_the_message_type():
    # Pointing the mapping at real topics of another type gives our error naming the type.
    path = next(p for p in BAGS if p.name == "cdr_test_0.mcap")
    mapping = Mapping(control_topic="/array_topic", force_topic="/test_topic")
    from iso15066_report.io import CampaignConfig

    with pytest.raises(LogFormatError, match=r"holds test_msgs/msg/Arrays .*expected sensor_msgs/msg/JointState"):
        read_trial(path, CampaignConfig(mapping=mapping))


def test_zstd_chunked_talker_recording_decodes_through_the_library_path():
    # talker.mcap: zstd chunks, std_msgs/String; our scan decompresses, rosbags decodes the CDR
    # with the definition embedded in the file ("Hello, world! N" per rosbag2's talker demo).
    path = next(p for p in BAGS if p.name == "talker.mcap")
    scan = scan_mcap(path, ["/topic"])
    raw = scan.topics["/topic"]
    from iso15066_report.io.recordings.cdr_stream import schema_typestore

    store = schema_typestore(raw.schema_name, raw.schema_data.decode())
    texts = [store.deserialize_cdr(d, raw.schema_name).data for d in raw.data]
    assert texts and all(text.startswith("Hello, world! ") for text in texts)
    numbers = [int(text.rsplit(" ", 1)[1]) for text in texts]
    assert numbers == sorted(numbers) and np.all(np.diff(numbers) == 1)
