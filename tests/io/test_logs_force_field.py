"""``[mapping] force_field``: the force from any numeric field of any ROS 2 message (and the same
path into a JSON message), issue 14.

The files are written by the real writers: mcap_ros2's ``Writer`` with the message definitions
rosbag2 embeds (Vector3Stamped, Float64, Float64MultiArray, WrenchStamped), mcap's ``Writer``
with JSON messages. Each read must give back exactly the values written (float64 survives CDR
and JSON ``repr`` unchanged), so the peak force equals the written peak; a torque is divided by
the declared lever arm. The field decoder is held equal to mcap_ros2's own decoder on every
numeric field of rosbag2's test recordings (tests/logs_external, written by rosbag2's C++
serializer).
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap.writer import Writer as McapWriter
from mcap_ros2.decoder import DecoderFactory
from mcap_ros2.writer import Writer as Ros2Writer

from logs_synth import synth_trial  # noqa: E402

from iso15066_report.errors import CampaignConfigError, LogFormatError  # noqa: E402
from iso15066_report.io import CampaignConfig, Mapping, read_trial  # noqa: E402
from iso15066_report.io.campaign.campaign import campaign_config_from_dict, load_campaign_config  # noqa: E402
from iso15066_report.io.campaign.campaign_text import campaign_toml_text  # noqa: E402
from iso15066_report.io.campaign.campaign_sections import TrialEntry  # noqa: E402
from iso15066_report.io.recordings.cdr import JOINT_STATE, MSGDEFS  # noqa: E402
from iso15066_report.io.recordings.cdr_field import FieldColumns, message_types  # noqa: E402
from iso15066_report.io.recordings.field_path import parse_field_path  # noqa: E402
from iso15066_report.io.recordings.mcap_io import scan_mcap  # noqa: E402
from iso15066_report.io.recordings.writer_common import stamps_ns, time_origin  # noqa: E402
from rosbags.interfaces import Nodetype  # noqa: E402

SEP = "=" * 80 + "\n"
HEADER_DEFS = (SEP + "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n"
               + SEP + "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n")
VECTOR3_DEF = SEP + "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n"
DEFS = {  # as rosbag2 embeds them (ros2msg text with its dependencies)
    "geometry_msgs/msg/Vector3Stamped": "std_msgs/Header header\ngeometry_msgs/Vector3 vector\n"
                                        + HEADER_DEFS + VECTOR3_DEF,
    "std_msgs/msg/Float64": "float64 data\n",
    "std_msgs/msg/Float64MultiArray": (
        "MultiArrayLayout layout\nfloat64[] data\n" + SEP + "MSG: std_msgs/MultiArrayLayout\n"
        "MultiArrayDimension[] dim\nuint32 data_offset\n" + SEP
        + "MSG: std_msgs/MultiArrayDimension\nstring label\nuint32 size\nuint32 stride\n"),
    "geometry_msgs/msg/WrenchStamped": MSGDEFS["geometry_msgs/msg/WrenchStamped"],
}
LEVER = 0.145  # [m] Table 2 lever arm
ENTRY = TrialEntry(body_region="chest", speed_rpm=3000.0, repetition=1)
EXTERNAL = Path(__file__).resolve().parents[1] / "logs_external" / "ros2-bags"


@pytest.fixture(scope="module")
def trial():
    return synth_trial(duration=1.5)


def _header(stamp: int, frame: str = "pad") -> dict:
    return {"stamp": {"sec": stamp // 1_000_000_000, "nanosec": stamp % 1_000_000_000},
            "frame_id": frame}


def _force_message(kind: str, stamp: int, value: float) -> dict:
    if kind == "geometry_msgs/msg/Vector3Stamped":
        return {"header": _header(stamp), "vector": {"x": 0.0, "y": 0.5, "z": value}}
    if kind == "std_msgs/msg/Float64":
        return {"data": value}
    if kind == "std_msgs/msg/Float64MultiArray":
        dim = [{"label": "axis", "size": 3, "stride": 3}]
        return {"layout": {"dim": dim, "data_offset": 0}, "data": [0.1, -value, 0.2]}
    return {"header": _header(stamp), "wrench": {"force": {"x": 0.0, "y": 0.0, "z": 1.0},
                                                  "torque": {"x": 0.0, "y": 0.0, "z": value}}}


def write_ros2(trial, path: Path, kind: str, values: np.ndarray) -> Path:
    """A ROS 2 MCAP: JointState (motor joint) + ``kind`` on /force carrying ``values``."""
    origin = time_origin(trial)
    control = stamps_ns(trial.t, origin).tolist()
    device = stamps_ns(trial.force_t, origin).tolist()
    with path.open("wb") as stream:
        writer = Ros2Writer(stream)
        joint = writer.register_msgdef(JOINT_STATE, MSGDEFS[JOINT_STATE])
        force = writer.register_msgdef(kind, DEFS[kind])
        events = sorted([(s, 0, k) for k, s in enumerate(control)] + [(s, 1, k) for k, s in enumerate(device)])
        for stamp, stream_id, k in events:
            if stream_id == 0:
                message = {"header": _header(stamp, ""), "name": ["motor"],
                           "position": [float(trial.motor_position[k])], "velocity": [],
                           "effort": [float(trial.motor_torque[k])]}
                writer.write_message("/joint_states", joint, message, stamp, stamp)
            else:
                writer.write_message("/force", force, _force_message(kind, stamp, float(values[k])),
                                     stamp, stamp)
        writer.finish()
    return path


def config(**mapping) -> CampaignConfig:
    return CampaignConfig(mapping=Mapping(**mapping), trials={"t.mcap": ENTRY})


@pytest.mark.parametrize("kind, field, time_source", [
    ("geometry_msgs/msg/Vector3Stamped", "vector.z", "header"),
    ("std_msgs/msg/Float64", "data", "log"),
    ("std_msgs/msg/Float64MultiArray", "-data[1]", "log"),
], ids=["Vector3Stamped", "Float64", "Float64MultiArray"])
def test_force_from_a_numeric_field_reads_the_written_values(tmp_path, trial, kind, field, time_source):
    # Written in N (compression positive; the multi-array carries -F, read with "-data[1]"):
    # read back bit-identical, the peak is the written peak, and the clocks still align.
    path = write_ros2(trial, tmp_path / "t.mcap", kind, trial.force)
    read = read_trial(path, config(force_field=field, time_source=time_source))
    np.testing.assert_array_equal(read.force, trial.force)
    assert read.force.max() == trial.force.max()
    np.testing.assert_array_equal(read.force_t, trial.force_t)
    assert read.clock_offset == pytest.approx(0.035, abs=1e-3)  # synth_trial's device lag
    slow = read_trial(path, config(force_field=field, time_source=time_source), decoder="rosbags")
    np.testing.assert_array_equal(slow.force, read.force)


def test_force_from_wrench_torque_z_is_the_torque_over_the_lever_arm(tmp_path, trial):
    # A joint torque sensor's tau_z = F l: force_lever_arm l turns it back into F [N].
    torque = trial.force * LEVER
    path = write_ros2(trial, tmp_path / "t.mcap", "geometry_msgs/msg/WrenchStamped", torque)
    read = read_trial(path, config(force_field="wrench.torque.z", force_lever_arm=LEVER))
    assert read.force.max() == torque.max() / LEVER
    np.testing.assert_allclose(read.force, trial.force, rtol=1e-15, atol=1e-12)
    # The report states the rule on the trial (the force perpendicular to the lever).
    assert any("force = wrench.torque.z / 0.145 m" in w and "inclined" in w for w in read.warnings)


def test_torque_field_without_a_lever_arm_is_refused_at_load_time(tmp_path):
    # N m read as N would be a force 1/l times too small: refused, naming the key to set.
    text = '[mapping]\nforce_field = "wrench.torque.z"\n'
    (tmp_path / "campaign.toml").write_text(text)
    with pytest.raises(CampaignConfigError, match=r"campaign.toml: 'mapping': .*"
                       r"'wrench\.torque\.z' is a torque \[N m\], not a force: set "
                       r"force_lever_arm \[m\]"):
        load_campaign_config(tmp_path / "campaign.toml")


@pytest.mark.parametrize("mapping, message", [
    ({"force_field": "wrench.force.x", "force_axis": "x"}, r"give force_field .* or force_axis .*, not both"),
    ({"force_field": "wrench.force.x", "force_lever_arm": 0.1}, r"'wrench\.force\.x' is a force: "
     r"force_lever_arm divides a torque"),
    ({"force_lever_arm": 0.1}, r"force_axis reads wrench\.force\.<axis> \(a force\)"),
    ({"force_field": "wrench.torque.z", "force_lever_arm": 1e-6}, r"force_lever_arm.*allowed "
     r"\[0\.001, 5\] m"),
    ({"force_field": "wrench..x"}, r"segment '' must be a field name"),
    ({"force_field": "data", "force_lever_arm": 0.1, "units": {"force": "kN"}},
     r"units\.force = 'kN' applies to a force field"),
])
def test_contradictory_force_settings_are_campaign_errors(mapping, message):
    with pytest.raises(CampaignConfigError, match=message):
        campaign_config_from_dict({"mapping": mapping})


def test_force_field_round_trips_through_campaign_toml_without_force_axis():
    # The written campaign.toml must load back: force_axis is left out beside force_field.
    cfg = campaign_config_from_dict({"mapping": {"force_field": "vector.z"}})
    text = campaign_toml_text(cfg)
    assert "force_field = \"vector.z\"" in text and "force_axis" not in text
    assert campaign_config_from_dict(__import__("tomllib").loads(text)).mapping == cfg.mapping


@pytest.mark.parametrize("field, problem", [
    ("vector.w", r"geometry_msgs/msg/Vector3 at vector has no field 'w' \(its fields: "
                 r"x \(float64\), y \(float64\), z \(float64\)\)"),
    ("header.frame_id", r"header\.frame_id is a string, not a number"),
    ("vector", r"vector is a geometry_msgs/msg/Vector3 message, not a number; name one of its "
               r"fields: x \(float64\)"),
    ("vector.z[0]", r"vector\.z is float64, not an array"),
])
def test_a_field_path_that_leads_to_no_number_names_file_topic_type_and_fields(tmp_path, trial, field, problem):
    path = write_ros2(trial, tmp_path / "t.mcap", "geometry_msgs/msg/Vector3Stamped", trial.force)
    with pytest.raises(LogFormatError) as caught:
        read_trial(path, config(force_field=field))
    text = str(caught.value)
    assert "\n" not in text
    assert text.startswith(f"{path}: topic '/force' (geometry_msgs/msg/Vector3Stamped): "
                           f"[mapping] force_field '{field}': ")
    assert __import__("re").search(problem, text), text


def test_the_default_force_axis_on_another_message_type_names_its_fields_and_force_field(tmp_path, trial):
    # A Vector3Stamped force topic read with the default force_axis = "z" (wrench.force.z).
    path = write_ros2(trial, tmp_path / "t.mcap", "geometry_msgs/msg/Vector3Stamped", trial.force)
    with pytest.raises(LogFormatError, match=r"\(geometry_msgs/msg/Vector3Stamped\): \[mapping\] "
                       r"force_axis 'z': geometry_msgs/msg/Vector3Stamped at the message has no "
                       r"field 'wrench' \(its fields: header \(std_msgs/msg/Header\), vector"):
        read_trial(path, config())


def test_arrays_are_refused_and_a_sequence_index_beyond_the_message_is_named(tmp_path, trial):
    path = write_ros2(trial, tmp_path / "t.mcap", "std_msgs/msg/Float64MultiArray", trial.force)
    with pytest.raises(LogFormatError, match=r"data is an array \(float64\[\]\), not a number; "
                       r"name one element, e.g. 'data\[0\]'"):
        read_trial(path, config(force_field="data", time_source="log"))
    with pytest.raises(LogFormatError, match=r"topic '/force' \(std_msgs/msg/Float64MultiArray\) "
                       r"message 0: \[mapping\] force_field 'data\[7\]': data has 3 elements: no "
                       r"element \[7\]"):
        read_trial(path, config(force_field="data[7]", time_source="log"))


def test_a_message_without_header_needs_log_times(tmp_path, trial):
    path = write_ros2(trial, tmp_path / "t.mcap", "std_msgs/msg/Float64", trial.force)
    with pytest.raises(LogFormatError, match=r"\(std_msgs/msg/Float64\): no header\.stamp to take "
                       r"the time from \(its fields: data \(float64\)\); set \[mapping\] "
                       r"time_source = \"log\""):
        read_trial(path, config(force_field="data"))


def test_a_flat_field_names_topic_path_and_the_key_that_selects_another(tmp_path, trial):
    # vector.x is 0 throughout: the rejection says what was read and what to change.
    path = write_ros2(trial, tmp_path / "t.mcap", "geometry_msgs/msg/Vector3Stamped", trial.force)
    with pytest.raises(LogFormatError, match=r"never rises above its noise.*; read vector\.x of "
                       r"topic '/force'; \[mapping\] force_field selects another field"):
        read_trial(path, config(force_field="vector.x"))


def _json_file(trial, path: Path, force_of) -> Path:
    """A JSON MCAP: flat control objects, force objects shaped like a ROS message."""
    origin = time_origin(trial)
    with path.open("wb") as stream:
        writer = McapWriter(stream)
        writer.start(profile="", library="test")
        schema = writer.register_schema("Sample", "jsonschema", b"{}")
        control = writer.register_channel("/joint_states", "json", schema)
        force = writer.register_channel("/force", "json", schema)
        rows = [(s, 0, k) for k, s in enumerate(stamps_ns(trial.t, origin).tolist())]
        rows += [(s, 1, k) for k, s in enumerate(stamps_ns(trial.force_t, origin).tolist())]
        for stamp, which, k in sorted(rows):
            if which == 0:
                obj = {"t": repr(float(trial.t[k])), "motor_position": float(trial.motor_position[k]),
                       "motor_torque": float(trial.motor_torque[k])}
                obj["t"] = float(trial.t[k])
                writer.add_message(control, stamp, json.dumps(obj).encode(), stamp)
            else:
                obj = {"t": float(trial.force_t[k]), "wrench": {"force": force_of(k)}}
                writer.add_message(force, stamp, json.dumps(obj).encode(), stamp)
        writer.finish()
    return path


def test_json_force_field_is_the_same_path_into_the_object(tmp_path, trial):
    path = _json_file(trial, tmp_path / "t.mcap",
                      lambda k: {"x": float(trial.force[k]), "y": 0.0, "label": "pad"})
    read = read_trial(path, config(force_field="wrench.force.x"))
    np.testing.assert_array_equal(read.force, trial.force)
    assert read.force.max() == trial.force.max()
    with pytest.raises(LogFormatError, match=r"^" + __import__("re").escape(str(path)) +
                       r": topic '/force' \(Sample\): \[mapping\] force_field 'wrench\.force\.z': "
                       r"wrench\.force has no field 'z' \(fields there: x \(float\), y \(float\), "
                       r"label \(a string\)\)$"):
        read_trial(path, config(force_field="wrench.force.z"))
    with pytest.raises(LogFormatError, match=r"wrench\.force\.label is a string, not a number"):
        read_trial(path, config(force_field="wrench.force.label"))


def test_json_force_field_that_turns_non_numeric_later_names_the_message(tmp_path, trial):
    # The first message resolves; message 5 carries a boolean: refused, never read as 1.0 N.
    path = _json_file(trial, tmp_path / "t.mcap",
                      lambda k: {"x": True if k == 5 else float(trial.force[k])})
    with pytest.raises(LogFormatError, match=r"topic '/force' message 5: \[mapping\] force_field "
                       r"'wrench\.force\.x': wrench\.force\.x is a boolean, not a number"):
        read_trial(path, config(force_field="wrench.force.x"))


def _numeric_paths(types, typename, prefix=()):
    """Every numeric leaf (array elements included) of a message type, as path parts."""
    for name, (kind, arg) in types[typename]:
        if name == "structure_needs_at_least_one_member":  # an empty message's placeholder
            continue
        here = prefix + (name,)
        if kind == Nodetype.BASE and arg[0] not in ("string", "bool", "byte", "char"):
            yield here
        elif kind == Nodetype.NAME:
            yield from _numeric_paths(types, arg, here)
        elif kind == Nodetype.ARRAY:
            sub_kind, sub_arg = arg[0]
            for index in range(arg[1]):
                if sub_kind == Nodetype.BASE and sub_arg[0] not in ("string", "bool", "byte", "char"):
                    yield here + (index,)
                elif sub_kind == Nodetype.NAME:
                    yield from _numeric_paths(types, sub_arg, here + (index,))


def _text(parts) -> str:
    out = ""
    for part in parts:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else part)
    return out


@pytest.mark.parametrize("decoder", ["fast", "rosbags"])
def test_field_decoder_equals_mcap_ros2_on_rosbag2_test_recordings(decoder):
    # rosbag2's cdr_test recording (test_msgs BasicTypes and Arrays: every primitive type,
    # fixed arrays of strings and of nested messages, then an int32 "alignment_check"): each
    # numeric field, read through our sink, equals what mcap_ros2's decoder gives.
    path = EXTERNAL / "rosbag2-cdr_test" / "cdr_test_0.mcap"
    with path.open("rb") as stream:
        decoded: dict[str, list] = {}
        for _, channel, _, message in make_reader(stream, decoder_factories=[DecoderFactory()]).iter_decoded_messages():
            decoded.setdefault(channel.topic, []).append(message)
    scan = scan_mcap(path)
    checked = 0
    for topic, raw in scan.topics.items():
        types = message_types(raw.schema_name, raw.schema_data.decode())
        paths = list(_numeric_paths(types, raw.schema_name))
        fields = {_text(p): parse_field_path(_text(p)) for p in paths}
        sink = FieldColumns(raw.info, len(raw.data), path=str(path), fields=fields,
                            key="[mapping] force_field", stamped=False, decoder=decoder)
        for log_time, data in zip(raw.log_times, raw.data):
            sink.add(log_time, data)
        sink.close()
        sink.result()
        for name, parts in zip(fields, paths):
            expected = []
            for message in decoded[topic]:
                value = message
                for part in parts:
                    value = value[part] if isinstance(part, int) else getattr(value, part)
                expected.append(float(value))
            np.testing.assert_array_equal(sink.column(name), expected, err_msg=f"{topic} {name}")
            checked += 1
    # BasicTypes: 10 numeric fields; Arrays: 10 x 3 + 3 x 10 (basic_types_values) + 3 x 10
    # (defaults_values) + 10 x 3 (the *_default arrays) + alignment_check.
        # Fixed strings, fixed arrays: one layout for all messages, no fallback batch.
        assert sink.fallback_batches == (0 if decoder == "fast" else 1)
    assert checked == 10 + 30 + 30 + 30 + 30 + 1


def test_rosbag2_fields_that_are_not_one_number_are_named():
    path = EXTERNAL / "rosbag2-cdr_test" / "cdr_test_0.mcap"
    raw = scan_mcap(path).topics["/array_topic"]
    cases = {
        "float64_values": r"float64_values is an array \(float64\[3\]\), not a number",
        "float64_values[3]": r"float64_values is float64\[3\]: no element \[3\]",
        "string_values[0]": r"string_values\[0\] is a string, not a number",
        "bool_values[1]": r"bool_values\[1\] is a bool, not a number",
        "basic_types_values[0].speed": r"test_msgs/msg/BasicTypes at basic_types_values\[0\] has "
                                       r"no field 'speed' \(its fields: bool_value \(bool\)",
    }
    for field, problem in cases.items():
        sink = FieldColumns(raw.info, 4, path=str(path), fields={"force": parse_field_path(field)},
                            key=f"[mapping] force_field '{field}'", stamped=False)
        with pytest.raises(LogFormatError, match=r"cdr_test_0\.mcap: topic '/array_topic' "
                           r"\(test_msgs/msg/Arrays\): \[mapping\] force_field '.*': " + problem):
            sink.result()


def test_node_kinds_mirror_rosbags_without_importing_it_at_start_up():
    # cdr_field keeps rosbags' Nodetype values itself (the reader's import stays light,
    # tests/cli/test_startup.py); they must stay the values rosbags parses definitions into.
    from iso15066_report.io.recordings.cdr_field import Nodetype as Mirror

    assert (Mirror.BASE, Mirror.NAME, Mirror.ARRAY, Mirror.SEQUENCE) == (
        Nodetype.BASE, Nodetype.NAME, Nodetype.ARRAY, Nodetype.SEQUENCE)



@pytest.mark.parametrize("field, lever, values", [
    ("wrench.torque.z", 0.232, "torque"),  # the torque over a lever arm 1.6 x too long
    ("vector.z", None, "lateral"),  # the axis read carries 60 % of the force
], ids=["lever_arm_1.6x", "wrong_axis_0.6"])
def test_a_force_read_off_by_a_factor_is_not_a_pass(tmp_path, field, lever, values):
    """The CSV campaign's abdomen 4000 rpm trial (153 N, under the 220 N limit) written as a
    ROS 2 MCAP by mcap_ros2's writer and read through force_field: a torque divided by a lever
    arm 1.6 x too long (0.232 m for 0.145 m) or the lateral axis of a Vector3Stamped with 60 %
    of the force reads about 95 N. Eq. 16's model torque says 0.6 x: force_model_mismatch,
    NOT ASSESSED (a factor of 2 let both PASS)."""
    import campaign_fuzz as cf
    from iso15066_report.assessment.campaign.pipeline import analysis_settings
    from iso15066_report.assessment.trials.trial_files import process_file

    sample = cf.sample_config()
    name = "abdomen_04000rpm_r1.csv"
    source = read_trial(cf.SAMPLE / name, sample, align=False)
    force = source.force * (LEVER if values == "torque" else 0.6)
    kind = ("geometry_msgs/msg/WrenchStamped" if values == "torque"
            else "geometry_msgs/msg/Vector3Stamped")
    path = tmp_path / "t.mcap"
    write_ros2(source, path, kind, force)
    mapping = Mapping(force_field=field, force_lever_arm=lever)
    config = dataclasses.replace(sample, mapping=mapping, trials={"t.mcap": sample.trials[name]})
    (tmp_path / "campaign.toml").write_text(campaign_toml_text(config), encoding="utf-8")
    config = load_campaign_config(tmp_path / "campaign.toml")
    item = process_file(path, config, config.observer, analysis_settings(config, None))
    result = item.result
    assert result.peak_force == pytest.approx(0.6 * source.force.max(), rel=0.05)
    assert [f.kind for f in result.flags] == ["force_model_mismatch"]
    assert result.verdict == "NOT ASSESSED"
    assert 0.55 < result.flags[0].value < 0.67  # k: the factor the reading is off by
