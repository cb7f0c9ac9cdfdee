"""MCAP files with JSON messages (``message_encoding = "json"``, ``jsonschema`` schemas).

mcap ships no JSON decoder; :class:`JsonDecoderFactory` is ours (for
``McapReader.iter_decoded_messages``), and the reader decodes a whole topic with one
``json.loads`` over the joined messages. One flat object per message; field names come from
``[mapping.columns]``, units from ``[mapping.units]``; time from the ``columns.time`` field
(``time_source = "header"``) or the MCAP log time (``"log"``). Our writer puts the time in
seconds from the log's start, written with ``repr`` so floats round-trip exactly; a non-finite
value is written as Python's ``NaN``/``Infinity`` token (and a ``null`` reads as NaN), so the
validation, not the writer, rejects it.
"""

from __future__ import annotations

import json
from typing import Any, Callable

import numpy as np
from mcap.decoder import DecoderFactory
from mcap.records import Schema

from ..errors import LogFormatError
from .decoded import optional_signal
from .mapping import Mapping
from .mcap_io import CHUNK_SIZE, OutChannel, RawTopic, ScanResult, merge_streams, write_mcap
from .metadata import METADATA_NAME, metadata_record
from .trial import Trial
from .units import to_si
from .writer_common import signal_columns, stamps_ns, time_origin

CONTROL_SCHEMA = "iso15066/ControlSample"
FORCE_SCHEMA = "iso15066/ForceSample"
_OPTIONAL = ("motor_velocity", "load_position", "online_estimate")


class JsonDecoderFactory(DecoderFactory):
    """Decodes ``json`` messages to Python objects (mcap has no JSON decoder of its own)."""

    def decoder_for(
        self, message_encoding: str, schema: Schema | None
    ) -> Callable[[bytes], Any] | None:
        if message_encoding != "json":
            return None
        return json.loads


def _schema(title: str, fields: list[str]) -> bytes:
    schema = {
        "title": title,
        "type": "object",
        "properties": {name: {"type": "number"} for name in fields},
        "required": fields,
    }
    return json.dumps(schema, sort_keys=True, separators=(",", ":")).encode()


def write_json_mcap(
    trial: Trial, mapping: Mapping, *, chunk_size: int = CHUNK_SIZE, enable_crcs: bool = True
) -> bytes:
    """The bytes of a JSON-encoded MCAP file holding ``trial`` (deterministic)."""
    if mapping.units.time != "s":
        raise ValueError("the JSON writer writes times in s; use a mapping with units.time = 's'")
    origin = time_origin(trial)
    columns = signal_columns(trial, mapping)
    names = mapping.columns
    control_fields = [("time", trial.t), ("motor_position", columns["motor_position"]),
                      ("motor_torque", columns["motor_torque"])]
    control_fields += [(n, columns[n]) for n in _OPTIONAL if columns[n] is not None]
    keys = [getattr(names, n) for n, _ in control_fields]
    control_rows = list(zip(*[np.asarray(v).tolist() for _, v in control_fields]))
    force_rows = list(zip(trial.force_t.tolist(), columns["force"].tolist()))
    control_ns = stamps_ns(trial.t, origin)
    force_ns = stamps_ns(trial.force_t, origin)
    dumps = json.JSONEncoder(allow_nan=True, separators=(",", ":")).encode
    force_keys = (names.force_time, names.force)

    def messages() -> Any:
        control_list, force_list = control_ns.tolist(), force_ns.tolist()
        for stream, k in merge_streams(control_list, force_list):
            if stream == 0:
                yield 0, control_list[k], dumps(dict(zip(keys, control_rows[k]))).encode()
            else:
                yield 1, force_list[k], dumps(dict(zip(force_keys, force_rows[k]))).encode()

    channels = [
        OutChannel(mapping.control_topic, "json", CONTROL_SCHEMA, "jsonschema", _schema(CONTROL_SCHEMA, keys)),
        OutChannel(mapping.force_topic, "json", FORCE_SCHEMA, "jsonschema", _schema(FORCE_SCHEMA, list(force_keys))),
    ]
    record = metadata_record(trial.meta, origin, trial.actuator, trial.controller)
    return write_mcap("", record, METADATA_NAME, channels, messages(), chunk_size, enable_crcs)


