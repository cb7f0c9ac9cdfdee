"""One numeric field of any ROS 2 message, streamed out of its CDR bytes (``force_field``).

The path (:mod:`.field_path`) is resolved against the message definitions the file embeds
(``ros2msg`` text with its dependencies, parsed by rosbags as mcap_ros2 parses them: the same
field names a decoded message has). :func:`resolve_field` checks it once per topic: every name
exists, indices are within fixed array sizes, and it ends on one number (int8..uint64,
float32, float64); otherwise a :class:`.field_path.FieldPathError` names where it stopped and
the fields that exist there.

Decoding is the vectorised scheme of :mod:`.cdr` made general: :func:`field_layout` walks the
topic's first message once (CDR rules: 4-byte encapsulation header, each primitive aligned to
its size relative to the end of it, a sequence's elements aligned only when it has any) and
records the byte offset of the wanted numbers and of every string length and sequence count.
Given the schema, those counts alone fix every offset, so :func:`decode_batch` only checks
that a batch's messages have the first one's length, encapsulation and counts, then slices
each wanted number out of one ``(n, length)`` byte matrix. A batch that differs (a string or
sequence that changes length) falls back to rosbags' ``deserialize_cdr``, message by message;
tests hold both equal to mcap_ros2's decoder.
"""

from __future__ import annotations

import functools
import struct
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...errors import LogFormatError
from .cdr_stream import Decoder, schema_typestore
from .columns import BatchSink, GrowingColumn
from .field_path import FieldPath, FieldPathError, render_parts
from .mcap_io import ChannelInfo

class Nodetype:
    """rosbags' parse-tree node kinds (``rosbags.interfaces.Nodetype``, an IntEnum: equal to
    these ints), kept here so that importing the reader does not import rosbags (start-up)."""

    BASE, NAME, ARRAY, SEQUENCE = 1, 2, 3, 4


NUMERIC = {"int8": 1, "uint8": 1, "int16": 2, "uint16": 2, "int32": 4, "uint32": 4,
           "int64": 8, "uint64": 8, "float32": 4, "float64": 8}
"""Numeric ROS 2 primitives [bytes]: what a force may be read from."""

_SIZES = {**NUMERIC, "bool": 1, "byte": 1, "char": 1}
_DTYPE = {"int8": "i1", "uint8": "u1", "int16": "i2", "uint16": "u2", "int32": "i4",
          "uint32": "u4", "int64": "i8", "uint64": "u8", "float32": "f4", "float64": "f8"}
HEADER = "std_msgs/msg/Header"
STAMP_SEC = ("header", "stamp", "sec")
STAMP_NANOSEC = ("header", "stamp", "nanosec")
PLACEHOLDER = "structure_needs_at_least_one_member"
"""The byte ROS 2 serializes for a message without fields (not a field a path can name)."""
_EMPTY = [(PLACEHOLDER, (Nodetype.BASE, ("uint8", 0)))]

Types = dict[str, list[tuple[str, Any]]]


@functools.lru_cache(maxsize=32)
def message_types(schema_name: str, schema_text: str) -> Types:
    """Field definitions of ``schema_name`` and its dependencies (rosbags' parse of the
    ``ros2msg`` text); an empty message gets ROS 2's one-byte placeholder field."""
    from rosbags.typesys import get_types_from_msg

    parsed = get_types_from_msg(schema_text, schema_name)
    return {name: (list(fields) or list(_EMPTY)) for name, (_, fields) in parsed.items()}


def describe(desc: Any) -> str:
    """``float64``, ``geometry_msgs/msg/Vector3``, ``float64[3]``, ``float64[]``."""
    kind, arg = desc
    if kind == Nodetype.BASE:
        return arg[0] + (f"<={arg[1]}" if arg[1] else "")
    if kind == Nodetype.NAME:
        return arg
    if kind == Nodetype.ARRAY:
        return f"{describe(arg[0])}[{arg[1]}]"
    return f"{describe(arg[0])}[{f'<={arg[1]}' if arg[1] else ''}]"


def _fields_text(types: Types, typename: str) -> str:
    return ", ".join(f"{name} ({describe(desc)})" for name, desc in types[typename]
                     if name != PLACEHOLDER) or "none"


