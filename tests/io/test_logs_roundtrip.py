"""Write a Trial, read it back, get an equal Trial, for every format; deterministic bytes;
the vectorised CDR decoder equals the libraries; units and CSV dialects of the mapping."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory as Ros2DecoderFactory

from logs_synth import synth_trial  # noqa: E402

from iso15066_report.core.actuator.model import ActuatorParams  # noqa: E402
from iso15066_report.io import (FORMATS, CampaignConfig, Columns, Mapping, TrialEntry, Units,
                                read_trial, write_trial)
from iso15066_report.io.recordings.mcap_io import scan_mcap  # noqa: E402
from iso15066_report.io.recordings.mcap_json import JsonDecoderFactory  # noqa: E402
from iso15066_report.io.recordings.mcap_ros2 import decode_topic  # noqa: E402
from iso15066_report.io.recordings.trial import GroundTruth  # noqa: E402


@pytest.fixture(scope="module")
def trial():
    return synth_trial(duration=1.5, clock_offset=0.03)


def _config_for(trial, name):
    return CampaignConfig(trials={name: TrialEntry.from_meta(trial.meta)})


def _as_written(read, original):
    """The read trial with the fields only a reader fills put back to the original's."""
    return read.replace(clock_offset=original.clock_offset, meta=original.meta, warnings=original.warnings)


@pytest.mark.parametrize("fmt", FORMATS)
def test_round_trip_gives_an_equal_trial(tmp_path, trial, fmt):
    paths = write_trial(trial, tmp_path, "chest_3000_1", fmt)
    back = read_trial(paths[0], _config_for(trial, "chest_3000_1.csv"), align=False)
    assert _as_written(back, trial) == trial  # exact: arrays bit-identical, meta, parameters
    assert back.meta.source_file == paths[0].name
    assert back.meta.start_time_ns == trial.meta.start_time_ns  # the report's campaign date
    import hashlib

    assert back.meta.sha256 == hashlib.sha256(paths[0].read_bytes()).hexdigest()


def _chunk_compressions(path: Path) -> set[str]:
    """The compression named in every chunk index of an MCAP file ("" for none)."""
    with path.open("rb") as handle:
        summary = make_reader(handle).get_summary()
    return {index.compression for index in summary.chunk_indexes}


@pytest.mark.parametrize("fmt", ["ros2-mcap", "json-mcap"])
@pytest.mark.parametrize("compression", ["zstd", "lz4", "none"])
def test_zstd_and_lz4_compressed_chunks_read_back_to_the_same_trial(tmp_path, trial, fmt,
                                                                   compression):
    # ros2 bag record -s mcap writes zstd chunks (write_trial's default, what the twin and the
    # sample campaign use); other recorders write lz4 or none: the reader takes all three.
    path = write_trial(trial, tmp_path, "c", fmt, compression=compression)[0]
    assert _chunk_compressions(path) == {"" if compression == "none" else compression}
    back = read_trial(path, align=False)
    assert _as_written(back, trial) == trial  # bit-identical arrays whatever the compression


def test_compressed_chunks_are_smaller_and_the_twin_writes_zstd_as_rosbag2_does(tmp_path, trial):
    # The point of compressing: smooth 1 kHz signals compress several-fold (zstd below lz4
    # below raw here). The twin writes what ros2 bag record -s mcap writes: zstd chunks of
    # 768 KiB (mcap's C++ DefaultChunkSize).
    sizes = {c: write_trial(trial, tmp_path / c, "c", "ros2-mcap", compression=c)[0].stat().st_size
             for c in ("none", "lz4", "zstd")}
    assert sizes["zstd"] < sizes["lz4"] < sizes["none"]
    from iso15066_report.twin.campaign import write_campaign
    from iso15066_report.twin.campaign_plan import plan_campaign

    # 600 rpm: a 4 s log, about 1.5 MB of messages, so more than one chunk.
    paths = write_campaign(plan_campaign(["chest"], [600.0], 1), tmp_path / "twin")
    (mcap,) = [p for p in paths if p.suffix == ".mcap"]
    assert _chunk_compressions(mcap) == {"zstd"}
    with mcap.open("rb") as handle:
        summary = make_reader(handle).get_summary()
    # a chunk closes with the message that takes it to 768 KiB; only the last is smaller
    sizes = [c.uncompressed_size for c in sorted(summary.chunk_indexes,
                                                 key=lambda c: c.chunk_start_offset)]
    assert len(sizes) >= 2
    assert all(768 * 1024 <= n < 768 * 1024 + 1024 for n in sizes[:-1]), sizes


