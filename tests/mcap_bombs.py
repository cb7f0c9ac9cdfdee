"""MCAP decompression bombs built from a sample file (tests and benchmarks/fuzz.py).

:func:`with_extra_chunk` writes a copy of an MCAP file with one more chunk after its header:
a zstd or lz4 frame of zeros that inflates to ``actual`` bytes while declaring ``declared``
(zero bytes read as empty records of an unknown opcode, 9 bytes each: a multiple of 9 is a
well-formed chunk).
The copy is a valid MCAP file otherwise: its data-section CRC is set to 0 (not checked, as the
format allows) and its summary dropped (a footer without one), so only the chunk's size can
make a reader refuse it.
"""

from __future__ import annotations

import struct
from pathlib import Path

from mcap.data_stream import RecordBuilder
from mcap.records import Chunk, Footer

MAGIC = b"\x89MCAP0\r\n"
DATA_END = 0x0F


def _zeros(compression: str, size: int) -> bytes:
    block = bytes(1 << 20)
    if compression == "zstd":
        import zstandard

        compressor = zstandard.ZstdCompressor(level=3).compressobj()
        parts = [compressor.compress(block[: min(len(block), size - k)])
                 for k in range(0, size, len(block))]
        return b"".join(parts) + compressor.flush()
    import lz4.frame

    compressor = lz4.frame.LZ4FrameCompressor()
    parts = [compressor.begin()]
    parts += [compressor.compress(block[: min(len(block), size - k)])
              for k in range(0, size, len(block))]
    return b"".join(parts) + compressor.flush()


def _record(record) -> bytes:  # noqa: ANN001 - an mcap record
    builder = RecordBuilder()
    record.write(builder)
    return bytes(builder.end())


def with_extra_chunk(source: Path, target: Path, *, compression: str = "zstd",
                     actual: int, declared: int | None = None) -> Path:
    """``source`` copied to ``target`` with a bomb chunk (see the module docstring)."""
    data = source.read_bytes()
    offset = len(MAGIC)
    spans = []
    while True:
        opcode = data[offset]
        (length,) = struct.unpack_from("<Q", data, offset + 1)
        end = offset + 9 + length
        spans.append((opcode, offset, end))
        offset = end
        if opcode == DATA_END:
            break
    header_end = spans[0][2]
    data_end_start = spans[-1][1]
    bomb = _record(Chunk(compression=compression, data=_zeros(compression, actual),
                         message_end_time=0, message_start_time=0, uncompressed_crc=0,
                         uncompressed_size=actual if declared is None else declared))
    data_end = bytes([DATA_END]) + struct.pack("<QI", 4, 0)  # CRC 0: not checked
    footer = _record(Footer(summary_start=0, summary_offset_start=0, summary_crc=0))
    target.write_bytes(data[:header_end] + bomb + data[header_end:data_end_start] + data_end
                       + footer + MAGIC)
    return target
