"""``write_trial``: a :class:`Trial` to ``NAME.mcap`` (ROS 2 or JSON) or a CSV pair.

Deterministic: the same trial gives byte-identical files (fixed ``library`` string, times from
the trial, no wall clock). Ground truth (``Trial.truth``) and ``clock_offset`` are not written.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Literal

from .csv_format import write_csv_pair
from .mapping import DEFAULT_MAPPING, Mapping
from .mcap_io import CHUNK_SIZE, Compression
from .mcap_json import write_json_mcap
from .mcap_ros2 import write_ros2_mcap
from .trial import Trial

TrialFormat = Literal["ros2-mcap", "json-mcap", "csv"]
FORMATS: tuple[TrialFormat, ...] = ("ros2-mcap", "json-mcap", "csv")


def _write_atomic(path: Path, data: bytes) -> None:
    temporary = path.with_name(f".{path.name}.tmp")
    temporary.write_bytes(data)
    os.replace(temporary, path)


def write_trial(
    trial: Trial,
    folder: Path,
    name: str,
    fmt: TrialFormat = "ros2-mcap",
    mapping: Mapping | None = None,
    compression: Compression = "none",
    chunk_size: int = CHUNK_SIZE,
) -> list[Path]:
    """Write ``trial`` into ``folder`` as ``NAME.mcap`` or ``NAME.csv`` + ``NAME.force.csv``.

    MCAP files embed the trial metadata and parameters as the metadata record ``iso15066``;
    CSV files carry none (put :meth:`.campaign_sections.TrialEntry.from_meta` into ``[trials]``).
    Times are written with 1 ns resolution in MCAP stamps (see :func:`.writer_common.stamps_ns`).
    MCAP chunks of ``chunk_size`` [bytes], compressed with ``compression`` ("none", "zstd",
    "lz4"); ``ros2 bag record -s mcap`` writes zstd chunks of :data:`.mcap_io.ROSBAG2_CHUNK_SIZE`
    (768 KiB), which is what the virtual twin writes.
    """
    mapping = mapping or DEFAULT_MAPPING
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    if fmt == "csv":
        return write_csv_pair(trial, folder, name, mapping)
    if fmt == "ros2-mcap":
        data = write_ros2_mcap(trial, mapping, chunk_size=chunk_size, compression=compression)
    elif fmt == "json-mcap":
        data = write_json_mcap(trial, mapping, chunk_size=chunk_size, compression=compression)
    else:
        raise ValueError(f"unknown trial format {fmt!r}; known: {', '.join(FORMATS)}")
    path = folder / f"{name}.mcap"
    _write_atomic(path, data)
    return [path]
