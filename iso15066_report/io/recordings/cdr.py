"""Vectorised little-endian CDR decoding of ``JointState`` and ``WrenchStamped`` messages.

A recording holds thousands of messages of one fixed layout (same joint names, same
frame_id, same array lengths), so the byte offset of every field is the same in each message.
:func:`jointstate_layout` / :func:`wrench_layout` walk the first message once (CDR rules:
4-byte encapsulation header, alignment relative to the end of it); :func:`decode_fixed` then
checks that every message has that length and the same structural bytes (counts, lengths,
names, padding), and slices all stamps and float64 fields out of one ``(n, length)`` byte
matrix. When the layout varies, :func:`decode_fixed` returns None and the reader falls back to
the library decoder (rosbags ``deserialize_cdr``); tests hold both equal.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

import numpy as np

CDR_LE = b"\x00\x01"

JOINT_STATE = "sensor_msgs/msg/JointState"
WRENCH_STAMPED = "geometry_msgs/msg/WrenchStamped"

_SEP = "=" * 80 + "\n"
_HEADER_DEFS = (
    _SEP + "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n"
    + _SEP + "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"
)
MSGDEFS: dict[str, str] = {
    JOINT_STATE: (
        "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\n"
        "float64[] effort\n" + _HEADER_DEFS
    ),
    WRENCH_STAMPED: (
        "std_msgs/Header header\ngeometry_msgs/Wrench wrench\n" + _HEADER_DEFS
        + _SEP + "MSG: geometry_msgs/Wrench\ngeometry_msgs/Vector3 force\n"
        "geometry_msgs/Vector3 torque\n"
        + _SEP + "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n"
    ),
}
"""ROS 2 message definitions (``ros2msg`` text with dependencies, as rosbag2 embeds them)."""


@dataclass(frozen=True)
class Layout:
    """Byte layout of one message: total length, names, and float64 fields by offset."""

    length: int
    frame_id: str
    names: tuple[str, ...]
    arrays: dict[str, tuple[int, int]]  # field -> (byte offset, element count)


class _Walker:
    def __init__(self, data: bytes) -> None:
        if data[:2] != CDR_LE:
            raise ValueError("not little-endian CDR")
        self.data = data
        self.pos = 4

    def align(self, size: int) -> None:
        self.pos += (-(self.pos - 4)) % size

    def u32(self) -> int:
        self.align(4)
        (value,) = struct.unpack_from("<I", self.data, self.pos)
        self.pos += 4
        return value

    def string(self) -> str:
        length = self.u32()
        if length == 0 or self.pos + length > len(self.data):
            raise ValueError("bad CDR string length")
        text = self.data[self.pos : self.pos + length - 1].decode("utf-8")
        self.pos += length
        return text

    def float64s(self, count: int) -> int:
        if count:
            self.align(8)
        offset = self.pos
        self.pos += 8 * count
        if self.pos > len(self.data):
            raise ValueError("CDR array runs past the message")
        return offset


def _header(walker: _Walker) -> str:
    walker.pos = 12  # int32 sec at 4, uint32 nanosec at 8
    return walker.string()


def jointstate_layout(data: bytes) -> Layout:
    """Layout of one CDR ``JointState`` message (``ValueError`` if it does not parse)."""
    walker = _Walker(data)
    frame_id = _header(walker)
    names = tuple(walker.string() for _ in range(walker.u32()))
    arrays = {}
    for name in ("position", "velocity", "effort"):
        count = walker.u32()
        arrays[name] = (walker.float64s(count), count)
    _check_end(walker)
    return Layout(len(data), frame_id, names, arrays)


def wrench_layout(data: bytes) -> Layout:
    """Layout of one CDR ``WrenchStamped`` message."""
    walker = _Walker(data)
    frame_id = _header(walker)
    offset = walker.float64s(6)
    _check_end(walker)
    return Layout(len(data), frame_id, (), {"wrench": (offset, 6)})


def _check_end(walker: _Walker) -> None:
    if not 0 <= len(walker.data) - walker.pos < 8:
        raise ValueError("CDR message longer than its layout")


def decode_fixed(
    messages: list[bytes], layout: Layout, first: bytes | None = None
) -> tuple[np.ndarray, dict[str, np.ndarray]] | None:
    """Header stamps [ns, int64] and float64 fields ``(n, count)`` of all ``messages``.

    Returns None when any message differs from ``layout`` in length or structural bytes, those
    of ``first`` (the topic's first message, when ``messages`` is a later batch) or else of
    ``messages[0]``.
    """
    n = len(messages)
    length = layout.length
    blob = b"".join(messages)
    if len(blob) != n * length or (first is not None and len(first) != length):
        return None
    matrix = np.frombuffer(blob, dtype=np.uint8).reshape(n, length)
    structural = np.ones(length, dtype=bool)
    structural[4:12] = False
    for offset, count in layout.arrays.values():
        structural[offset : offset + 8 * count] = False
    fixed = matrix[:, structural]
    reference = fixed[0] if first is None else np.frombuffer(first, dtype=np.uint8)[structural]
    if (n > 1 or first is not None) and not bool((fixed == reference).all()):
        return None
    seconds = np.ascontiguousarray(matrix[:, 4:8]).view("<i4")[:, 0].astype(np.int64)
    nanoseconds = np.ascontiguousarray(matrix[:, 8:12]).view("<u4")[:, 0].astype(np.int64)
    stamps = seconds * 1_000_000_000 + nanoseconds
    fields = {}
    for name, (offset, count) in layout.arrays.items():
        block = np.ascontiguousarray(matrix[:, offset : offset + 8 * count])
        fields[name] = block.view("<f8").reshape(n, count)
    return stamps, fields
