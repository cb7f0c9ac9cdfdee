"""Streaming decode of a ROS 2 CDR topic (``JointState``, ``WrenchStamped``) into columns.

:class:`CdrColumns` is the :class:`~.mcap_io.TopicSink` of the ROS 2 reader: messages arrive
one by one from the scan and are decoded in batches (the vectorised decoder
of :mod:`.cdr` when the file's message definition is the standard one and the batch has the
first message's layout, else rosbags' ``deserialize_cdr`` with the types registered from the
file), and only the wanted columns (e.g. the motor joint's position and effort, one force
axis) are appended to growing arrays (:mod:`.columns`; batching and the kept decoding error:
:class:`.columns.BatchSink`).
"""

from __future__ import annotations

import functools
from struct import error as struct_error
from typing import Any, Iterable, Literal

import numpy as np
from ...errors import LogFormatError
from .cdr import JOINT_STATE, MSGDEFS, Layout, decode_fixed, jointstate_layout, wrench_layout
from .columns import BatchSink, GrowingColumn
from .mcap_io import ChannelInfo

Decoder = Literal["fast", "rosbags"]

Wanted = Iterable[tuple[str, "str | int"]]
"""``(field, joint name)`` pairs of a JointState topic or ``(field, column index)`` pairs
(e.g. ``("wrench", 2)`` = force z); None means every column of every field."""


@functools.lru_cache(maxsize=32)
def schema_typestore(schema_name: str, schema_text: str) -> Any:
    """The rosbags typestore that decodes the messages of one schema as the file defines it.

    Parameters
    ----------
    schema_name : str
        The message type, e.g. ``"sensor_msgs/msg/JointState"``.
    schema_text : str
        The message definition (ROS 2 ``.msg`` text) the MCAP file carries for it.

    Returns
    -------
    rosbags.typesys.store.Typestore
        An empty store with that one definition (and the types it names) registered; the last
        32 (name, text) pairs are cached. rosbags is imported on the first call only.
    """
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore  # only when needed

    store = get_typestore(Stores.EMPTY)
    store.register(get_types_from_msg(schema_text, schema_name))
    return store


@functools.lru_cache(maxsize=32)
def _is_standard(schema_name: str, schema_text: str) -> bool:
    if schema_text == MSGDEFS[schema_name]:  # our writers' text: no need to parse it
        return True
    from rosbags.typesys import get_types_from_msg

    try:
        theirs = get_types_from_msg(schema_text, schema_name)
    except Exception:  # noqa: BLE001 - an unparsable definition is simply not the standard one
        return False
    return theirs == get_types_from_msg(MSGDEFS[schema_name], schema_name)


