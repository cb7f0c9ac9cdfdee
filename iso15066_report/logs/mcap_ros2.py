"""MCAP files with ROS 2 messages: ``sensor_msgs/msg/JointState`` + ``geometry_msgs/msg/WrenchStamped``.

Writing uses mcap-ros2-support's ``Writer`` (the ROS 2 message definitions of
:data:`.cdr.MSGDEFS` are embedded as ``ros2msg`` schemas) with a fixed ``library`` string.
Reading takes the message definitions from the file: when they define the standard layouts the
vectorised decoder of :mod:`.cdr` is used, otherwise rosbags' ``deserialize_cdr`` with the
types registered from the file. Measured by ``benchmarks/ingest.py`` on a 60 s trial (180 000
messages): vectorised 0.16 us per message, rosbags 4.5 us, mcap-ros2-support 21 us; a bare
``mcap`` iteration costs 8.7 us (``make_reader``) or 3.4 us (``NonSeekingReader``). The mapping of joints and
fields to signals is described in :mod:`.mapping`.
"""

from __future__ import annotations

import functools
import io
from struct import error as struct_error
from typing import Any, Literal

import numpy as np
from mcap.writer import CompressionType
from mcap.writer import Writer as McapWriter
from mcap_ros2.writer import Writer as Ros2Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from ..errors import LogFormatError
from .cdr import JOINT_STATE, MSGDEFS, WRENCH_STAMPED, decode_fixed, jointstate_layout, wrench_layout
from .decoded import optional_signal
from .mapping import Mapping
from .mcap_io import CHUNK_SIZE, LIBRARY, RawTopic, ScanResult, merge_streams
from .metadata import METADATA_NAME, metadata_record
from .trial import Trial
from .units import to_si
from .writer_common import force_vector, signal_columns, stamps_ns, time_origin

Decoder = Literal["fast", "rosbags"]


class _DeterministicRos2Writer(Ros2Writer):
    """mcap-ros2-support's writer with a fixed library string, uncompressed chunks, CRCs."""

    def __init__(self, output: io.BytesIO, chunk_size: int, enable_crcs: bool) -> None:  # noqa: D107
        self._writer = McapWriter(
            output=output,
            chunk_size=chunk_size,
            compression=CompressionType.NONE,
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
    trial: Trial, mapping: Mapping, *, chunk_size: int = CHUNK_SIZE, enable_crcs: bool = True
) -> bytes:
    """The bytes of a ROS 2 MCAP file holding ``trial`` (deterministic).

    ``chunk_size`` [bytes] and ``enable_crcs`` exist for the robustness tests (small chunks,
    files without CRCs as some recorders write them).
    """
    origin = time_origin(trial)
    control_stamps = stamps_ns(trial.t, origin).tolist()
    force_stamps = stamps_ns(trial.force_t, origin).tolist()
    names, arrays = _joint_arrays(trial, mapping)
    rows = {k: (v.tolist() if v is not None else None) for k, v in arrays.items()}
    force_rows = force_vector(signal_columns(trial, mapping)["force"], mapping.force_axis).tolist()
    out = io.BytesIO()
    writer = _DeterministicRos2Writer(out, chunk_size, enable_crcs)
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
            fx, fy, fz = force_rows[k]
            message = {
                "header": _header(stamp),
                "wrench": {"force": {"x": fx, "y": fy, "z": fz}, "torque": {"x": 0.0, "y": 0.0, "z": 0.0}},
            }
            writer.write_message(mapping.force_topic, wrench_schema, message, stamp, stamp, k)
    writer.finish()
    return out.getvalue()


def _header(stamp_ns: int) -> dict[str, Any]:
    sec, nanosec = divmod(stamp_ns, 1_000_000_000)
    return {"stamp": {"sec": sec, "nanosec": nanosec}, "frame_id": ""}


@functools.lru_cache(maxsize=32)
def _typestore(schema_name: str, schema_text: str) -> Any:
    store = get_typestore(Stores.EMPTY)
    store.register(get_types_from_msg(schema_text, schema_name))
    return store


@functools.lru_cache(maxsize=32)
def _is_standard(schema_name: str, schema_text: str) -> bool:
    try:
        theirs = get_types_from_msg(schema_text, schema_name)
    except Exception:  # noqa: BLE001 - an unparsable definition is simply not the standard one
        return False
    return theirs == get_types_from_msg(MSGDEFS[schema_name], schema_name)


def decode_topic(
    path: str, raw: RawTopic, decoder: Decoder = "fast"
) -> tuple[np.ndarray, tuple[str, ...], dict[str, np.ndarray]]:
    """Header stamps [ns], joint names and float64 fields ``(n, count)`` of one topic.

    JointState fields: ``position``, ``velocity``, ``effort``; WrenchStamped: ``wrench``
    (force x, y, z, torque x, y, z).
    """
    if not raw.data:
        raise LogFormatError(f"{path}: topic '{raw.topic}' has no messages")
    schema_text = raw.schema_data.decode("utf-8", errors="replace")
    layout_of = jointstate_layout if raw.schema_name == JOINT_STATE else wrench_layout
    if decoder == "fast" and _is_standard(raw.schema_name, schema_text):
        try:
            layout = layout_of(raw.data[0])
        except (ValueError, struct_error, UnicodeDecodeError):
            layout = None
        if layout is not None:
            decoded = decode_fixed(raw.data, layout)
            if decoded is not None:
                return decoded[0], layout.names, decoded[1]
    return _decode_with_rosbags(path, raw, schema_text)


