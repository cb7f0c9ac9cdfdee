"""Decompression bombs: an MCAP chunk is inflated only up to a stated size.

The mcap library inflates a chunk in one call to the size the chunk declares (zstd) or to
whatever the frame holds (lz4): a 227 KB file whose one chunk inflates to 3 GB took 6 GB.
Here the reader receives the chunks undecompressed (``StreamReader(emit_chunks=True)``); each
is refused when its declared uncompressed size is above :data:`MAX_CHUNK_BYTES`, else
stream-decompressed with a ceiling of that size and refused when it inflates beyond it or to
another size than it declares; only then are its records parsed (CRC checked as before).

:data:`MAX_CHUNK_BYTES` is 64 MiB. The largest chunks legitimate writers make: the mcap C++
library (``ros2 bag record -s mcap``) 768 KiB by default, the Python writer 1 MiB, the Go
writer and the mcap CLI 4 MiB; a recorder configured for large chunks rarely goes past
16 MiB, since an index over small chunks is what makes an MCAP file seekable. 64 MiB is 16x
the largest default, and a chunk at the cap costs about three times its size in memory
while its records are parsed, well inside a 2 GB budget.
"""

from __future__ import annotations

import io
import os
from pathlib import Path
from typing import Iterator

from mcap.records import Chunk, McapRecord
from mcap.stream_reader import breakup_chunk

from ...errors import LogFormatError
from ...input_files import open_regular

#: [bytes] the largest uncompressed chunk read (see the module docstring).
MAX_CHUNK_BYTES = 64 * 1024 * 1024


class ChunkTooLargeError(LogFormatError):
    """A chunk declares or inflates to more than :data:`MAX_CHUNK_BYTES`, or not to what it
    declares (message: the file, the chunk's position, the sizes)."""


def _inflate(chunk: Chunk, limit: int) -> bytes:
    """The chunk's bytes decompressed, at most ``limit + 1`` of them."""
    if chunk.compression == "zstd":
        import zstandard

        with zstandard.ZstdDecompressor().stream_reader(io.BytesIO(chunk.data)) as stream:
            out = bytearray()
            while len(out) <= limit and (block := stream.read(min(1 << 20, limit + 1 - len(out)))):
                out += block
            return bytes(out)
    if chunk.compression == "lz4":
        import lz4.frame

        decompressor = lz4.frame.LZ4FrameDecompressor()
        return decompressor.decompress(chunk.data, max_length=limit + 1)
    return chunk.data  # uncompressed (or unknown: breakup_chunk names it)


def chunk_records(path: object, chunk: Chunk, number: int,
                  limit: int = MAX_CHUNK_BYTES) -> list[McapRecord]:
    """The records of chunk ``number`` (1-based) of ``path``, decompressed under ``limit``.

    Raises
    ------
    ChunkTooLargeError
        Declared or actual uncompressed size above ``limit``, or actual size not the declared.
    """
    mib = limit / 2**20
    if chunk.uncompressed_size > limit:
        raise ChunkTooLargeError(
            f"{path}: chunk {number} declares {chunk.uncompressed_size / 2**20:.1f} MiB "
            f"uncompressed, more than the {mib:g} MiB a recorder writes (a decompression bomb "
            "or a corrupt chunk)")
    if chunk.compression not in ("zstd", "lz4"):
        return breakup_chunk(chunk, validate_crc=True)
    try:
        data = _inflate(chunk, limit)
    except Exception as error:  # noqa: BLE001 - zstd/lz4 errors: a corrupt chunk
        raise LogFormatError(f"{path}: chunk {number}: cannot decompress its "
                             f"{chunk.compression} data ({type(error).__name__})") from error
    if len(data) > limit:
        raise ChunkTooLargeError(
            f"{path}: chunk {number} inflates to more than {mib:g} MiB, more than a recorder "
            f"writes (it declares {chunk.uncompressed_size} bytes: a decompression bomb)")
    if len(data) != chunk.uncompressed_size:
        raise ChunkTooLargeError(
            f"{path}: chunk {number} inflates to {len(data)} bytes, not the "
            f"{chunk.uncompressed_size} it declares (a corrupt chunk)")
    plain = Chunk(compression="", data=data, message_end_time=chunk.message_end_time,
                  message_start_time=chunk.message_start_time,
                  uncompressed_crc=chunk.uncompressed_crc, uncompressed_size=len(data))
    return breakup_chunk(plain, validate_crc=True)


def bounded_records(path: object, records: Iterator[McapRecord],
                    limit: int = MAX_CHUNK_BYTES) -> Iterator[McapRecord]:
    """The records of a ``StreamReader(emit_chunks=True)`` with every chunk opened by
    :func:`chunk_records` (the library's own order: a chunk's records where the chunk is)."""
    number = 0
    for record in records:
        if isinstance(record, Chunk):
            number += 1
            yield from chunk_records(path, record, number, limit)
        else:
            yield record


def check_chunks(path: Path | str, limit: int = MAX_CHUNK_BYTES) -> None:
    """Every chunk of the MCAP file ``path`` inflated under ``limit`` and discarded: the check
    for a file another library reads afterwards (a rosbag2 bag's storage file, which rosbags
    inflates whole).

    Raises
    ------
    ChunkTooLargeError
        A chunk that declares or inflates beyond ``limit`` (:func:`chunk_records`).
    LogFormatError
        Not a regular file (:func:`~iso15066_report.input_files.open_regular`).
    """
    from mcap.stream_reader import StreamReader

    with open_regular(path, "the MCAP file", LogFormatError) as stream:
        size = os.fstat(stream.fileno()).st_size
        reader = StreamReader(stream, emit_chunks=True, record_size_limit=size + 1)
        number = 0
        try:
            for record in reader.records:
                if isinstance(record, Chunk):
                    number += 1
                    chunk_records(path, record, number, limit)  # records discarded
        except LogFormatError:
            raise
        except Exception:  # noqa: BLE001 - a corrupt file is the reader's to name afterwards
            return
