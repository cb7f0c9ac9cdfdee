"""One streaming pass over an MCAP file's records, shared by the JSON and ROS 2 readers, and the writer.

:func:`scan_mcap` reads the file record by record (chunk by chunk) with the mcap library's
``StreamReader`` (CRCs checked, zstd and lz4 chunks decompressed one at a time, each under
the cap of :mod:`.mcap_limits`), hashing the
bytes as they pass, and hands every message of a wanted topic to that topic's
:class:`TopicSink`: the readers' sinks decode in batches into growing column arrays
(:mod:`.columns`), so the file is never held in memory as bytes or as one Python object per
message. It also collects every metadata record and the channel/schema descriptions, and the
per-topic message counts of the file's summary statistics when it has them (the sinks'
capacity hint). Record lengths are capped at the file's size (a corrupt length never makes
the reader allocate more than the file), and every failure of the mcap library
(``McapError``, ``struct.error``, ``ValueError`` incl. ``CRCValidationError``, ...) is either
fatal (:class:`~iso15066_report.errors.LogFormatError` naming the file, raised ``from`` the
cause) or, once the header has been read, recorded as ``ScanResult.error`` with the messages
read before it (the readers decide whether the intact part can be salvaged).
"""

from __future__ import annotations

import hashlib
import io
import os
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any, Callable, Iterable, Literal

from mcap.exceptions import EndOfFile, RecordLengthLimitExceeded
from mcap.reader import SeekingReader
from mcap.records import Channel, Header, Message, Metadata, Schema
from mcap.stream_reader import CRCValidationError, StreamReader
from mcap.writer import CompressionType, IndexType, Writer

from ...errors import LogFormatError
from ...input_files import MAX_CSV_TABLE, open_regular, read_regular
from .mcap_limits import bounded_records

CHUNK_SIZE = 256 * 1024
"""[bytes] default chunk size of the low-level writers (uncompressed chunks, CRC-checked)."""

ROSBAG2_CHUNK_SIZE = 768 * 1024
"""[bytes] chunk size of ``ros2 bag record -s mcap`` (mcap C++ ``DefaultChunkSize``, the
McapWriterOptions default rosbag2_storage_mcap uses), with zstd-compressed chunks."""

LAST_LOG_TIME_NS = 2**63
"""[ns] the first MCAP log time (a uint64) that the int64 time columns cannot hold."""

Compression = Literal["none", "zstd", "lz4"]
"""Chunk compression of a written MCAP file (the mcap library's zstandard / lz4 frame)."""

COMPRESSION_TYPES = {"none": CompressionType.NONE, "zstd": CompressionType.ZSTD,
                     "lz4": CompressionType.LZ4}

LIBRARY = "iso15066-report logs/1"
"""Fixed ``library`` string of every file we write (so the bytes are deterministic)."""

_HASH_BLOCK = 64 * 1024
"""[bytes] buffer of the hashing stream under the scan (and block size for hashing what the
scan did not read): small reads come from it, a chunk's data is read past it."""


@dataclass(frozen=True)
class ChannelInfo:
    """A topic's channel and schema description: one read from a file, or one to write."""

    topic: str
    message_encoding: str
    schema_name: str
    schema_encoding: str
    schema_data: bytes


class TopicSink:
    """Receives the messages of one topic in file order (subclasses decode or keep them).

    ``expected`` is the topic's message count in the file's summary statistics (None when the
    file has none, e.g. a truncated file): a capacity hint, never trusted as a fact.
    """

    def __init__(self, info: ChannelInfo, expected: int | None = None) -> None:  # noqa: D107
        self.info = info
        self.expected = expected
        self.count = 0

    topic = property(lambda self: self.info.topic)
    message_encoding = property(lambda self: self.info.message_encoding)
    schema_name = property(lambda self: self.info.schema_name)
    schema_encoding = property(lambda self: self.info.schema_encoding)
    schema_data = property(lambda self: self.info.schema_data)

    def add(self, log_time: int, data: bytes) -> None:
        """One message: its MCAP log time [ns] and its serialized bytes."""
        self.count += 1

    def close(self) -> None:
        """The scan is over (at the end of the file or at the error that cut it short)."""


class RawTopic(TopicSink):
    """Keeps every message's log time and bytes: for tests and tools over small files; the
    trial readers decode as they go instead."""

    def __init__(self, info: ChannelInfo, expected: int | None = None) -> None:  # noqa: D107
        super().__init__(info, expected)
        self.log_times: list[int] = []
        self.data: list[bytes] = []

    def add(self, log_time: int, data: bytes) -> None:  # noqa: D102
        self.count += 1
        self.log_times.append(log_time)
        self.data.append(data)


SinkFactory = Callable[[ChannelInfo, "int | None"], TopicSink]