def _decode_with_rosbags(
    path: str, raw: RawTopic, schema_text: str
) -> tuple[np.ndarray, tuple[str, ...], dict[str, np.ndarray]]:
    try:
        store = _typestore(raw.schema_name, schema_text)
    except Exception as error:  # noqa: BLE001 - rosbags raises its own parse errors
        raise LogFormatError(
            f"{path}: topic '{raw.topic}': cannot parse the message definition of "
            f"{raw.schema_name} ({type(error).__name__}: {error})"
        ) from error
    stamps = np.empty(len(raw.data), dtype=np.int64)
    names: tuple[str, ...] = ()
    rows: dict[str, list[Any]] = {}
    is_joint = raw.schema_name == JOINT_STATE
    for index, data in enumerate(raw.data):
        try:
            message = store.deserialize_cdr(data, raw.schema_name)
            stamps[index] = message.header.stamp.sec * 1_000_000_000 + message.header.stamp.nanosec
            if is_joint:
                these = tuple(message.name)
                fields = {"position": message.position, "velocity": message.velocity, "effort": message.effort}
            else:
                w = message.wrench
                these = ()
                fields = {"wrench": [w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z]}
        except Exception as error:  # noqa: BLE001 - corrupt CDR raises many kinds
            raise LogFormatError(
                f"{path}: topic '{raw.topic}' message {index}: cannot decode "
                f"{raw.schema_name} ({type(error).__name__}: {error})"
            ) from error
        if index == 0:
            names = these
            rows = {k: [] for k in fields}
        elif these != names:
            raise LogFormatError(
                f"{path}: topic '{raw.topic}' message {index}: joint names {list(these)} "
                f"differ from the first message's {list(names)}"
            )
        for key, value in fields.items():
            rows[key].append(np.asarray(value, dtype=np.float64))
    out = {}
    for key, values in rows.items():
        lengths = {v.size for v in values}
        if len(lengths) != 1:
            first_bad = next(i for i, v in enumerate(values) if v.size != values[0].size)
            raise LogFormatError(
                f"{path}: topic '{raw.topic}' field '{key}' changes length at message {first_bad}"
            )
        out[key] = np.vstack(values) if values[0].size else np.empty((len(values), 0))
    return stamps, names, out


def decode_ros2(
    scan: ScanResult, mapping: Mapping, torque_constant: float, decoder: Decoder = "fast"
) -> dict[str, Any]:
    """Signals (SI) and integer times of a ROS 2 MCAP scan: keys of :class:`DecodedLog`
    plus ``control_ns`` / ``force_ns`` (stamps or log times per ``mapping.time_source``)."""
    path = scan.path
    joint_raw = scan.topics[mapping.control_topic]
    force_raw = scan.topics[mapping.force_topic]
    for raw, expected in ((joint_raw, JOINT_STATE), (force_raw, WRENCH_STAMPED)):
        if raw.schema_name != expected or raw.message_encoding != "cdr":
            raise LogFormatError(
                f"{path}: topic '{raw.topic}' holds {raw.schema_name or 'schemaless'} "
                f"({raw.message_encoding}) messages; expected {expected} (cdr)"
            )
    stamps, names, fields = decode_topic(path, joint_raw, decoder)
    force_stamps, _, force_fields = decode_topic(path, force_raw, decoder)
    if mapping.time_source == "log":
        stamps = np.asarray(joint_raw.log_times, dtype=np.int64)
        force_stamps = np.asarray(force_raw.log_times, dtype=np.int64)

    def joint(name: str, field: str, required: bool) -> np.ndarray | None:
        if name not in names:
            if required:
                raise LogFormatError(
                    f"{path}: topic '{joint_raw.topic}' has no joint '{name}' "
                    f"(joints: {', '.join(names) or 'none'})"
                )
            return None
        values = fields[field]
        if values.shape[1] == 0:
            if required:
                raise LogFormatError(
                    f"{path}: topic '{joint_raw.topic}' joint '{name}' has no {field} values"
                )
            return None
        index = names.index(name)
        if index >= values.shape[1]:
            raise LogFormatError(
                f"{path}: topic '{joint_raw.topic}' has {values.shape[1]} {field} values per "
                f"message for {len(names)} joints ({', '.join(names)}): none for joint '{name}'"
            )
        return values[:, index]

    units = mapping.units
    motor_position = joint(mapping.motor_joint, "position", True)
    motor_torque = joint(mapping.motor_joint, "effort", True)
    motor_velocity = joint(mapping.motor_joint, "velocity", False)
    load_position = joint(mapping.load_joint, "position", False)
    estimate = joint(mapping.estimate_joint, mapping.estimate_field, False)
    wrench = force_fields["wrench"]
    axis = mapping.force_axis
    if axis == "norm":
        force = np.sqrt(np.sum(wrench[:, :3] ** 2, axis=1))
    else:
        force = wrench[:, "xyz".index(axis[-1])] * (-1.0 if axis.startswith("-") else 1.0)
    return {
        "control_ns": stamps,
        "force_ns": force_stamps,
        "motor_position": to_si(motor_position, units.motor_position),
        "motor_torque": to_si(motor_torque, units.motor_torque, torque_constant),
        "motor_velocity": optional_signal(None if motor_velocity is None else to_si(motor_velocity, units.motor_velocity)),
        "load_position": optional_signal(None if load_position is None else to_si(load_position, units.load_position)),
        "online_estimate": optional_signal(None if estimate is None else to_si(estimate, units.online_estimate)),
        "force": to_si(force, units.force),
    }


__all__ = ["Decoder", "decode_ros2", "decode_topic", "write_ros2_mcap"]
