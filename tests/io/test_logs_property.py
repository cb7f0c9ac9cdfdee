"""Robustness: corrupted bytes, truncation at every chunk boundary and shuffled timestamps.

Whatever is done to a valid file, the reader either returns a valid Trial or raises our
LogFormatError naming the file: never a struct.error, McapError or other low-level exception.
Salvage policy (reader.py): a truncated file whose intact part holds a complete impact is read
with a warning; otherwise it is rejected.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from mcap.reader import make_reader

from logs_synth import synth_trial  # noqa: E402

from iso15066_report.errors import LogFormatError  # noqa: E402
from iso15066_report.io import CampaignConfig, Trial, TrialEntry, read_trial, write_trial  # noqa: E402
from iso15066_report.io.recordings.mapping import DEFAULT_MAPPING  # noqa: E402
from iso15066_report.io.recordings.mcap_json import write_json_mcap  # noqa: E402
from iso15066_report.io.recordings.mcap_ros2 import write_ros2_mcap  # noqa: E402

SMALL_CHUNKS = 16 * 1024  # [bytes] many chunk boundaries in a short file
TRIAL = synth_trial(duration=1.6, contact_time=0.3, seed=5)  # impact over by about 0.55 s
FILES = {
    ("ros2", True): write_ros2_mcap(TRIAL, DEFAULT_MAPPING, chunk_size=SMALL_CHUNKS),
    ("ros2", False): write_ros2_mcap(TRIAL, DEFAULT_MAPPING, chunk_size=SMALL_CHUNKS, enable_crcs=False),
    ("json", True): write_json_mcap(TRIAL, DEFAULT_MAPPING, chunk_size=SMALL_CHUNKS),
    ("json", False): write_json_mcap(TRIAL, DEFAULT_MAPPING, chunk_size=SMALL_CHUNKS, enable_crcs=False),
}
SETTINGS = settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                    HealthCheck.function_scoped_fixture])


def _outcome(path: Path) -> Trial | LogFormatError:
    """Read ``path``; a returned Trial must be valid, an error must be ours and name the file."""
    try:
        trial = read_trial(path)
    except LogFormatError as error:
        assert str(error).startswith(str(path))
        return error
    for name in ("t", "motor_position", "motor_torque", "force_t", "force"):
        assert np.all(np.isfinite(getattr(trial, name))), name
    assert np.all(np.diff(trial.t) > 0) and np.all(np.diff(trial.force_t) > 0)
    assert trial.clock_offset is not None and np.isfinite(trial.clock_offset)
    return trial


def _chunk_boundaries(data: bytes) -> list[int]:
    summary = make_reader(io.BytesIO(data)).get_summary()
    offsets = set()
    for index in summary.chunk_indexes:
        offsets.add(index.chunk_start_offset)
        offsets.add(index.chunk_start_offset + index.chunk_length)
    return sorted(offsets)


@pytest.mark.parametrize("kind", ["ros2", "json"])
def test_truncation_at_every_chunk_boundary_salvages_or_rejects(tmp_path, kind):
    data = FILES[(kind, True)]
    boundaries = _chunk_boundaries(data)
    assert len(boundaries) > 20
    path = tmp_path / "cut.mcap"
    salvaged, rejected = [], []
    for offset in boundaries:
        path.write_bytes(data[:offset])
        outcome = _outcome(path)
        if isinstance(outcome, Trial):
            salvaged.append(offset)
            # what survived is exactly the original's beginning, and the cut is reported
            assert outcome.t.size <= TRIAL.t.size
            np.testing.assert_array_equal(outcome.force, TRIAL.force[: outcome.force.size])
            np.testing.assert_array_equal(outcome.t, TRIAL.t[: outcome.t.size])
            assert any("salvaged the intact part" in w for w in outcome.warnings)
        else:
            rejected.append(offset)
    # Cut before the impact has ended: rejected. Cut after: salvaged. Monotonic in the offset.
    assert rejected and salvaged and max(rejected) < min(salvaged)


def test_salvaged_trial_warns_and_cut_inside_the_impact_is_rejected(tmp_path):
    data = FILES[("ros2", True)]
    path = tmp_path / "cut.mcap"
    path.write_bytes(data[: int(len(data) * 0.8)])  # the impact is over at about 35 % of the file
    trial = read_trial(path)
    assert trial.t.size < TRIAL.t.size
    (warning,) = trial.warnings
    assert "truncated MCAP" in warning and "the impact is complete" in warning
    path.write_bytes(data[: int(len(data) * 0.25)])  # inside the impact
    with pytest.raises(LogFormatError, match=r"truncated MCAP .* does not hold a complete impact"):
        read_trial(path)


@SETTINGS
@given(kind=st.sampled_from(sorted(FILES)), cut=st.floats(0.0, 1.0))
def test_truncation_anywhere_gives_a_trial_or_our_error(tmp_path, kind, cut):
    data = FILES[kind]
    path = tmp_path / "cut.mcap"
    path.write_bytes(data[: int(cut * len(data))])
    _outcome(path)


@SETTINGS
@given(
    kind=st.sampled_from(sorted(FILES)),
    edits=st.lists(st.tuples(st.floats(0.0, 1.0, exclude_max=True), st.integers(0, 255)), min_size=1, max_size=8),
)
def test_corrupted_bytes_give_a_trial_or_our_error(tmp_path, kind, edits):
    data = bytearray(FILES[kind])
    for where, value in edits:
        data[int(where * len(data))] = value
    path = tmp_path / "bad.mcap"
    path.write_bytes(bytes(data))
    _outcome(path)


@SETTINGS
@given(kind=st.sampled_from(sorted(FILES)), start=st.floats(0.0, 1.0, exclude_max=True), length=st.integers(1, 4096))
def test_corrupted_spans_give_a_trial_or_our_error(tmp_path, kind, start, length):
    data = bytearray(FILES[kind])
    first = int(start * len(data))
    data[first : first + length] = bytes(min(length, len(data) - first))  # zeroed span
    path = tmp_path / "bad.mcap"
    path.write_bytes(bytes(data))
    _outcome(path)


def _swap_test(folder: Path, fmt: str, pair: tuple[int, int]) -> None:
    i, j = sorted(pair)
    if i == j:
        j = i + 1
    t = np.array(TRIAL.t)
    t[i], t[j] = t[j], t[i]
    path = write_trial(TRIAL.replace(t=t), folder, "x", fmt)[0]
    config = CampaignConfig(trials={"x.csv": TrialEntry.from_meta(TRIAL.meta)})
    with pytest.raises(LogFormatError, match=rf"control clock 't' timestamps are non-monotonic at index {i + 1} "):
        read_trial(path, config)


PAIRS = st.tuples(st.integers(0, TRIAL.t.size - 2), st.integers(0, TRIAL.t.size - 1))


@settings(max_examples=20, deadline=None)
@given(fmt=st.sampled_from(["json-mcap", "csv"]), pair=PAIRS)
def test_swapped_timestamps_are_rejected_at_the_first_bad_index(tmp_path_factory, fmt, pair):
    # Writers keep each stream's order, as a recorder does: the swap reaches the reader.
    _swap_test(tmp_path_factory.mktemp("swap"), fmt, pair)


@settings(max_examples=6, deadline=None)  # the ROS 2 writer encodes each message: 0.2 s a file
@given(pair=PAIRS)
def test_swapped_header_stamps_in_ros2_are_rejected_at_the_first_bad_index(tmp_path_factory, pair):
    _swap_test(tmp_path_factory.mktemp("swap"), "ros2-mcap", pair)


def test_salvage_uses_the_campaigns_impact_threshold(tmp_path):
    # The salvage test ignored [analysis]: it always took 5 % of the peak. With a threshold of
    # 60 % the impact is over sooner, so a cut on the falling edge is salvaged under that
    # campaign and rejected under the default one.
    data = FILES[("ros2", True)]
    path = tmp_path / "cut.mcap"
    high = CampaignConfig(analysis=CampaignConfig().analysis.model_copy(update={"force_threshold_fraction": 0.6}))
    outcomes = []
    for percent in range(26, 40):
        path.write_bytes(data[: len(data) * percent // 100])
        results = []
        for config in (CampaignConfig(), high):
            try:
                read_trial(path, config)
                results.append("salvaged")
            except LogFormatError as error:
                assert "does not hold a complete impact" in str(error)
                results.append("rejected")
        outcomes.append(tuple(results))
    assert ("rejected", "salvaged") in outcomes
    assert ("salvaged", "rejected") not in outcomes  # a higher threshold never rejects more