def resolve_field(types: Types, schema_name: str, path: FieldPath) -> str:
    """The primitive type (``"float64"``, ...) at ``path`` in ``schema_name``.

    Raises
    ------
    FieldPathError
        A field that does not exist (with the fields of the message where the path stopped),
        an index into a non-array or beyond a fixed array, a path ending on a message, an
        array, a string or a bool.
    """
    desc: Any = (Nodetype.NAME, schema_name)
    for depth, part in enumerate(path.parts):
        where = render_parts(path.parts[:depth])
        kind, arg = desc
        if isinstance(part, int):
            if kind not in (Nodetype.ARRAY, Nodetype.SEQUENCE):
                raise FieldPathError(f"{where} is {describe(desc)}, not an array: no element [{part}]")
            if kind == Nodetype.ARRAY and part >= arg[1]:
                raise FieldPathError(f"{where} is {describe(desc)}: no element [{part}]")
            desc = arg[0]
            continue
        if kind != Nodetype.NAME:
            raise FieldPathError(f"{where} is {describe(desc)}, not a message: no field '{part}'")
        fields = dict(types[arg])
        if part not in fields or part == PLACEHOLDER:
            raise FieldPathError(f"{arg} at {where} has no field '{part}' "
                                 f"(its fields: {_fields_text(types, arg)})")
        desc = fields[part]
    kind, arg = desc
    if kind == Nodetype.BASE and arg[0] in NUMERIC:
        return arg[0]
    if kind == Nodetype.NAME:
        raise FieldPathError(f"{path.text} is a {arg} message, not a number; name one of its "
                             f"fields: {_fields_text(types, arg)}")
    if kind in (Nodetype.ARRAY, Nodetype.SEQUENCE):
        raise FieldPathError(f"{path.text} is an array ({describe(desc)}), not a number; name "
                             f"one element, e.g. '{path.text}[0]'")
    raise FieldPathError(f"{path.text} is a {describe(desc)}, not a number (numeric types: "
                         f"{', '.join(NUMERIC)})")


def has_header(types: Types, schema_name: str) -> bool:
    """The message has a top-level ``header`` (std_msgs/msg/Header) whose stamp is its time."""
    return dict(types[schema_name]).get("header") == (Nodetype.NAME, HEADER)


@dataclass(frozen=True)
class FieldLayout:
    """Byte layout of a topic's messages: length, the bytes that fix it, the wanted numbers.

    ``check`` are the byte indices (encapsulation, every string length and sequence count)
    whose values ``reference`` every message must repeat; ``fields`` maps a path's parts to
    ``(byte offset, numpy dtype)``.
    """

    length: int
    check: np.ndarray
    reference: np.ndarray
    fields: dict[tuple[str | int, ...], tuple[int, str]]


class _Walker:
    """Walks one CDR message by its schema, recording offsets (see the module docstring)."""

    def __init__(self, data: bytes, types: Types, wanted: set[tuple[str | int, ...]]) -> None:
        if data[:2] not in (b"\x00\x01", b"\x00\x00"):
            raise ValueError("not plain CDR")
        self.data, self.types, self.wanted = data, types, wanted
        self.endian = "<" if data[1] == 1 else ">"
        self.pos = 4
        self.counts: list[int] = []
        self.found: dict[tuple[str | int, ...], tuple[int, str]] = {}

    def _align(self, size: int) -> None:
        self.pos += (-(self.pos - 4)) % size

    def _advance(self, size: int) -> None:
        self.pos += size
        if self.pos > len(self.data):
            raise ValueError("CDR message shorter than its schema")

    def _count(self) -> int:
        self._align(4)
        (value,) = struct.unpack_from(self.endian + "I", self.data, self.pos)
        self.counts.append(self.pos)
        self._advance(4)
        return value

    def message(self, typename: str, path: tuple[str | int, ...]) -> None:
        for name, desc in self.types[typename]:
            self.entry(desc, path + (name,))

    def entry(self, desc: Any, path: tuple[str | int, ...]) -> None:
        kind, arg = desc
        if kind == Nodetype.BASE:
            self._base(arg[0], path)
        elif kind == Nodetype.NAME:
            self.message(arg, path)
        elif kind == Nodetype.ARRAY:
            self._elements(arg[0], arg[1], path)
        else:
            self._elements(arg[0], self._count(), path)

    def _base(self, name: str, path: tuple[str | int, ...]) -> None:
        if name == "string":
            length = self._count()
            if length == 0:
                raise ValueError("CDR string without its terminator")
            self._advance(length)
            return
        if name not in _SIZES:
            raise ValueError(f"no fixed layout for {name}")
        size = _SIZES[name]
        self._align(size)
        if path in self.wanted:
            self.found[path] = (self.pos, self.endian + _DTYPE[name])
        self._advance(size)

    def _elements(self, sub: Any, count: int, path: tuple[str | int, ...]) -> None:
        if sub[0] == Nodetype.BASE and sub[1][0] in _SIZES:
            name, size = sub[1][0], _SIZES[sub[1][0]]
            if count:
                self._align(size)
            for wanted in self.wanted:
                index = wanted[-1]
                if (wanted[:-1] == path and isinstance(index, int) and index < count
                        and name in NUMERIC):
                    self.found[wanted] = (self.pos + index * size, self.endian + _DTYPE[name])
            self._advance(count * size)
            return
        for index in range(count):
            self.entry(sub, path + (index,))


