"""MCAP files with ROS 2 messages: ``sensor_msgs/msg/JointState`` + ``geometry_msgs/msg/WrenchStamped``.

Writing uses mcap-ros2-support's ``Writer`` (the ROS 2 message definitions of
:data:`.cdr.MSGDEFS` are embedded as ``ros2msg`` schemas) with a fixed ``library`` string.
Reading streams (:mod:`.cdr_stream`): the scan hands each message to a sink that decodes in
batches and keeps only the mapped columns; it takes the message definitions from the file:
when they define the standard layouts the vectorised decoder of :mod:`.cdr` is used,
otherwise rosbags' ``deserialize_cdr`` with the types registered from the file. Measured by ``benchmarks/ingest.py`` on a 60 s trial (180 000
messages): vectorised 0.16 us per message, rosbags 4.5 us, mcap-ros2-support 21 us; a bare
``mcap`` iteration costs 8.7 us (``make_reader``) or 3.4 us (``NonSeekingReader``). The mapping of joints and
fields to signals is described in :mod:`.mapping`.
"""

from __future__ import annotations

import difflib
import io
from typing import Any

import numpy as np
from mcap.writer import Writer as McapWriter
from mcap_ros2.writer import Writer as Ros2Writer

from ...errors import LogFormatError
from .cdr import JOINT_STATE, MSGDEFS, WRENCH_STAMPED
from .cdr_field import FieldColumns
from .cdr_stream import CdrColumns, Decoder
from .csv_format import device_only_placeholders
from .decoded import optional_signal
from .mapping import Mapping, force_from_fields
from .mcap_io import (CHUNK_SIZE, COMPRESSION_TYPES, LIBRARY, ChannelInfo, Compression, RawTopic,
                      ScanResult, TopicSink, merge_streams)
from .metadata import METADATA_NAME, metadata_record
from .trial import Trial
from .units import to_si
from .writer_common import signal_columns, wrench_rows, stamps_ns, time_origin

class _DeterministicRos2Writer(Ros2Writer):
    """mcap-ros2-support's writer with a fixed library string, the given chunk compression,
    CRCs."""

    def __init__(self, output: io.BytesIO, chunk_size: int, enable_crcs: bool,  # noqa: D107
                 compression: Compression = "none") -> None:
        self._writer = McapWriter(
            output=output,
            chunk_size=chunk_size,
            compression=COMPRESSION_TYPES[compression],
            enable_crcs=enable_crcs,
            enable_data_crcs=enable_crcs,
        )
        self._encoders = {}
        self._channel_ids = {}
        self._writer.start(profile="ros2", library=LIBRARY)
        self._finished = False


def _joint_arrays(trial: Trial, mapping: Mapping) -> tuple[list[str], dict[str, np.ndarray | None]]:
    """Joint names and ``(n, joints)`` position/velocity/effort arrays (NaN: not logged)."""
    columns = signal_columns(trial, mapping)
    names = [mapping.motor_joint]
    wanted = [
        (mapping.load_joint, "position", columns["load_position"]),
        (mapping.estimate_joint, mapping.estimate_field, columns["online_estimate"]),
    ]
    for joint, _, values in wanted:
        if values is not None and joint not in names:
            names.append(joint)
    shape = (trial.t.size, len(names))
    arrays: dict[str, np.ndarray] = {k: np.full(shape, np.nan) for k in ("position", "velocity", "effort")}
    arrays["position"][:, 0] = columns["motor_position"]
    arrays["effort"][:, 0] = columns["motor_torque"]
    has_velocity = columns["motor_velocity"] is not None
    if has_velocity:
        arrays["velocity"][:, 0] = columns["motor_velocity"]
    for joint, field, values in wanted:
        if values is not None:
            arrays[field][:, names.index(joint)] = values
            has_velocity = has_velocity or field == "velocity"
    result: dict[str, np.ndarray | None] = dict(arrays)
    if not has_velocity:  # JointState convention: an empty array when not logged
        result["velocity"] = None
    return names, result