@pytest.mark.parametrize("fmt", FORMATS)
def test_round_trip_without_optional_signals_or_start_time(tmp_path, fmt):
    trial = synth_trial(duration=1.2, with_optional=False, start_time_ns=None)
    paths = write_trial(trial, tmp_path, "bare", fmt)
    back = read_trial(paths[0], _config_for(trial, "bare.csv"), align=False)
    assert _as_written(back, trial) == trial
    assert back.motor_velocity is None and back.load_position is None and back.online_estimate is None
    assert back.meta.start_time_ns is None


@pytest.mark.parametrize("fmt", FORMATS)
def test_writer_is_deterministic_and_ignores_ground_truth(tmp_path, trial, fmt):
    truth = GroundTruth(contact_torque=np.ones_like(trial.t), load_position=np.zeros_like(trial.t))
    first = write_trial(trial, tmp_path / "a", "x", fmt)
    second = write_trial(trial.replace(truth=truth, clock_offset=0.1), tmp_path / "b", "x", fmt)
    for a, b in zip(first, second):
        assert a.read_bytes() == b.read_bytes()


def test_ros2_file_is_readable_by_mcap_ros2_support_with_embedded_definitions(tmp_path, trial):
    path = write_trial(trial, tmp_path, "x", "ros2-mcap")[0]
    with path.open("rb") as stream:
        reader = make_reader(stream, decoder_factories=[Ros2DecoderFactory()])
        summary = reader.get_summary()
        assert {s.name: s.encoding for s in summary.schemas.values()} == {
            "sensor_msgs/msg/JointState": "ros2msg",
            "geometry_msgs/msg/WrenchStamped": "ros2msg",
        }
        joints = [m for _, c, _, m in reader.iter_decoded_messages() if c.topic == "/joint_states"]
    assert len(joints) == trial.t.size
    assert joints[0].name == ["motor", "load"]
    k = 700
    assert joints[k].position[0] == trial.motor_position[k]
    assert joints[k].effort == [trial.motor_torque[k], trial.online_estimate[k]]
    assert joints[k].position[1] == trial.load_position[k]
    stamp = joints[k].header.stamp
    assert stamp.sec * 10**9 + stamp.nanosec == trial.meta.start_time_ns + round(trial.t[k] * 1e9)


def test_vectorised_cdr_decoder_equals_rosbags_and_mcap_ros2(tmp_path, trial):
    path = write_trial(trial, tmp_path, "x", "ros2-mcap")[0]
    scan = scan_mcap(path)
    for topic in ("/joint_states", "/force"):
        raw = scan.topics[topic]
        fast = decode_topic(str(path), raw, "fast")
        slow = decode_topic(str(path), raw, "rosbags")
        np.testing.assert_array_equal(fast[0], slow[0])
        assert fast[1] == slow[1]
        for key in fast[2]:
            np.testing.assert_array_equal(fast[2][key], slow[2][key])  # NaN == NaN here
    with path.open("rb") as stream:
        reader = make_reader(stream, decoder_factories=[Ros2DecoderFactory()])
        wrench = [m.wrench.force.z for _, c, _, m in reader.iter_decoded_messages(topics=["/force"])]
    np.testing.assert_array_equal(decode_topic(str(path), scan.topics["/force"])[2]["wrench"][:, 2], wrench)


def test_rosbags_decoder_reads_the_same_trial(tmp_path, trial):
    path = write_trial(trial, tmp_path, "x", "ros2-mcap")[0]
    fast = read_trial(path, decoder="fast", align=False)
    slow = read_trial(path, decoder="rosbags", align=False)
    assert fast == slow


def _reencode(raw, index, change):
    """Message ``index`` of ``raw`` decoded with rosbags, changed, and encoded again."""
    from iso15066_report.io.recordings.cdr_stream import schema_typestore

    store = schema_typestore(raw.schema_name, raw.schema_data.decode())
    message = store.deserialize_cdr(raw.data[index], raw.schema_name)
    raw.data[index] = store.serialize_cdr(change(message), raw.schema_name)