def field_layout(first: bytes, types: Types, schema_name: str,
                 wanted: list[tuple[str | int, ...]]) -> FieldLayout:
    """The layout of ``first`` (``ValueError`` when it does not parse, or a wanted element
    lies beyond the end of a sequence)."""
    walker = _Walker(first, types, set(wanted))
    walker.message(schema_name, ())
    if not 0 <= len(first) - walker.pos < 8:
        raise ValueError("CDR message longer than its schema")
    missing = [w for w in wanted if w not in walker.found]
    if missing:
        raise ValueError(f"no element {render_parts(missing[0])} in the first message")
    check = np.array([0, 1] + [p + k for p in walker.counts for k in range(4)], dtype=np.intp)
    reference = np.frombuffer(first, dtype=np.uint8)[check].copy()
    return FieldLayout(len(first), check, reference, walker.found)


def decode_batch(batch: list[bytes], layout: FieldLayout) -> dict[tuple[str | int, ...], np.ndarray] | None:
    """The wanted numbers of every message of ``batch`` (int64 for the integer types that fit,
    float64 otherwise), or None when a message does not have ``layout``."""
    n, length = len(batch), layout.length
    blob = b"".join(batch)
    if len(blob) != n * length:
        return None
    matrix = np.frombuffer(blob, dtype=np.uint8).reshape(n, length)
    if not bool((matrix[:, layout.check] == layout.reference).all()):
        return None
    out = {}
    for path, (offset, dtype) in layout.fields.items():
        size = np.dtype(dtype).itemsize
        values = np.ascontiguousarray(matrix[:, offset : offset + size]).view(dtype)[:, 0]
        exact_int = values.dtype.kind == "i" or (values.dtype.kind == "u" and size < 8)
        out[path] = values.astype(np.int64 if exact_int else np.float64)  # uint64: float64
    return out


def value_at(message: Any, parts: tuple[str | int, ...]) -> Any:
    """The value at ``parts`` of a decoded message object (attributes and indices)."""
    value = message
    for part in parts:
        value = value[part] if isinstance(part, int) else getattr(value, part)
    return value