def write_ros2_mcap(
    trial: Trial, mapping: Mapping, *, chunk_size: int = CHUNK_SIZE, enable_crcs: bool = True,
    compression: Compression = "none",
) -> bytes:
    """The bytes of a ROS 2 MCAP file holding ``trial`` (deterministic).

    ``chunk_size`` [bytes] and ``enable_crcs`` exist for the robustness tests (small chunks,
    files without CRCs as some recorders write them); ``compression`` of the chunks
    (:func:`.writer.write_trial` writes zstd chunks of 768 KiB, as ``ros2 bag record`` does).
    """
    origin = time_origin(trial)
    control_stamps = stamps_ns(trial.t, origin).tolist()
    force_stamps = stamps_ns(trial.force_t, origin).tolist()
    names, arrays = _joint_arrays(trial, mapping)
    rows = {k: (v.tolist() if v is not None else None) for k, v in arrays.items()}
    force_rows = wrench_rows(signal_columns(trial, mapping)["force"], mapping).tolist()
    out = io.BytesIO()
    writer = _DeterministicRos2Writer(out, chunk_size, enable_crcs, compression)
    writer.add_metadata(METADATA_NAME, metadata_record(trial.meta, origin, trial.actuator, trial.controller))
    joint_schema = writer.register_msgdef(JOINT_STATE, MSGDEFS[JOINT_STATE])
    wrench_schema = writer.register_msgdef(WRENCH_STAMPED, MSGDEFS[WRENCH_STAMPED])
    no_velocity: list[float] = []
    for stream, k in merge_streams(control_stamps, force_stamps):
        if stream == 0:
            stamp = control_stamps[k]
            message: dict[str, Any] = {
                "header": _header(stamp),
                "name": names,
                "position": rows["position"][k],  # type: ignore[index]
                "velocity": rows["velocity"][k] if rows["velocity"] is not None else no_velocity,
                "effort": rows["effort"][k],  # type: ignore[index]
            }
            writer.write_message(mapping.control_topic, joint_schema, message, stamp, stamp, k)
        else:
            stamp = force_stamps[k]
            fx, fy, fz, tx, ty, tz = force_rows[k]
            message = {
                "header": _header(stamp),
                "wrench": {"force": {"x": fx, "y": fy, "z": fz}, "torque": {"x": tx, "y": ty, "z": tz}},
            }
            writer.write_message(mapping.force_topic, wrench_schema, message, stamp, stamp, k)
    writer.finish()
    return out.getvalue()


def _header(stamp_ns: int) -> dict[str, Any]:
    sec, nanosec = divmod(stamp_ns, 1_000_000_000)
    return {"stamp": {"sec": sec, "nanosec": nanosec}, "frame_id": ""}


def ros2_sink(
    info: ChannelInfo, expected: int | None, *, path: str, mapping: Mapping, decoder: Decoder, role: str
) -> TopicSink:
    """The sink for the ``role`` ("control" or "force") topic: a :class:`.cdr_stream.CdrColumns`
    keeping the motor's (and optional) joints of a JointState control topic, a
    :class:`.cdr_field.FieldColumns` keeping the force field(s) of a force topic of any message
    type, or a counting sink when the control topic holds another type (:func:`decode_ros2`
    then names it)."""
    if info.message_encoding != "cdr":
        return TopicSink(info, expected)
    keep_log_times = mapping.time_source == "log"
    if role == "force":
        return FieldColumns(
            info, expected, path=path, fields=mapping.force_paths(), key=mapping.force_key(),
            stamped=not keep_log_times, decoder=decoder, keep_log_times=keep_log_times,
        )
    if info.schema_name != JOINT_STATE:
        return TopicSink(info, expected)
    motor = mapping.motor_joint
    wanted: list[tuple[str, str | int]] = [
        ("position", motor), ("effort", motor), ("velocity", motor),
        ("position", mapping.load_joint), (mapping.estimate_field, mapping.estimate_joint)]
    return CdrColumns(info, expected, path=path, decoder=decoder, wanted=wanted,
                      keep_log_times=keep_log_times)


def decode_topic(
    path: str, raw: RawTopic, decoder: Decoder = "fast"
) -> tuple[np.ndarray, tuple[str, ...], dict[str, np.ndarray]]:
    """Header stamps [ns], joint names and float64 fields ``(n, count)`` of a topic's kept
    messages, through the same streaming decoder as the reader (tests and tools).

    JointState fields: ``position``, ``velocity``, ``effort``; WrenchStamped: ``wrench``
    (force x, y, z, torque x, y, z).
    """
    sink = CdrColumns(raw.info, len(raw.data), path=path, decoder=decoder)
    for log_time, data in zip(raw.log_times, raw.data):
        sink.add(log_time, data)
    sink.close()
    sink.result()
    fields = {name: sink.field(name) for name in sink.counts}
    return sink.stamps(), sink.names, fields