def test_varying_layout_falls_back_to_the_library_decoder(tmp_path):
    # One message with another frame_id has another length: no fixed layout, same values.
    trial = synth_trial(duration=1.0)
    path = write_trial(trial, tmp_path, "x", "ros2-mcap")[0]
    raw = scan_mcap(path).topics["/joint_states"]
    before = decode_topic(str(path), raw, "fast")
    _reencode(raw, 5, lambda m: dataclasses.replace(m, header=dataclasses.replace(m.header, frame_id="base_link")))
    after = decode_topic(str(path), raw, "fast")
    assert len(raw.data[5]) != len(raw.data[4])
    np.testing.assert_array_equal(after[0], before[0])
    for key in before[2]:
        np.testing.assert_array_equal(after[2][key], before[2][key])


def test_array_that_changes_length_is_rejected_naming_the_message(tmp_path):
    from iso15066_report.errors import LogFormatError

    trial = synth_trial(duration=1.0)
    path = write_trial(trial, tmp_path, "x", "ros2-mcap")[0]
    raw = scan_mcap(path).topics["/joint_states"]
    _reencode(raw, 5, lambda m: dataclasses.replace(m, effort=m.effort[:1]))
    with pytest.raises(LogFormatError, match=r"field 'effort' changes length at message 5"):
        decode_topic(str(path), raw, "fast")


def test_json_decoder_factory_decodes_for_the_mcap_reader(tmp_path, trial):
    path = write_trial(trial, tmp_path, "x", "json-mcap")[0]
    with path.open("rb") as stream:
        reader = make_reader(stream, decoder_factories=[JsonDecoderFactory()])
        decoded = [m for _, c, _, m in reader.iter_decoded_messages(topics=["/joint_states"])]
    assert [d["t"] for d in decoded] == trial.t.tolist()
    assert decoded[10]["motor_torque"] == trial.motor_torque[10]


def test_units_mapping_converts_degrees_current_and_kilonewtons(tmp_path, trial):
    # Written in deg, A (via the torque constant), rpm and kN; read back to SI within 4 ulp
    # (one multiplication each way).
    units = Units(motor_position="deg", motor_torque="A", motor_velocity="rpm", load_position="deg", force="kN")
    mapping = Mapping(units=units)
    config = dataclasses.replace(_config_for(trial, "u.csv"), mapping=mapping)
    for fmt in FORMATS:
        path = write_trial(trial, tmp_path / fmt, "u", fmt, mapping)[0]
        back = read_trial(path, config, align=False)
        for name in ("motor_position", "motor_torque", "motor_velocity", "load_position", "force"):
            np.testing.assert_allclose(getattr(back, name), getattr(trial, name), rtol=1e-15, atol=1e-300)
    text = (tmp_path / "csv" / "u.csv").read_text().splitlines()
    row = [float(v) for v in text[200].split(",")]
    assert row[2] == pytest.approx(trial.motor_torque[199] / ActuatorParams().torque_constant, rel=1e-15)
    assert row[1] == pytest.approx(np.degrees(trial.motor_position[199]), rel=1e-15)


def test_csv_with_semicolons_decimal_commas_and_millisecond_times(tmp_path, trial):
    # A European export: "t_ms;pos;..." with decimal commas; times in ms.
    columns = Columns(time="t_ms", motor_position="pos", motor_torque="torque", force_time="t_ms", force="F")
    mapping = Mapping(delimiter=";", decimal=",", columns=columns)
    paths = write_trial(trial, tmp_path, "eu", "csv", mapping)
    for path in paths:  # turn the s column into ms, as the device exports it
        lines = path.read_text().splitlines()
        out = [lines[0]]
        for line in lines[1:]:
            first, rest = line.split(";", 1)
            out.append(f"{float(first.replace(',', '.')) * 1e3:.6f}".replace(".", ",") + ";" + rest)
        path.write_text("\n".join(out) + "\n")
    config = CampaignConfig(
        mapping=mapping.model_copy(update={"units": Units(time="ms")}),
        trials={"eu.csv": TrialEntry.from_meta(trial.meta)},
    )
    back = read_trial(paths[0], config, align=False)
    np.testing.assert_allclose(back.t, trial.t, atol=1e-9)  # ms with 6 decimals: 1 ns
    np.testing.assert_array_equal(back.force, trial.force)
    assert ";" in paths[0].read_text().splitlines()[1] and "," in paths[0].read_text().splitlines()[1]