@dataclass
class ScanResult:
    """What one pass over an MCAP file found."""

    path: str
    sha256: str
    profile: str
    topics: dict[str, TopicSink]
    message_counts: dict[str, int]
    metadata: dict[str, dict[str, str]]
    error: Exception | None = None
    """The low-level error that ended the pass early (truncated or corrupt file), if any."""
    summary_counts: dict[str, int] | None = None
    """Messages per topic according to the file's summary statistics (None: no summary)."""
    truncated: bool = False
    """True when ``error`` is a genuine truncation: the pass ran into the end of the file, no
    checksum failed, and the file has no readable summary (a cut file has lost its footer).
    Any other ``error`` means a corrupt file: neither its data nor its metadata is trusted."""
    error_offset: int = 0
    """[bytes] how far the pass had read when ``error`` ended it."""


def read_bytes(path: Path) -> bytes:
    """The whole file (CSV only; MCAP files are streamed); ``LogFormatError`` naming it."""
    return read_regular(path, "file", MAX_CSV_TABLE, LogFormatError)


class _HashingRaw(io.RawIOBase):
    """The file as a raw stream that feeds every byte it reads through SHA-256."""

    def __init__(self, stream: IO[bytes]) -> None:
        self._stream = stream
        self.digest = hashlib.sha256()
        self.position = 0  # [bytes] read from the file so far

    def readable(self) -> bool:
        return True

    def readinto(self, buffer: Any) -> int:
        count = self._stream.readinto(buffer)  # type: ignore[attr-defined]
        if count:
            self.digest.update(memoryview(buffer)[:count])
            self.position += count
        return count


class _HashingReader(io.BufferedReader):
    """A buffered read-only stream hashing the bytes as they pass: the mcap library's many
    small reads (record headers, message indexes) are served from the buffer in C, the hash
    is updated once per buffer fill."""

    def __init__(self, stream: IO[bytes]) -> None:
        self._raw = _HashingRaw(stream)
        super().__init__(self._raw, buffer_size=_HASH_BLOCK)

    @property
    def position(self) -> int:
        """[bytes] how far the reader above has consumed the file (not the buffer's end)."""
        return self._raw.position - len(self.peek(0))

    def drain(self) -> str:
        """Hash the rest of the file; the hex digest of all of it."""
        block = bytearray(_HASH_BLOCK)
        while self._raw.readinto(block):
            pass
        return self._raw.digest.hexdigest()


def _summary_counts(stream: IO[bytes], size: int) -> dict[str, int] | None:
    """Messages per topic from the summary's Statistics record; None when unreadable."""
    try:
        summary = SeekingReader(stream, record_size_limit=size + 1).get_summary()
        if summary is None or summary.statistics is None:
            return None
        counts: dict[str, int] = {}
        for channel_id, count in summary.statistics.channel_message_counts.items():
            topic = summary.channels[channel_id].topic
            counts[topic] = counts.get(topic, 0) + count
        return counts
    except Exception:  # noqa: BLE001 - a truncated or corrupt summary is only a missing hint
        return None


def scan_mcap(
    path: Path | str, topics: Iterable[str] | None = None, sink_for: SinkFactory = RawTopic
) -> ScanResult:
    """Stream the messages of ``topics`` (all topics when None) into sinks made by ``sink_for``
    (one per topic, from its channel description and expected count), and collect all metadata.

    Raises
    ------
    LogFormatError
        The file cannot be read or is not an MCAP file (bad magic, unreadable header).
    """
    stream = open_regular(path, "file", LogFormatError)
    with stream:
        size = os.fstat(stream.fileno()).st_size
        expected = _summary_counts(stream, size)
        stream.seek(0)
        hashing = _HashingReader(stream)
        result = _scan(path, hashing, size, topics, sink_for, expected)
        result.sha256 = hashing.drain()
    return result


