"""One pass over an MCAP file's records, shared by the JSON and ROS 2 readers, and the writer.

:func:`scan_mcap` reads the raw message bytes of the wanted topics (no decoding), every
metadata record and the channel/schema descriptions, in a single pass with the mcap library's
``StreamReader`` (CRCs checked). The file is read into memory first (so a corrupt record length
can never make the reader allocate more than the file), hashed, and every failure of the mcap
library (``McapError``, ``struct.error``, ``ValueError`` incl. ``CRCValidationError``, ...) is
either fatal (:class:`~iso15066_report.errors.LogFormatError` naming the file, raised ``from``
the cause) or, once the header has been read, recorded as ``ScanResult.error`` with the
messages read before it (the readers decide whether the intact part can be salvaged).
"""

from __future__ import annotations

import hashlib
import io
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable

from mcap.records import Channel, Header, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, IndexType, Writer

from ..errors import LogFormatError

CHUNK_SIZE = 256 * 1024
"""[bytes] chunk size of the files we write (uncompressed chunks, CRC-checked)."""

LIBRARY = "iso15066-report logs/1"
"""Fixed ``library`` string of every file we write (so the bytes are deterministic)."""


@dataclass
class RawTopic:
    """The undecoded messages of one topic, in file order."""

    topic: str
    message_encoding: str
    schema_name: str
    schema_encoding: str
    schema_data: bytes
    log_times: list[int] = field(default_factory=list)
    data: list[bytes] = field(default_factory=list)


@dataclass
class ScanResult:
    """What one pass over an MCAP file found."""

    path: str
    sha256: str
    profile: str
    topics: dict[str, RawTopic]
    message_counts: dict[str, int]
    metadata: dict[str, dict[str, str]]
    error: Exception | None = None
    """The low-level error that ended the pass early (truncated or corrupt file), if any."""


def read_bytes(path: Path) -> bytes:
    """The whole file; ``LogFormatError`` naming it when it cannot be read."""
    try:
        return Path(path).read_bytes()
    except OSError as error:
        raise LogFormatError(f"{path}: cannot read file ({error.strerror or error})") from error


def scan_mcap(path: Path | str, data: bytes, topics: Iterable[str] | None = None) -> ScanResult:
    """Collect raw messages of ``topics`` (all topics when None) and all metadata records.

    Raises
    ------
    LogFormatError
        The file is not an MCAP file (bad magic, unreadable header).
    """
    wanted = None if topics is None else set(topics)
    digest = hashlib.sha256(data).hexdigest()
    reader = StreamReader(io.BytesIO(data), validate_crcs=True, record_size_limit=len(data) + 1)
    records = reader.records
    try:
        header = next(records)
    except Exception as error:  # noqa: BLE001 - any failure here means "not an MCAP file"
        raise LogFormatError(f"{path}: not a readable MCAP file ({_describe(error)})") from error
    if not isinstance(header, Header):
        raise LogFormatError(f"{path}: not an MCAP file (first record is not a header)")
    schemas: dict[int, Schema] = {}
    by_channel: dict[int, RawTopic | None] = {}
    found: dict[str, RawTopic] = {}
    counts: dict[str, int] = {}
    channel_topics: dict[int, str] = {}
    metadata: dict[str, dict[str, str]] = {}
    result = ScanResult(str(path), digest, header.profile, found, counts, metadata)
    try:
        for record in records:
            kind = type(record)
            if kind is Message:
                raw = by_channel.get(record.channel_id, False)
                if raw is False:
                    raise ValueError(f"message on channel {record.channel_id} before its channel")
                topic = channel_topics[record.channel_id]
                counts[topic] += 1
                if raw is not None:
                    raw.log_times.append(record.log_time)
                    raw.data.append(record.data)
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
                raw = RawTopic(
                    topic=record.topic,
                    message_encoding=record.message_encoding,
                    schema_name=schema.name if schema else "",
                    schema_encoding=schema.encoding if schema else "",
                    schema_data=bytes(schema.data) if schema else b"",
                )
                found[record.topic] = raw
                by_channel[record.id] = raw
            elif kind is Metadata:
                metadata.setdefault(record.name, dict(record.metadata))
    except Exception as error:  # noqa: BLE001 - mcap raises McapError, struct.error, ValueError...
        result.error = error
    return result


def _describe(error: BaseException) -> str:
    text = str(error).strip()
    return f"{type(error).__name__}: {text}" if text else type(error).__name__


def describe_error(error: BaseException) -> str:
    """One line naming a low-level error (its class and message)."""
    return _describe(error)


@dataclass(frozen=True)
class OutChannel:
    """A channel to write: topic, schema and encodings."""

    topic: str
    message_encoding: str
    schema_name: str
    schema_encoding: str
    schema_data: bytes


def write_mcap(
    profile: str,
    metadata: dict[str, str],
    metadata_name: str,
    channels: list[OutChannel],
    messages: Iterable[tuple[int, int, bytes]],
    chunk_size: int = CHUNK_SIZE,
    enable_crcs: bool = True,
) -> bytes:
    """The bytes of an MCAP file (deterministic: fixed library string, no wall-clock time).

    ``messages`` yields ``(channel index, log_time_ns, data)`` in the order to write them. The
    metadata record comes first, so a truncated file still carries it.
    """
    out = io.BytesIO()
    writer = Writer(
        out,
        chunk_size=chunk_size,
        compression=CompressionType.NONE,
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