def test_csv_export_with_byte_order_mark_and_crlf_reads_the_same(tmp_path, trial):
    # A spreadsheet export: UTF-8 byte-order mark before the header, Windows line ends.
    paths = write_trial(trial, tmp_path, "x", "csv")
    for path in paths:
        path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes().replace(b"\n", b"\r\n"))
    back = read_trial(paths[0], _config_for(trial, "x.csv"), align=False)
    assert _as_written(back, trial) == trial


def test_log_time_source_uses_mcap_log_times(tmp_path, trial):
    path = write_trial(trial, tmp_path, "x", "ros2-mcap")[0]
    back = read_trial(path, CampaignConfig(mapping=Mapping(time_source="log")), align=False)
    np.testing.assert_array_equal(back.t, trial.t)  # our writer logs at the stamp time


def test_embedded_metadata_overrides_the_trials_table(tmp_path, trial):
    path = write_trial(trial, tmp_path, "x", "ros2-mcap")[0]
    table = {"x.mcap": TrialEntry(body_region="neck", speed_rpm=1000.0)}
    back = read_trial(path, CampaignConfig(trials=table), align=False)
    assert back.meta.body_region == "chest" and back.meta.speed_rpm == 3000.0


def test_explicit_actuator_section_wins_and_a_differing_record_is_a_mismatch(tmp_path, trial):
    # campaign.toml's [actuator] is what the trial is analysed with; the file's record says it
    # was recorded with another lever arm: not a mere warning, a mismatch the analysis flags
    # (issue 14: a trial analysed with another actuator's parameters never passes silently).
    path = write_trial(trial, tmp_path, "x", "ros2-mcap")[0]
    other = dataclasses.replace(trial.actuator, lever_arm=0.2)
    config = CampaignConfig(actuator=other, explicit_sections=frozenset({"actuator"}))
    back = read_trial(path, config, align=False)
    assert back.actuator.lever_arm == 0.2
    assert "lever_arm 0.145 -> 0.2 (recorded -> analysed)" in back.actuator_mismatch
    assert read_trial(path, CampaignConfig(actuator=other), align=False).actuator.lever_arm == 0.145
    # The same parameters: nothing to say.
    same = CampaignConfig(actuator=trial.actuator, explicit_sections=frozenset({"actuator"}))
    assert read_trial(path, same, align=False).actuator_mismatch == ""


def test_force_axis_sign_and_norm(tmp_path, trial):
    # Written along -x (a device mounted the other way round): "-x" reads the force back
    # exactly, "x" negated, "norm" its magnitude |F|.
    path = write_trial(trial, tmp_path, "x", "ros2-mcap", Mapping(force_axis="-x"))[0]
    read = {axis: read_trial(path, CampaignConfig(mapping=Mapping(force_axis=axis)), align=False).force
            for axis in ("-x", "norm")}
    np.testing.assert_array_equal(read["-x"], trial.force)
    np.testing.assert_array_equal(read["norm"], np.abs(trial.force))
    from iso15066_report.errors import LogFormatError

    with pytest.raises(LogFormatError, match="never rises above its noise"):  # -F: no rise
        read_trial(path, CampaignConfig(mapping=Mapping(force_axis="x")), align=False)


def test_csv_with_wall_clock_nanosecond_times_gives_the_start_time(tmp_path, trial):
    # A controller export with absolute integer ns stamps: t counts from the first control
    # sample, exactly, and its stamp is the trial's wall-clock start.
    start = 1_765_432_100_123_456_789
    for path, times in zip(write_trial(trial, tmp_path, "ns", "csv"), (trial.t, trial.force_t)):
        lines = path.read_text().splitlines()
        stamps = start + np.rint(times * 1e9).astype(np.int64)
        rows = [f"{s},{line.split(',', 1)[1]}" for s, line in zip(stamps.tolist(), lines[1:])]
        path.write_text("\n".join([lines[0], *rows]) + "\n")
    meta = dataclasses.replace(trial.meta, start_time_ns=None)
    config = CampaignConfig(mapping=Mapping(units=Units(time="ns")), trials={"ns.csv": TrialEntry.from_meta(meta)})
    back = read_trial(path.with_name("ns.csv"), config, align=False)
    assert back.meta.start_time_ns == start
    np.testing.assert_array_equal(back.t, trial.t)  # trial.t is integer ns / 1e9
    np.testing.assert_array_equal(back.force_t, trial.force_t)