class CdrColumns(BatchSink):
    """Header stamps [ns], optional log times [ns] and the wanted float64 columns of a topic."""

    def __init__(
        self,
        info: ChannelInfo,
        expected: int | None = None,
        *,
        path: str,
        decoder: Decoder = "fast",
        wanted: Wanted | None = None,
        keep_log_times: bool = False,
    ) -> None:  # noqa: D107
        super().__init__(info, expected, path=path, keep_log_times=keep_log_times)
        self.decoder = decoder
        self.is_joint = info.schema_name == JOINT_STATE
        self.names: tuple[str, ...] = ()
        self.counts: dict[str, int] = {}
        """Values per message of each field (from the first message)."""
        self._wanted = None if wanted is None else tuple(wanted)
        self._stamps = GrowingColumn(np.int64, self._capacity)
        self._columns: dict[tuple[str, int], GrowingColumn] = {}
        self._finished: dict[tuple[str, int], np.ndarray | None] = {}
        self._first: bytes | None = None
        self._layout: Layout | None = None
        self._schema_text = info.schema_data.decode("utf-8", errors="replace")

    def _decode(self, batch: list[bytes]) -> None:
        if self._first is None:
            self._start(batch[0])
        decoded = None
        if self._layout is not None:
            decoded = decode_fixed(batch, self._layout, None if self._decoded == 0 else self._first)
        if decoded is None:
            decoded = self._decode_with_rosbags(batch)
        stamps, fields = decoded
        self._stamps.extend(stamps)
        for (field, index), column in self._columns.items():
            column.extend(fields[field][:, index])

    def _start(self, first: bytes) -> None:
        """The first message: its layout (fast path), joint names, field lengths, columns."""
        self._first = first
        if self.decoder == "fast" and _is_standard(self.schema_name, self._schema_text):
            layout_of = jointstate_layout if self.is_joint else wrench_layout
            try:
                self._layout = layout_of(first)
            except (ValueError, struct_error, UnicodeDecodeError):
                self._layout = None
        if self._layout is not None:
            self.names = self._layout.names
            self.counts = {name: count for name, (_, count) in self._layout.arrays.items()}
        else:
            names, fields = self._deserialize(first, 0)
            fields.pop("_stamp")
            self.names = names
            self.counts = {name: len(values) for name, values in fields.items()}
        for field, count in self.counts.items():
            for index in self._selected(field, count):
                self._columns[(field, index)] = GrowingColumn(np.float64, self._capacity)

    def _selected(self, field: str, count: int) -> list[int]:
        if self._wanted is None:
            return list(range(count))
        chosen = set()
        for wanted_field, which in self._wanted:
            if wanted_field != field:
                continue
            if isinstance(which, str):
                if which not in self.names:
                    continue
                which = self.names.index(which)
            if which < count:
                chosen.add(which)
        return sorted(chosen)

    def _deserialize(self, data: bytes, index: int) -> tuple[tuple[str, ...], dict[str, Any]]:
        try:
            store = schema_typestore(self.schema_name, self._schema_text)
        except Exception as error:  # noqa: BLE001 - rosbags raises its own parse errors
            raise LogFormatError(
                f"{self.path}: topic '{self.topic}': cannot parse the message definition of "
                f"{self.schema_name} ({type(error).__name__}: {error})"
            ) from error
        try:
            message = store.deserialize_cdr(data, self.schema_name)
            stamp = message.header.stamp
            if self.is_joint:
                names = tuple(message.name)
                fields = {"position": message.position, "velocity": message.velocity, "effort": message.effort}
            else:
                w = message.wrench
                names = ()
                fields = {"wrench": [w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z]}
            fields["_stamp"] = stamp.sec * 1_000_000_000 + stamp.nanosec
        except Exception as error:  # noqa: BLE001 - corrupt CDR raises many kinds
            raise LogFormatError(
                f"{self.path}: topic '{self.topic}' message {index}: cannot decode "
                f"{self.schema_name} ({type(error).__name__}: {error})"
            ) from error
        return names, fields

    def _decode_with_rosbags(self, batch: list[bytes]) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        stamps = np.empty(len(batch), dtype=np.int64)
        rows: dict[str, np.ndarray] = {k: np.empty((len(batch), n)) for k, n in self.counts.items()}
        for offset, data in enumerate(batch):
            index = self._decoded + offset
            names, fields = self._deserialize(data, index)
            stamps[offset] = fields.pop("_stamp")
            if names != self.names:
                raise LogFormatError(
                    f"{self.path}: topic '{self.topic}' message {index}: joint names {list(names)} "
                    f"differ from the first message's {list(self.names)}"
                )
            for key, values in fields.items():
                array = np.asarray(values, dtype=np.float64)
                if array.size != self.counts[key]:
                    raise LogFormatError(
                        f"{self.path}: topic '{self.topic}' field '{key}' changes length at message {index}"
                    )
                rows[key][offset] = array
        return stamps, rows

    def stamps(self) -> np.ndarray:
        """Header stamps [ns, int64] (the sink gives them up: call once)."""
        return self._stamps.finish()

    def column(self, field: str, index: int) -> np.ndarray | None:
        """Column ``index`` of ``field`` (None when it was not wanted or not there)."""
        key = (field, index)
        if key not in self._finished:
            column = self._columns.pop(key, None)
            self._finished[key] = None if column is None else column.finish()
        return self._finished[key]

    def field(self, field: str) -> np.ndarray:
        """All columns of ``field`` as ``(n, count)`` (a sink made with ``wanted=None``)."""
        n = len(self._stamps)
        columns = [self.column(field, index) for index in range(self.counts[field])]
        if not columns:
            return np.empty((n, 0))
        return np.column_stack(columns)  # type: ignore[arg-type]


__all__ = ["CdrColumns", "Decoder"]