def decode_ros2_force(scan: ScanResult, mapping: Mapping) -> dict[str, Any]:
    """A device-only ROS 2 recording (the force topic, no control topic): the force and its
    stamps, the device's clock as the trial's only one (:func:`device_only_placeholders`)."""
    force_raw = scan.topics[mapping.force_topic]
    if force_raw.message_encoding != "cdr":
        raise LogFormatError(
            f"{scan.path}: topic '{force_raw.topic}' holds {force_raw.message_encoding}-encoded "
            "messages; a device-only recording is read from cdr (ROS 2) messages")
    forces = force_raw.result()  # type: ignore[attr-defined]
    stamps = forces.log_times() if mapping.time_source == "log" else forces.stamps()
    return {"control_ns": stamps.copy(), "force_ns": stamps,
            "force": force_from_fields(forces.column, mapping),
            **device_only_placeholders(stamps.size)}


def decode_ros2(
    scan: ScanResult, mapping: Mapping, torque_constant: float
) -> dict[str, Any]:
    """Signals (SI) and integer times of a ROS 2 MCAP scan: the array fields of
    :class:`~.trial.Trial` plus ``control_ns`` / ``force_ns`` (stamps or log times per
    ``mapping.time_source``)."""
    path = scan.path
    joint_raw = scan.topics[mapping.control_topic]
    force_raw = scan.topics[mapping.force_topic]
    if joint_raw.schema_name != JOINT_STATE or joint_raw.message_encoding != "cdr":
        raise LogFormatError(
            f"{path}: topic '{joint_raw.topic}' holds {joint_raw.schema_name or 'schemaless'} "
            f"({joint_raw.message_encoding}) messages; expected {JOINT_STATE} (cdr)"
        )
    if force_raw.message_encoding != "cdr":
        raise LogFormatError(
            f"{path}: topic '{force_raw.topic}' holds {force_raw.message_encoding}-encoded "
            f"messages; expected cdr (ROS 2) like the control topic"
        )
    joints = joint_raw.result()  # type: ignore[attr-defined]
    forces = force_raw.result()  # type: ignore[attr-defined]
    names = joints.names
    if mapping.time_source == "log":
        stamps, force_stamps = joints.log_times(), forces.log_times()
    else:
        stamps, force_stamps = joints.stamps(), forces.stamps()

    def joint(name: str, field: str, required: bool, key: str = "") -> np.ndarray | None:
        # An optional joint may be absent, unless the mapping names another joint than the
        # default: then a misspelt name would silently drop the signal.
        chosen = bool(key) and name != Mapping.model_fields[key].default
        if name not in names:
            if required or chosen:
                close = difflib.get_close_matches(name, names, n=1)
                hint = f"; did you mean '{close[0]}'?" if close else ""
                raise LogFormatError(
                    f"{path}: topic '{joint_raw.topic}' has no joint '{name}' "
                    f"(joints: {', '.join(names) or 'none'})"
                    f"{f', named by [mapping] {key}' if key else ''}{hint}"
                )
            return None
        count = joints.counts[field]
        if count == 0:
            if required:
                raise LogFormatError(
                    f"{path}: topic '{joint_raw.topic}' joint '{name}' has no {field} values"
                )
            return None
        index = names.index(name)
        if index >= count:
            raise LogFormatError(
                f"{path}: topic '{joint_raw.topic}' has {count} {field} values per "
                f"message for {len(names)} joints ({', '.join(names)}): none for joint '{name}'"
            )
        return joints.column(field, index)

    units = mapping.units
    motor_position = joint(mapping.motor_joint, "position", True, "motor_joint")
    motor_torque = joint(mapping.motor_joint, "effort", True, "motor_joint")
    motor_velocity = joint(mapping.motor_joint, "velocity", False)
    load_position = joint(mapping.load_joint, "position", False, "load_joint")
    estimate = joint(mapping.estimate_joint, mapping.estimate_field, False, "estimate_joint")
    force = force_from_fields(forces.column, mapping)
    return {
        "control_ns": stamps,
        "force_ns": force_stamps,
        "motor_position": to_si(motor_position, units.motor_position),
        "motor_torque": to_si(motor_torque, units.motor_torque, torque_constant),
        "motor_velocity": optional_signal(None if motor_velocity is None else to_si(motor_velocity, units.motor_velocity)),
        "load_position": optional_signal(None if load_position is None else to_si(load_position, units.load_position)),
        "online_estimate": optional_signal(None if estimate is None else to_si(estimate, units.online_estimate)),
        "force": force,
    }


__all__ = ["Decoder", "decode_ros2", "decode_topic", "ros2_sink",
           "write_ros2_mcap"]