def _load_all(path: str, raw: RawTopic) -> list[dict[str, Any]]:
    if not raw.data:
        raise LogFormatError(f"{path}: topic '{raw.topic}' has no messages")
    try:
        objects = json.loads(b"[" + b",".join(raw.data) + b"]")
    except (ValueError, UnicodeDecodeError) as error:
        raise LogFormatError(f"{path}: topic '{raw.topic}': a message is not valid JSON ({error})") from error
    for index, obj in enumerate(objects):
        if not isinstance(obj, dict):
            raise LogFormatError(f"{path}: topic '{raw.topic}' message {index} is not a JSON object")
    return objects


def _column(path: str, topic: str, objects: list[dict[str, Any]], key: str, required: bool) -> np.ndarray | None:
    if key not in objects[0]:
        if required:
            raise LogFormatError(
                f"{path}: topic '{topic}' has no field '{key}' (fields: {', '.join(objects[0]) or 'none'})"
            )
        return None
    try:
        values = [obj[key] for obj in objects]
    except KeyError:
        index = next(i for i, obj in enumerate(objects) if key not in obj)
        raise LogFormatError(f"{path}: topic '{topic}' message {index} has no field '{key}'") from None
    try:
        array = np.asarray([np.nan if v is None else v for v in values], dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise LogFormatError(f"{path}: topic '{topic}' field '{key}' is not numeric ({error})") from error
    if array.ndim != 1:
        raise LogFormatError(f"{path}: topic '{topic}' field '{key}' is not a number per message")
    return array


def _times(path: str, topic: str, objects: list[dict[str, Any]], key: str) -> np.ndarray:
    """Raw time field: int64 when every value is an integer (ns stamps keep their precision)."""
    values = _column(path, topic, objects, key, True)
    raw = [obj[key] for obj in objects]
    if all(type(v) is int for v in raw):
        return np.asarray(raw, dtype=np.int64)
    return values  # type: ignore[return-value]


def decode_json(scan: ScanResult, mapping: Mapping, torque_constant: float) -> dict[str, Any]:
    """Signals (SI) and raw times of a JSON MCAP scan (see :func:`.mcap_ros2.decode_ros2`).

    Returns ``control_time`` / ``force_time`` (raw field values in ``mapping.units.time``) or
    ``control_ns`` / ``force_ns`` (log times) per ``mapping.time_source``.
    """
    path = scan.path
    control = scan.topics[mapping.control_topic]
    force_topic = scan.topics[mapping.force_topic]
    for raw in (control, force_topic):
        if raw.message_encoding != "json":
            raise LogFormatError(
                f"{path}: topic '{raw.topic}' is {raw.message_encoding or 'unknown'}-encoded; expected json"
            )
    rows = _load_all(path, control)
    force_rows = _load_all(path, force_topic)
    c, u = mapping.columns, mapping.units
    out: dict[str, Any] = {}
    if mapping.time_source == "log":
        out["control_ns"] = np.asarray(control.log_times, dtype=np.int64)
        out["force_ns"] = np.asarray(force_topic.log_times, dtype=np.int64)
    else:
        out["control_time"] = _times(path, control.topic, rows, c.time)
        out["force_time"] = _times(path, force_topic.topic, force_rows, c.force_time)
    col = lambda key, required=True: _column(path, control.topic, rows, key, required)  # noqa: E731
    out["motor_position"] = to_si(col(c.motor_position), u.motor_position)
    out["motor_torque"] = to_si(col(c.motor_torque), u.motor_torque, torque_constant)
    for name in _OPTIONAL:
        values = col(getattr(c, name), False)
        out[name] = optional_signal(None if values is None else to_si(values, getattr(u, name)))
    out["force"] = to_si(_column(path, force_topic.topic, force_rows, c.force, True), u.force)
    return out


__all__ = ["JsonDecoderFactory", "decode_json", "write_json_mcap"]