def test_unknown_body_region_in_the_metadata_record_is_rejected_with_the_known_ones(tmp_path, trial):
    from iso15066_report.errors import LogFormatError

    bad = trial.replace(meta=dataclasses.replace(trial.meta, body_region="tail"))
    path = write_trial(bad, tmp_path, "x", "json-mcap")[0]
    with pytest.raises(LogFormatError, match=r"bad 'iso15066' metadata record: body_region: .*unknown body region 'tail'; known regions: skull_and_forehead"):
        read_trial(path)
    alias = trial.replace(meta=dataclasses.replace(trial.meta, body_region="Lower legs"))
    path = write_trial(alias, tmp_path, "y", "json-mcap")[0]
    assert read_trial(path, align=False).meta.body_region == "lower_legs"


def test_trial_on_sample_times_survives_ros2_stamps_bit_for_bit(tmp_path, trial):
    # A trial sampled as k * 1 ms (multiplication) differs from integer-ns times by one ulp in
    # some samples; sample_times() gives the times every writer keeps exactly.
    from iso15066_report.io import sample_times

    multiplied = np.arange(trial.t.size) * 1e-3
    assert not np.array_equal(multiplied, sample_times(trial.t.size, 1000.0))
    on_grid = trial.replace(t=sample_times(trial.t.size, 1000.0))
    path = write_trial(on_grid, tmp_path, "x", "ros2-mcap")[0]
    np.testing.assert_array_equal(read_trial(path, align=False).t, on_grid.t)


def test_foreign_ros2_recording_reads_through_the_mapping_and_trials_table(tmp_path, trial):
    # As `ros2 bag record` would write it: mcap-ros2-support's stock Writer (zstd chunks, its
    # own library string), no iso15066 record, joints named by the robot, a sensor frame_id,
    # log times = receive times 0.3 ms after the stamps. Metadata comes from [trials]; t = 0 is
    # the first control stamp, which is also the wall-clock start.
    from mcap_ros2.writer import Writer as StockWriter

    from iso15066_report.io.recordings.cdr import JOINT_STATE, MSGDEFS, WRENCH_STAMPED

    start = 1_765_000_000_000_000_000
    path = tmp_path / "rosbag.mcap"
    with path.open("wb") as stream:
        writer = StockWriter(stream)
        joint = writer.register_msgdef(JOINT_STATE, MSGDEFS[JOINT_STATE])
        wrench = writer.register_msgdef(WRENCH_STAMPED, MSGDEFS[WRENCH_STAMPED])
        for k in range(trial.t.size):
            stamp = start + round(trial.t[k] * 1e9)
            header = {"stamp": {"sec": stamp // 10**9, "nanosec": stamp % 10**9}, "frame_id": "base_link"}
            message = {"header": header, "name": ["joint_a1"], "position": [trial.motor_position[k]],
                       "velocity": [], "effort": [trial.motor_torque[k]]}
            writer.write_message("/arm/joint_states", joint, message, stamp + 300_000)
        for k in range(trial.force_t.size):
            stamp = start + round(trial.force_t[k] * 1e9)
            header = {"stamp": {"sec": stamp // 10**9, "nanosec": stamp % 10**9}, "frame_id": "prms_sensor"}
            message = {"header": header, "wrench": {"force": {"x": 0.0, "y": 0.0, "z": trial.force[k]},
                                                    "torque": {"x": 0.0, "y": 0.0, "z": 0.0}}}
            writer.write_message("/prms/wrench", wrench, message, stamp + 300_000)
        writer.finish()
    mapping = Mapping(control_topic="/arm/joint_states", force_topic="/prms/wrench", motor_joint="joint_a1")
    meta = dataclasses.replace(trial.meta, start_time_ns=None)
    config = CampaignConfig(mapping=mapping, trials={"rosbag.mcap": TrialEntry.from_meta(meta)})
    back = read_trial(path, config)
    assert back.meta.body_region == "chest" and back.meta.start_time_ns == start
    np.testing.assert_array_equal(back.t, trial.t)
    np.testing.assert_array_equal(back.motor_position, trial.motor_position)
    np.testing.assert_array_equal(back.force, trial.force)
    assert back.motor_velocity is None and back.online_estimate is None
    assert back.clock_offset == pytest.approx(0.03, abs=0.5e-3)  # the fixture's device offset
    by_log_time = read_trial(path, dataclasses.replace(config, mapping=mapping.model_copy(update={"time_source": "log"})), align=False)
    np.testing.assert_allclose(by_log_time.t, trial.t, atol=1e-12)  # both shifted by 0.3 ms