def _scan(
    path: Path | str,
    hashing: _HashingReader,
    size: int,
    topics: Iterable[str] | None,
    sink_for: SinkFactory,
    expected: dict[str, int] | None,
) -> ScanResult:
    wanted = None if topics is None else set(topics)
    reader = StreamReader(hashing, validate_crcs=True, record_size_limit=size + 1,  # type: ignore[arg-type]
                          emit_chunks=True)
    records = bounded_records(path, reader.records)  # each chunk inflated under a cap
    try:
        header = next(records)
    except Exception as error:  # noqa: BLE001 - any failure here means "not an MCAP file"
        raise LogFormatError(f"{path}: not a readable MCAP file ({_describe(error)})") from error
    if not isinstance(header, Header):
        raise LogFormatError(f"{path}: not an MCAP file (first record is not a header)")
    schemas: dict[int, Schema] = {}
    by_channel: dict[int, TopicSink | None] = {}
    found: dict[str, TopicSink] = {}
    counts: dict[str, int] = {}
    channel_topics: dict[int, str] = {}
    metadata: dict[str, dict[str, str]] = {}
    result = ScanResult(str(path), "", header.profile, found, counts, metadata, summary_counts=expected)
    try:
        for record in records:
            kind = type(record)
            if kind is Message:
                if record.log_time >= LAST_LOG_TIME_NS:
                    raise LogFormatError(
                        f"{path}: message {sum(counts.values()) + 1}: log time at or after "
                        "2^63 ns (the year 2262), past any clock a recorder keeps: a corrupt "
                        "or forged time stamp")
                sink = by_channel.get(record.channel_id, False)
                if sink is False:
                    raise ValueError(f"message on channel {record.channel_id} before its channel")
                counts[channel_topics[record.channel_id]] += 1
                if sink is not None:
                    sink.add(record.log_time, record.data)
            elif kind is Schema:
                schemas[record.id] = record
            elif kind is Channel:
                if record.id in by_channel:
                    continue
                channel_topics[record.id] = record.topic
                counts.setdefault(record.topic, 0)
                if wanted is not None and record.topic not in wanted:
                    by_channel[record.id] = None
                    continue
                if record.topic in found:  # a second channel on the same topic: merge
                    by_channel[record.id] = found[record.topic]
                    continue
                schema = schemas.get(record.schema_id)
                info = ChannelInfo(
                    topic=record.topic,
                    message_encoding=record.message_encoding,
                    schema_name=schema.name if schema else "",
                    schema_encoding=schema.encoding if schema else "",
                    schema_data=bytes(schema.data) if schema else b"",
                )
                sink = sink_for(info, None if expected is None else expected.get(record.topic))
                found[record.topic] = sink
                by_channel[record.id] = sink
            elif kind is Metadata:
                given = dict(record.metadata)
                if metadata.setdefault(record.name, given) != given:
                    raise LogFormatError(
                        f"{path}: two different '{record.name}' metadata records: which one "
                        "describes the trial cannot be known")
    except LogFormatError:
        raise  # a bomb or an impossible time is refused, never salvaged as a cut file
    except Exception as error:  # noqa: BLE001 - mcap raises McapError, struct.error, ValueError...
        result.error = error
        result.error_offset = hashing.position
        result.truncated = is_truncation(error, hashing.position, size, expected)
    for sink in found.values():
        sink.close()
    return result


def is_truncation(error: BaseException, offset: int, size: int,
                  summary: dict[str, int] | None) -> bool:
    """Whether ``error`` at byte ``offset`` of a ``size``-byte file is a cut file (salvageable)
    rather than a corrupt one: a failed checksum is corruption wherever it is; a readable
    summary means the end of the file is intact, so an error before it is corruption; else the
    pass must have run into the end of the file (``EndOfFile`` or a short last read), or met a
    record whose declared length exceeds the whole file (``RecordLengthLimitExceeded``: the
    reader's limit is the file's size, so the record runs past the end; a file cut inside a
    chunk looks like this, and without a readable summary nothing says the end is intact)."""
    if isinstance(error, CRCValidationError) or summary is not None:
        return False
    return isinstance(error, (EndOfFile, RecordLengthLimitExceeded)) or offset >= size


def _describe(error: BaseException) -> str:
    text = str(error).strip()
    return f"{type(error).__name__}: {text}" if text else type(error).__name__


def describe_error(error: BaseException) -> str:
    """One line naming a low-level error (its class and message)."""
    return _describe(error)


def write_mcap(
    profile: str,
    metadata: dict[str, str],
    metadata_name: str,
    channels: list[ChannelInfo],
    messages: Iterable[tuple[int, int, bytes]],
    chunk_size: int = CHUNK_SIZE,
    enable_crcs: bool = True,
    compression: Compression = "none",
) -> bytes:
    """The bytes of an MCAP file (deterministic: fixed library string, no wall-clock time;
    zstd and lz4 compress deterministically at their fixed default levels).

    ``messages`` yields ``(channel index, log_time_ns, data)`` in the order to write them. The
    metadata record comes first, so a truncated file still carries it.
    """
    out = io.BytesIO()
    writer = Writer(
        out,
        chunk_size=chunk_size,
        compression=COMPRESSION_TYPES[compression],
        index_types=IndexType.ALL,
        use_chunking=True,
        use_statistics=True,
        use_summary_offsets=True,
        enable_crcs=enable_crcs,
        enable_data_crcs=enable_crcs,
    )
    writer.start(profile=profile, library=LIBRARY)
    writer.add_metadata(metadata_name, metadata)
    ids = []
    for channel in channels:
        schema_id = writer.register_schema(
            channel.schema_name, channel.schema_encoding, channel.schema_data
        )
        ids.append(
            writer.register_channel(channel.topic, channel.message_encoding, schema_id)
        )
    sequences = [0] * len(channels)
    for index, log_time, data in messages:
        writer.add_message(ids[index], log_time, data, log_time, sequences[index])
        sequences[index] += 1
    writer.finish()
    return out.getvalue()


def merge_streams(first: list[int], second: list[int]) -> list[tuple[int, int]]:
    """``(stream, position)`` pairs interleaving two timestamp streams as a recorder would:
    the earlier head goes first (ties: the first stream), and each stream keeps its own order,
    so out-of-order stamps inside a stream stay out of order in the file."""
    order: list[tuple[int, int]] = []
    i = j = 0
    while i < len(first) and j < len(second):
        if first[i] <= second[j]:
            order.append((0, i))
            i += 1
        else:
            order.append((1, j))
            j += 1
    order.extend((0, k) for k in range(i, len(first)))
    order.extend((1, k) for k in range(j, len(second)))
    return order
