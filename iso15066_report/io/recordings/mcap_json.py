"""MCAP files with JSON messages (``message_encoding = "json"``, ``jsonschema`` schemas).

mcap ships no JSON decoder; :class:`JsonDecoderFactory` is ours (for
``McapReader.iter_decoded_messages``), and the reader streams: :class:`JsonColumns` parses a
batch of messages with one ``json.loads`` over the joined batch and appends the mapped fields
to growing columns. One flat object per message; field names come from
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

from ...errors import LogFormatError
from .decoded import optional_signal
from .field_path import FieldPath, FieldPathError, check_json_number, json_value
from .mapping import Mapping, force_from_fields
from .columns import BatchSink, GrowingColumn
from .mcap_io import (CHUNK_SIZE, ChannelInfo, Compression, ScanResult, TopicSink,
                      merge_streams, write_mcap)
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
    trial: Trial, mapping: Mapping, *, chunk_size: int = CHUNK_SIZE, enable_crcs: bool = True,
    compression: Compression = "none",
) -> bytes:
    """The bytes of a JSON-encoded MCAP file holding ``trial`` (deterministic); chunks
    compressed with ``compression``."""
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
        ChannelInfo(mapping.control_topic, "json", CONTROL_SCHEMA, "jsonschema", _schema(CONTROL_SCHEMA, keys)),
        ChannelInfo(mapping.force_topic, "json", FORCE_SCHEMA, "jsonschema", _schema(FORCE_SCHEMA, list(force_keys))),
    ]
    record = metadata_record(trial.meta, origin, trial.actuator, trial.controller)
    return write_mcap("", record, METADATA_NAME, channels, messages(), chunk_size, enable_crcs,
                      compression)


class JsonColumns(BatchSink):
    """Streaming sink of a JSON topic: messages parsed in batches (one ``json.loads`` over a
    batch's joined messages), the wanted fields appended to growing float64 columns.

    ``keys`` are ``(field, required)`` in the order they are checked, a field being a top-level
    name or a :class:`.field_path.FieldPath` into nested objects (``force_field``, checked on
    the first message: it must lead to a number; named in messages by ``key``); ``time_key`` is
    the time field, kept as int64 while every value is an integer (ns stamps keep their
    precision).
    """

    def __init__(
        self,
        info: ChannelInfo,
        expected: int | None = None,
        *,
        path: str,
        keys: list[tuple[str | FieldPath, bool]],
        time_key: str | None = None,
        keep_log_times: bool = False,
        key: str = "[mapping] force_field",
    ) -> None:  # noqa: D107
        super().__init__(info, expected, path=path, keep_log_times=keep_log_times)
        self._keys: list[tuple[str | FieldPath, bool]] = (
            [(time_key, True)] if time_key is not None else []) + keys
        self._time_key = time_key
        self._key = key
        self._columns: dict[str, GrowingColumn] | None = None
        self._paths: dict[str, FieldPath] = {}

    def _decode(self, batch: list[bytes]) -> None:
        path, topic = self.path, self.topic
        try:
            objects = json.loads(b"[" + b",".join(batch) + b"]")
        except (ValueError, UnicodeDecodeError) as error:
            raise LogFormatError(f"{path}: topic '{topic}': a message is not valid JSON ({error})") from error
        for offset, obj in enumerate(objects):
            if not isinstance(obj, dict):
                raise LogFormatError(f"{path}: topic '{topic}' message {self._decoded + offset} is not a JSON object")
        if self._columns is None:
            self._columns = {}
            for key, required in self._keys:
                if isinstance(key, FieldPath):
                    try:
                        check_json_number(json_value(objects[0], key), key)
                    except FieldPathError as error:
                        schema = self.schema_name or "no schema"
                        raise LogFormatError(f"{path}: topic '{topic}' ({schema}): "
                                             f"{self._key}: {error}") from None
                    self._paths[str(key)] = key
                    self._columns[str(key)] = GrowingColumn(np.float64, self._capacity)
                elif key in objects[0]:
                    dtype = np.int64 if key == self._time_key else np.float64
                    self._columns[key] = GrowingColumn(dtype, self._capacity)
                elif required:
                    raise LogFormatError(
                        f"{path}: topic '{topic}' has no field '{key}' (fields: {', '.join(objects[0]) or 'none'})"
                    )
        for key, column in self._columns.items():
            if key in self._paths:
                column.extend(self._path_values(objects, self._paths[key]))
                continue
            try:
                values = [obj[key] for obj in objects]
            except KeyError:
                index = next(i for i, obj in enumerate(objects) if key not in obj)
                raise LogFormatError(
                    f"{path}: topic '{topic}' message {self._decoded + index} has no field '{key}'"
                ) from None
            try:
                array = np.asarray([np.nan if v is None else v for v in values], dtype=np.float64)
            except (TypeError, ValueError) as error:
                raise LogFormatError(f"{path}: topic '{topic}' field '{key}' is not numeric ({error})") from error
            if array.ndim != 1:
                raise LogFormatError(f"{path}: topic '{topic}' field '{key}' is not a number per message")
            if column.dtype == np.int64:
                if all(type(v) is int for v in values):
                    column.extend(np.asarray(values, dtype=np.int64))
                    continue
                column.astype(np.float64)
            column.extend(array)

    def _path_values(self, objects: list[Any], field_path: FieldPath) -> np.ndarray:
        """The numbers at ``field_path`` of each object (null: NaN); one line naming the
        message otherwise."""
        parts = field_path.parts
        values = []
        for offset, obj in enumerate(objects):
            value = obj
            try:
                for part in parts:
                    value = value[part]
            except (KeyError, IndexError, TypeError):
                value = _Missing
            if value is None:
                value = np.nan
            elif type(value) not in (float, int):  # bool, str, dict, list or missing
                index = self._decoded + offset
                try:
                    check_json_number(json_value(obj, field_path), field_path)
                except FieldPathError as error:
                    problem = str(error)
                else:  # pragma: no cover - check_json_number accepts only what passed above
                    problem = "not a number"
                raise LogFormatError(f"{self.path}: topic '{self.topic}' message {index}: "
                                     f"{self._key}: {problem}")
            values.append(value)
        return np.asarray(values, dtype=np.float64)

    def column(self, key: str) -> np.ndarray | None:
        """The values of field ``key`` (None when an optional field is absent)."""
        assert self._columns is not None
        column = self._columns.get(key)
        return None if column is None else column.finish()


class _Missing:
    """Marks a path that is not in a message (never a JSON value)."""


def force_key(mapping: Mapping) -> str | FieldPath:
    """The force's field in a JSON force message: ``force_field``'s path when given, else the
    top-level ``[mapping.columns] force``."""
    if mapping.force_field is not None:
        return mapping.force_paths()["force"]
    return mapping.columns.force


def json_sink(info: ChannelInfo, expected: int | None, *, path: str, mapping: Mapping, role: str) -> TopicSink:
    """The sink for the ``role`` ("control" or "force") topic of a JSON MCAP file (a counting
    sink when the topic is not JSON-encoded: :func:`decode_json` then says so)."""
    if info.message_encoding != "json":
        return TopicSink(info, expected)
    c = mapping.columns
    header = mapping.time_source != "log"
    if role == "control":
        keys = [(c.motor_position, True), (c.motor_torque, True)]
        keys += [(getattr(c, name), False) for name in _OPTIONAL]
        time_key = c.time
    else:
        keys, time_key = [(force_key(mapping), True)], c.force_time
    return JsonColumns(
        info, expected, path=path, keys=keys, time_key=time_key if header else None,
        keep_log_times=not header, key=mapping.force_key(),
    )


def decode_json(scan: ScanResult, mapping: Mapping, torque_constant: float) -> dict[str, Any]:
    """Signals (SI) and raw times of a JSON MCAP scan (see :func:`.mcap_ros2.decode_ros2`).

    Returns ``control_time`` / ``force_time`` (raw field values in ``mapping.units.time``) or
    ``control_ns`` / ``force_ns`` (log times) per ``mapping.time_source``.
    """
    path = scan.path
    control_sink = scan.topics[mapping.control_topic]
    force_sink = scan.topics[mapping.force_topic]
    for raw in (control_sink, force_sink):
        if raw.message_encoding != "json":
            raise LogFormatError(
                f"{path}: topic '{raw.topic}' is {raw.message_encoding or 'unknown'}-encoded; expected json"
            )
    control = control_sink.result()  # type: ignore[attr-defined]
    force = force_sink.result()  # type: ignore[attr-defined]
    c, u = mapping.columns, mapping.units
    out: dict[str, Any] = {}
    if mapping.time_source == "log":
        out["control_ns"] = control.log_times()
        out["force_ns"] = force.log_times()
    else:
        out["control_time"] = control.column(c.time)
        out["force_time"] = force.column(c.force_time)
    out["motor_position"] = to_si(control.column(c.motor_position), u.motor_position)
    out["motor_torque"] = to_si(control.column(c.motor_torque), u.motor_torque, torque_constant)
    for name in _OPTIONAL:
        values = control.column(getattr(c, name))
        out[name] = optional_signal(None if values is None else to_si(values, getattr(u, name)))
    values = force.column(str(force_key(mapping)))
    if mapping.force_field is None:  # [mapping.columns] force: a force in units.force
        out["force"] = to_si(values, u.force)
    else:
        out["force"] = force_from_fields(lambda _: values, mapping)
    return out


__all__ = ["JsonColumns", "JsonDecoderFactory", "decode_json", "json_sink", "write_json_mcap"]
