"""The campaign's set-up photos (``[campaign] photos``): checked where the analysis starts.

A photo is printed on the certificate and its SHA-256 listed with the inputs, so only a file
the lab put in the campaign folder may be one: a relative path that stays inside the folder
(after symbolic links are followed), a regular file of at most
:data:`~iso15066_report.io.ranges.MAX_PHOTO_BYTES`, a PNG or JPEG by its first bytes (the
name's suffix is not trusted). Anything else is a one-line error naming the file and the
problem, before any trial is read.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path, PurePosixPath
from typing import Sequence

from ...errors import CampaignConfigError
from ...io.ranges import MAX_PHOTO_BYTES

#: First bytes of the image formats a certificate embeds, and their media types.
SIGNATURES = ((b"\x89PNG\r\n\x1a\n", "image/png"), (b"\xff\xd8\xff", "image/jpeg"))


def media_type(head: bytes) -> str | None:
    """``"image/png"`` or ``"image/jpeg"`` from a file's first bytes; None for anything else.

    >>> media_type(b"\\x89PNG\\r\\n\\x1a\\n...."), media_type(b"GIF89a")
    ('image/png', None)
    """
    return next((kind for magic, kind in SIGNATURES if head.startswith(magic)), None)


def checked_photos(names: Sequence[str], folder: Path, toml: Path) -> list[tuple[str, str]]:
    """(path relative to ``folder``, SHA-256) of every photo, in the order given.

    Raises
    ------
    CampaignConfigError
        Naming ``toml`` and the photo: absolute, outside the folder, missing, not a regular
        file, too large, not a PNG or JPEG, or listed twice.
    """
    root = Path(os.path.realpath(folder))
    seen: set[str] = set()
    out = []
    for name in names:
        where = f"{toml}: [campaign] photos: {name!r}"
        posix = PurePosixPath(name)
        if posix.is_absolute() or not name.strip() or ".." in posix.parts:
            raise CampaignConfigError(f"{where}: give a path relative to the campaign folder, "
                                      "inside it")
        real = Path(os.path.realpath(root / posix))
        if not real.is_relative_to(root) or real == root:
            raise CampaignConfigError(f"{where}: leads outside the campaign folder")
        if not real.exists():
            raise CampaignConfigError(f"{where}: no such file in the campaign folder")
        if not real.is_file():
            raise CampaignConfigError(f"{where}: not a regular file")
        size = real.stat().st_size
        if size > MAX_PHOTO_BYTES:
            raise CampaignConfigError(f"{where}: {size} bytes, more than the "
                                      f"{MAX_PHOTO_BYTES} a photo may have")
        data = real.read_bytes()
        if media_type(data[:16]) is None:
            raise CampaignConfigError(f"{where}: not a PNG or JPEG image")
        rel = real.relative_to(root).as_posix()
        if rel in seen:
            raise CampaignConfigError(f"{where}: listed twice")
        seen.add(rel)
        out.append((rel, hashlib.sha256(data).hexdigest()))
    return out
