"""Reading an input file safely: only a regular file, and only up to a size it can have.

Every file an analysis reads (campaign.toml, a limits table, a pressure map, a CSV table, an
MCAP file) is opened here. ``/dev/zero``, a FIFO, a socket or any other device (directly or by
a symlink) is refused before one byte is read: a device never ends and a FIFO blocks the
reader until a writer comes, which may be never. The file is opened non-blocking, so even a
FIFO returns at once, then checked with ``fstat`` on the open descriptor (no race with a
rename between check and read).

The size caps say what the largest legitimate file of each kind is, with margin:

- :data:`MAX_TEXT_FILE`, 16 MiB, for campaign.toml and a limits table: the 36-trial sample's
  campaign.toml is 11 KB; a 10,000-trial campaign is about 2 MB.
- :data:`MAX_PRESSURE_MAP`, 32 MiB: a 2048 x 2048 sensor matrix written with 3 decimals
  (a 0.1 mm film scan of 20 cm x 20 cm) is about 25 MB; the sample's maps are 5 KB.
- :data:`MAX_CSV_TABLE`, 256 MiB: a 2 kHz device log of 60 bytes a row is 7 MB a minute, so
  this is over half an hour of recording for a collision trial of seconds.

MCAP files are streamed, not read whole: they are only required to be regular files (their
chunks are capped where they are decompressed, :mod:`iso15066_report.io.recordings.mcap_limits`).

Imports nothing of the package (every layer uses it): each function raises the error class
its caller passes (``LogFormatError``, ``CampaignConfigError``, ...).
"""

from __future__ import annotations

import os
import stat
from pathlib import Path
from typing import BinaryIO

#: [bytes] campaign.toml and limits tables.
MAX_TEXT_FILE = 16 * 1024 * 1024
#: [bytes] a pressure-map CSV.
MAX_PRESSURE_MAP = 32 * 1024 * 1024
#: [bytes] a CSV table of a trial (control loop or force device).
MAX_CSV_TABLE = 256 * 1024 * 1024


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def open_regular(path: Path | str, what: str,
                 error: type[Exception]) -> BinaryIO:
    """``path`` opened for binary reading when it is a regular file (symlinks followed).

    Raises
    ------
    error
        ``{path}: {what} is a device ...; only a regular file is read`` or the OS error.
    """
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    except OSError as cause:
        raise error(f"{path}: cannot read {what} ({cause.strerror or cause})") from cause
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            raise error(f"{path}: {what} is {_kind(mode)}; only a regular file is read")
        if hasattr(os, "set_blocking"):
            os.set_blocking(fd, True)
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


def read_regular(path: Path | str, what: str, limit: int,
                 error: type[Exception]) -> bytes:
    """The bytes of the regular file ``path``, at most ``limit`` of them.

    Raises
    ------
    error
        Not a regular file (see :func:`open_regular`), unreadable, or larger than ``limit``
        (``{path}: {what} is larger than N MiB ...``).
    """
    with open_regular(path, what, error) as stream:
        try:
            data = stream.read(limit + 1)
        except OSError as cause:
            raise error(f"{path}: cannot read {what} ({cause.strerror or cause})") from cause
    if len(data) > limit:
        raise error(f"{path}: {what} is larger than {limit / 2**20:g} MiB, the most this "
                    "tool reads for it")
    return data


def inside_folder(path: Path | str, folder: Path | str, what: str,
                  error: type[Exception], where: str = "the campaign folder") -> Path:
    """``path`` unchanged when it lies inside ``folder`` once every symlink on the way is
    resolved; a campaign names only its own files (an absolute path, ``../`` or a symlink out
    of the folder would let a campaign read, and a rejection repeat, any file of the machine).

    Raises
    ------
    error
        ``{path}: {what} lies outside {where} ...`` (``where``: the campaign folder).
    """
    root = Path(folder).resolve()
    try:
        resolved = Path(path).resolve()
    except (OSError, RuntimeError) as cause:  # a symlink loop
        raise error(f"{str(path)[:200]}: cannot resolve {what} ({cause})") from cause
    if resolved != root and root not in resolved.parents:
        raise error(f"{str(path)[:200]}: {what} lies outside {where} (after following "
                    "symlinks); a campaign may only name files inside its folder")
    return Path(path)