class FieldColumns(BatchSink):
    """Streaming sink of one topic of any ROS 2 type: the wanted numeric fields as float64
    columns and, with ``stamped``, the header stamps [ns].

    ``fields`` maps a column name to its path; ``key`` names the ``[mapping]`` setting the
    paths come from (for messages). A path that does not resolve against the file's schema is
    kept as the sink's error (raised by :meth:`result`, one line naming file, topic, type,
    path and the fields there).
    """

    def __init__(self, info: ChannelInfo, expected: int | None = None, *, path: str,
                 fields: dict[str, FieldPath], key: str, stamped: bool,
                 decoder: Decoder = "fast", keep_log_times: bool = False) -> None:  # noqa: D107
        super().__init__(info, expected, path=path, keep_log_times=keep_log_times)
        self.decoder = decoder
        self.fields = fields
        self.key = key
        self.stamped = stamped
        self.types: Types = {}
        self.base_types: dict[str, str] = {}
        self._wanted = [p.parts for p in fields.values()] + ([STAMP_SEC, STAMP_NANOSEC] if stamped else [])
        self._columns = {k: GrowingColumn(np.float64, self._capacity) for k in fields}
        self._stamps = GrowingColumn(np.int64, self._capacity) if stamped else None
        self._layout: FieldLayout | None = None
        self._started = False
        self.fallback_batches = 0
        """Batches decoded by rosbags because they did not have the first message's layout."""
        self._schema_text = info.schema_data.decode("utf-8", errors="replace")
        self.error = self._resolve()

    def _where(self) -> str:
        return f"{self.path}: topic '{self.topic}' ({self.schema_name or 'no schema'})"

    def _resolve(self) -> LogFormatError | None:
        if self.schema_encoding != "ros2msg" or not self.schema_name:
            return LogFormatError(f"{self._where()}: schema encoding "
                                  f"{self.schema_encoding or 'none'!r}; expected ros2msg "
                                  "definitions to find the force field in")
        try:
            self.types = message_types(self.schema_name, self._schema_text)
        except Exception as error:  # noqa: BLE001 - rosbags raises its own parse errors
            return LogFormatError(f"{self._where()}: cannot parse the message definition "
                                  f"({type(error).__name__}: {error})")
        for name, field_path in self.fields.items():
            try:
                self.base_types[name] = resolve_field(self.types, self.schema_name, field_path)
            except FieldPathError as error:
                return LogFormatError(f"{self._where()}: {self.key}: {error}")
        if self.stamped and not has_header(self.types, self.schema_name):
            return LogFormatError(
                f"{self._where()}: no header.stamp to take the time from (its fields: "
                f"{_fields_text(self.types, self.schema_name)}); set [mapping] time_source = "
                "\"log\" to use the MCAP log times"
            )
        return None

    def _decode(self, batch: list[bytes]) -> None:
        if not self._started:
            self._started = True
            if self.decoder == "fast":
                try:
                    self._layout = field_layout(batch[0], self.types, self.schema_name, self._wanted)
                except (ValueError, struct.error, KeyError):
                    self._layout = None
        decoded = decode_batch(batch, self._layout) if self._layout is not None else None
        if decoded is None:
            decoded = self._decode_with_rosbags(batch)
            self.fallback_batches += 1
        for name, column in self._columns.items():
            column.extend(decoded[self.fields[name].parts])
        if self._stamps is not None:
            self._stamps.extend(decoded[STAMP_SEC] * 1_000_000_000 + decoded[STAMP_NANOSEC])

    def _decode_with_rosbags(self, batch: list[bytes]) -> dict[tuple[str | int, ...], np.ndarray]:
        store = schema_typestore(self.schema_name, self._schema_text)
        rows: list[list[Any]] = []
        for offset, data in enumerate(batch):
            index = self._decoded + offset
            try:
                message = store.deserialize_cdr(data, self.schema_name)
            except Exception as error:  # noqa: BLE001 - corrupt CDR raises many kinds
                raise LogFormatError(f"{self._where()} message {index}: cannot decode "
                                     f"({type(error).__name__}: {error})") from error
            row = []
            for parts in self._wanted:
                try:
                    row.append(value_at(message, parts))
                except IndexError:
                    raise LogFormatError(
                        f"{self._where()} message {index}: {self.key}: "
                        f"{render_parts(parts[:-1])} has "
                        f"{len(value_at(message, parts[:-1]))} elements: no element [{parts[-1]}]"
                    ) from None
            rows.append(row)
        out = {}
        for k, parts in enumerate(self._wanted):
            values = [row[k] for row in rows]
            integer = parts in (STAMP_SEC, STAMP_NANOSEC)
            out[parts] = np.asarray(values, dtype=np.int64 if integer else np.float64)
        return out

    def column(self, name: str) -> np.ndarray:
        """The values [field units] of column ``name`` (the sink gives them up: call once)."""
        return self._columns[name].finish()

    def stamps(self) -> np.ndarray:
        """Header stamps [ns, int64] (only when made with ``stamped``)."""
        assert self._stamps is not None, "made without stamped"
        return self._stamps.finish()


__all__ = ["FieldColumns", "FieldLayout", "decode_batch", "field_layout", "has_header",
           "message_types", "resolve_field"]
