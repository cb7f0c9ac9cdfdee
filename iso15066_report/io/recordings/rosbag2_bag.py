"""rosbag2 bag folders as trials: what ``ros2 bag record`` writes, read through ``rosbags``.

A bag is a folder holding ``metadata.yaml`` and its storage file(s): ``NAME_0.mcap`` (MCAP
storage) or ``NAME_0.db3`` (SQLITE3, the default on ROS 2 Humble); a split bag has several,
listed in ``metadata.yaml``, and is still one trial, named by its folder. ``rosbags``'
:class:`~rosbags.highlevel.AnyReader` reads both storages and the metadata; each message's
serialized CDR bytes go, with its receive time [ns], into the same streaming sinks as an MCAP
file's (:func:`scan_bag` returns the :class:`~.mcap_io.ScanResult` :mod:`.reader` decodes), so
a bag and an MCAP file of the same recording give the same trial.

A bag carries no ``iso15066`` metadata record: its ``[trials]`` row (keyed by the bag's folder
name or the storage file's relative path, ``NAME/NAME_0.mcap``) says what the trial is.
``sha256`` of a bag: the SHA-256 of the lines ``<sha256 of file>  <file name>`` of every
regular file in the folder in name order (``sha256sum *`` of the folder, hashed).
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Iterable

from ...errors import LogFormatError
from .bag_limits import check_bag_folder
from .mcap_io import ChannelInfo, ScanResult, SinkFactory, TopicSink, describe_error

BAG_METADATA = "metadata.yaml"
"""The file that makes a folder a rosbag2 bag (written when the recording is closed)."""

STORAGE_SUFFIXES = (".mcap", ".db3")
"""Storage files of a bag: MCAP and SQLITE3."""


def is_bag_folder(path: Path) -> bool:
    """``path`` is a rosbag2 bag: a folder (not hidden) holding ``metadata.yaml``."""
    path = Path(path)
    return (not path.name.startswith(".") and path.is_dir() and not path.is_symlink()
            and (path / BAG_METADATA).is_file())


def looks_like_unclosed_bag(path: Path) -> bool:
    """A folder with rosbag2 storage files but no ``metadata.yaml`` (a recording that was
    not closed): a ``.db3``, or ``FOLDER_N.mcap`` as ``ros2 bag record`` names them."""
    path = Path(path)
    if not path.is_dir() or (path / BAG_METADATA).exists():
        return False
    return any(p.name.endswith(".db3") or (p.name.endswith(".mcap")
                                           and p.name.startswith(f"{path.name}_"))
               for p in path.iterdir())


def bag_sha256(path: Path) -> str:
    """The bag's hash (module docstring; "" when a file cannot be read)."""
    lines = []
    try:
        for item in sorted(Path(path).iterdir(), key=lambda p: p.name):
            if item.is_file():
                digest = hashlib.sha256()
                with item.open("rb") as handle:
                    for block in iter(lambda: handle.read(1 << 20), b""):
                        digest.update(block)
                lines.append(f"{digest.hexdigest()}  {item.name}\n")
    except OSError:
        return ""
    return hashlib.sha256("".join(lines).encode("utf-8")).hexdigest()


def _msgdef(connection: object, typestore: object) -> str:
    """The message definition of a connection: the bag's own, else rosbags' ROS 2 Humble
    typestore's for a standard type (a SQLITE3 bag may store none)."""
    msgdef = getattr(connection, "msgdef", None)
    text = getattr(msgdef, "data", "") or ""
    if text:
        return text
    try:
        return typestore.generate_msgdef(connection.msgtype)[0]  # type: ignore[attr-defined]
    except Exception:  # noqa: BLE001 - unknown type: the sink names it
        return ""


def scan_bag(path: Path | str, topics: Iterable[str], sink_for: SinkFactory) -> ScanResult:
    """Stream the messages of ``topics`` of the bag at ``path`` into sinks made by
    ``sink_for`` (one per topic), like :func:`.mcap_io.scan_mcap` for a file.

    Raises
    ------
    LogFormatError
        The bag cannot be opened (bad ``metadata.yaml``, a storage file missing or corrupt),
        naming the bag and the low-level error.
    """
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    path = Path(path)
    check_bag_folder(path)  # regular files inside the bag, chunks under the cap
    wanted = set(topics)
    typestore = get_typestore(Stores.ROS2_HUMBLE)
    found: dict[str, TopicSink] = {}
    counts: dict[str, int] = {}
    try:
        with AnyReader([path], default_typestore=typestore) as reader:
            for connection in reader.connections:
                counts.setdefault(connection.topic, 0)
            chosen = [c for c in reader.connections if c.topic in wanted]
            for connection in chosen:
                if connection.topic in found:
                    continue
                encoding = getattr(connection.ext, "serialization_format", "cdr")
                info = ChannelInfo(topic=connection.topic, message_encoding=encoding,
                                   schema_name=connection.msgtype, schema_encoding="ros2msg",
                                   schema_data=_msgdef(connection, typestore).encode("utf-8"))
                found[connection.topic] = sink_for(info, None)
            # (rosbags reads every connection when given none: nothing wanted, nothing read)
            for connection, timestamp, raw in (reader.messages(connections=chosen)
                                               if chosen else ()):
                counts[connection.topic] += 1
                found[connection.topic].add(int(timestamp), bytes(raw))
    except LogFormatError:
        raise
    except Exception as error:  # noqa: BLE001 - rosbags' errors, yaml, sqlite3, mcap
        raise LogFormatError(f"{path}: cannot read the rosbag2 bag "
                             f"({describe_error(error)})") from error
    for sink in found.values():
        sink.close()
    return ScanResult(str(path), bag_sha256(path), "ros2", found, counts, {})
