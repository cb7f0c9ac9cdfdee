"""A rosbag2 bag folder checked before rosbags reads it: rosbags opens whatever
``metadata.yaml`` names and inflates MCAP chunks and zstd files without a bound, so the files,
their paths and their chunks are checked here.

- ``metadata.yaml`` must be a regular file of at most :data:`MAX_BAG_METADATA` bytes;
- every storage file it lists must lie inside the bag folder (symlinks resolved) and be a
  regular file; an MCAP storage file's chunks must inflate under the cap of
  :mod:`.mcap_limits`;
- rosbag2's own file or message compression (``compression_mode`` FILE or MESSAGE, a legacy
  of SQLITE3 bags; MCAP bags compress inside their chunks) is refused: rosbags inflates it in
  one call, which cannot be bounded. ``ros2 bag convert`` writes the bag without it.
"""

from __future__ import annotations

from pathlib import Path

from ...errors import LogFormatError
from ...input_files import inside_folder, open_regular, read_regular
from .mcap_limits import check_chunks

#: [bytes] a bag's metadata.yaml: a few kB per storage file; a 1,000-file split bag is 1 MB.
MAX_BAG_METADATA = 4 * 1024 * 1024


def _storage_files(folder: Path, text: bytes) -> tuple[list[str], str]:
    """The storage files ``metadata.yaml`` lists, and its compression mode."""
    from ruamel.yaml import YAML  # what rosbags reads metadata.yaml with

    try:
        data = YAML(typ="safe", pure=True).load(text.decode("utf-8"))
        info = data["rosbag2_bagfile_information"]
        files = [str(name) for name in info.get("relative_file_paths") or []]
        mode = str(info.get("compression_mode") or "")
    except RecursionError as error:
        raise LogFormatError(f"{folder}: metadata.yaml is nested too deeply") from error
    except Exception:  # noqa: BLE001 - yaml errors, a wrong structure: rosbags names it
        return [], ""
    return files, mode


def check_bag_folder(folder: Path | str) -> None:
    """Raise ``LogFormatError`` naming the bag and the file when the bag folder ``folder``
    breaks a rule of the module docstring; return quietly otherwise."""
    folder = Path(folder)
    metadata = folder / "metadata.yaml"
    text = read_regular(metadata, "the bag's metadata.yaml", MAX_BAG_METADATA, LogFormatError)
    files, mode = _storage_files(folder, text)
    if mode.upper() in ("FILE", "MESSAGE"):
        raise LogFormatError(
            f"{folder}: rosbag2 {mode.lower()} compression is not read (its decompression "
            "cannot be bounded); convert the bag without it (ros2 bag convert), MCAP storage "
            "compresses inside its chunks")
    for name in files:
        path = inside_folder(folder / name, folder, "a storage file of the bag", LogFormatError,
                             "the bag folder")
        open_regular(path, "a storage file of the bag", LogFormatError).close()
        if path.name.endswith(".mcap"):
            check_chunks(path)
